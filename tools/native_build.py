# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Cross-compile the native kernels for every Blender platform and pack them as wheels.

Zig's C compiler, from the pinned ``ziglang`` wheel, builds ``native/src/*.c`` into one
shared library per platform on any machine (the system ``cc`` is never used): C11,
``-O2``, ``-ffp-contract=off`` and no fast-math, so every platform repeats numpy's
float64 operations exactly. Libraries go to ``native/build/<platform>/`` (what the
add-on's loader finds in a source checkout); each is then packed with the
``cg_geometry_native`` package (``native/package/``) into a wheel under ``wheels/``, the
way Blender extensions ship compiled code. Zig caches its work, so a rebuild with
unchanged sources takes well under a second per platform.

    python tools/native_build.py [--platform TAG ...]   build the libraries (all by default;
                                                        TAG "host" is this machine's)
    python tools/native_build.py --wheels VERSION       ... and write the wheels
"""

import argparse
import base64
import concurrent.futures
import dataclasses
import functools
import hashlib
import importlib.util
import os
import pathlib
import shutil
import subprocess
import sys
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
NATIVE = ROOT / "native"
BUILD = NATIVE / "build"
PACKAGE = NATIVE / "package" / "cg_geometry_native"
NAMES = ROOT / "addon" / "geometry" / "native_library.py"  # the loader's naming rules
WHEELS = ROOT / "wheels"
DISTRIBUTION = "cg_geometry_native"

# C11 and exact float64: no contraction into fused multiply-adds, no fast-math.
C_FLAGS = (
    "-std=c11",
    "-O2",
    "-ffp-contract=off",
    "-fno-fast-math",
    "-pthread",
    "-Wall",
    "-Wextra",
    "-Werror",  # a warning fails the build, on every platform
    f"-I{NATIVE / 'include'}",
)
# Only the functions the public header marks CG_API are exported; no debug symbols.
LIBRARY_FLAGS = ("-shared", "-fPIC", "-fvisibility=hidden", "-s")


@dataclasses.dataclass(frozen=True)
class Target:
    """One platform: Blender's name for it, Zig's target and the wheel's platform tag."""

    platform: str
    zig: str
    wheel_tag: str

    @property
    def library(self) -> pathlib.Path:
        """Where the shared library of this platform is built (the loader looks there)."""
        return BUILD / self.platform / _names().library_name(self.platform)


# Minimum systems: glibc 2.17 (manylinux2014) and macOS 11 (Blender 4.2 needs 11.2).
TARGETS = (
    Target("linux-x64", "x86_64-linux-gnu.2.17", "manylinux_2_17_x86_64"),
    Target("linux-arm64", "aarch64-linux-gnu.2.17", "manylinux_2_17_aarch64"),
    Target("windows-x64", "x86_64-windows-gnu", "win_amd64"),
    Target("windows-arm64", "aarch64-windows-gnu", "win_arm64"),
    Target("macos-x64", "x86_64-macos.11.0", "macosx_11_0_x86_64"),
    Target("macos-arm64", "aarch64-macos.11.0", "macosx_11_0_arm64"),
)
TARGET = {target.platform: target for target in TARGETS}


@functools.cache
def _names():
    """The loader's ``native_library`` module (standard library only), loaded on its own
    so the build and the add-on agree on platform tags and file names."""
    spec = importlib.util.spec_from_file_location("_cg_native_library", NAMES)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def this_platform() -> str:
    """Blender's platform tag of the running machine, e.g. ``linux-x64``."""
    return _names().platform_tag()


def zig_cc(target: str, *args: str | os.PathLike) -> None:
    """Run ``zig cc -target target args``; raise with the compiler's message on failure."""
    command = [sys.executable, "-m", "ziglang", "cc", "-target", target, *map(str, args)]
    completed = subprocess.run(command, capture_output=True, text=True)
    if completed.returncode != 0:
        raise RuntimeError(f"zig cc -target {target} failed:\n{completed.stderr}")


def sources() -> list[pathlib.Path]:
    """The library's C sources, ``native/src/*.c``."""
    found = sorted((NATIVE / "src").glob("*.c"))
    if not found:
        raise RuntimeError(f"no C sources in {NATIVE}")
    return found


def build_library(target: Target) -> pathlib.Path:
    """Compile and link the shared library of ``target``; return its path."""
    target.library.parent.mkdir(parents=True, exist_ok=True)
    zig_cc(target.zig, *C_FLAGS, *LIBRARY_FLAGS, *sources(), "-o", target.library)
    return target.library


def build_libraries(targets=TARGETS) -> list[pathlib.Path]:
    """Build the libraries of ``targets`` side by side (one compiler per core)."""
    with concurrent.futures.ThreadPoolExecutor(os.cpu_count()) as pool:
        return list(pool.map(build_library, targets))


def wheel_name(target: Target, version: str) -> str:
    """The wheel's file name: pure C through ctypes, so any Python 3 (``py3-none``)."""
    return f"{DISTRIBUTION}-{version}-py3-none-{target.wheel_tag}.whl"


def _record_line(name: str, data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def build_wheel(target: Target, version: str, directory: pathlib.Path) -> pathlib.Path:
    """Pack the package and the built library of ``target`` into a wheel in ``directory``.

    Entries get a fixed time stamp, so the same library always gives the same wheel.
    """
    info = f"{DISTRIBUTION}-{version}.dist-info"
    files = {
        f"{DISTRIBUTION}/__init__.py": ((PACKAGE / "__init__.py").read_bytes(), 0o644),
        f"{DISTRIBUTION}/{target.library.name}": (target.library.read_bytes(), 0o755),
        f"{info}/METADATA": (
            f"Metadata-Version: 2.1\nName: {DISTRIBUTION}\nVersion: {version}\n"
            "Summary: CG Geometry's compiled ray kernels (loaded through ctypes)\n"
            "License: GPL-3.0-or-later\n".encode(),
            0o644,
        ),
        f"{info}/WHEEL": (
            "Wheel-Version: 1.0\nGenerator: tools/native_build.py\n"
            f"Root-Is-Purelib: false\nTag: py3-none-{target.wheel_tag}\n".encode(),
            0o644,
        ),
    }
    record = [_record_line(name, data) for name, (data, _mode) in files.items()]
    files[f"{info}/RECORD"] = ("\n".join([*record, f"{info}/RECORD,,", ""]).encode(), 0o644)
    path = directory / wheel_name(target, version)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as wheel:
        for name, (data, mode) in files.items():
            entry = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            entry.external_attr = mode << 16
            wheel.writestr(entry, data, compress_type=zipfile.ZIP_DEFLATED)
    return path


def build_wheels(version: str, targets=TARGETS) -> list[pathlib.Path]:
    """Build the libraries, then write one wheel each into a fresh ``wheels/``."""
    build_libraries(targets)
    shutil.rmtree(WHEELS, ignore_errors=True)
    WHEELS.mkdir()
    return [build_wheel(target, version, WHEELS) for target in targets]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    names = [*TARGET, "host"]
    parser.add_argument("--platform", action="append", choices=names, dest="platforms")
    parser.add_argument("--wheels", metavar="VERSION", help="also write the wheels")
    args = parser.parse_args(argv)
    chosen = [this_platform() if name == "host" else name for name in args.platforms or TARGET]
    targets = [TARGET[name] for name in chosen]
    built = build_wheels(args.wheels, targets) if args.wheels else build_libraries(targets)
    print("\n".join(map(str, built)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
