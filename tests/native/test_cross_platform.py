# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Every platform's native build, checked from this Linux machine.

- The C check program (``native/tests/check_reference.c``) runs the library's entry
  points on reference inputs and compares every output bit for bit with what the numpy
  backend computed (``reference.py``): on this machine against the shipped linux-x64
  library on each instruction set the CPU can run (baseline, AVX2, AVX-512), under
  ``qemu-x86_64-static -cpu Westmere`` (no AVX: the library must pick the baseline; the
  add-on's loader is also run under ``-cpu SandyBridge``, AVX without AVX2), for linux-arm64 under ``qemu-aarch64-static`` (the program and the kernels
  linked statically against musl) and for windows-x64 under ``wine64`` against the
  shipped DLL.
- Every shipped library is read (``binaries.py``): its machine, that it exports exactly
  the functions of ``cg_geometry.h``, that it needs only the system's own libraries, and
  the macOS builds' minimum system.

qemu-user-static and wine64 are Debian packages: when missing they are installed with
apt-get where the tests run as root and apt-get works; otherwise those tests skip.
"""

import functools
import os
import pathlib
import re
import shutil
import site
import subprocess
import sys

import binaries
import native_build
import numpy as np
import pytest
import reference

HEADER = native_build.NATIVE / "include" / "cg_geometry.h"
CHECK_PROGRAM = native_build.NATIVE / "tests" / "check_reference.c"
WINE = pathlib.Path("/usr/lib/wine/wine64")
WINESERVER = pathlib.Path("/usr/lib/wine/wineserver")
QEMU = pathlib.Path("/usr/bin/qemu-aarch64-static")
QEMU_X86 = pathlib.Path("/usr/bin/qemu-x86_64-static")
ISAS = ("baseline", "avx2", "avx512")
SYSTEM_LIBRARIES = {
    "linux": re.compile(r"(libc|libm|libpthread|libdl|librt)\.so\.\d+|ld-linux-.*"),
    "windows": re.compile(r"KERNEL32\.dll|api-ms-win-crt-[a-z]+-l1-1-0\.dll", re.IGNORECASE),
    "macos": re.compile(r"/usr/lib/libSystem\.B\.dylib"),
}
MACHINES = {"x64": "x86_64", "arm64": "aarch64"}


@functools.cache
def _apt_updated() -> bool:
    done = subprocess.run(["apt-get", "update", "-qq"], capture_output=True, text=True)
    return done.returncode == 0


def tool_or_skip(path: pathlib.Path, package: str) -> pathlib.Path:
    """``path`` of a Debian package's program, installed first when it is missing."""
    if path.exists():
        return path
    if os.geteuid() != 0 or shutil.which("apt-get") is None:
        pytest.skip(f"{path} is missing and {package} cannot be installed here (needs root)")
    if not _apt_updated():
        pytest.skip(f"{path} is missing and apt-get update failed")
    command = ["apt-get", "install", "-y", "-qq", "--no-install-recommends"]
    command += ["-o", "DPkg::Lock::Timeout=300", package]
    environment = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    done = subprocess.run(command, capture_output=True, text=True, env=environment)
    if done.returncode != 0 or not path.exists():
        pytest.skip(f"apt-get install {package} failed: {done.stderr.strip()[-300:]}")
    return path


@pytest.fixture(scope="module")
def libraries() -> dict[str, pathlib.Path]:
    """Every platform's library, built now (Zig's cache makes a rebuild cheap)."""
    native_build.build_libraries()
    return {target.platform: target.library for target in native_build.TARGETS}


@pytest.fixture(scope="module")
def cases():
    return reference.numpy_cases()


@pytest.fixture(scope="module")
def reference_file(tmp_path_factory, cases) -> pathlib.Path:
    path = tmp_path_factory.mktemp("reference") / "reference.bin"
    reference.write_reference(path, cases)
    return path


def build_check(target: str, output: pathlib.Path, *inputs) -> pathlib.Path:
    """The check program for Zig target ``target``, with the library's own C flags."""
    native_build.zig_cc(target, *native_build.C_FLAGS, CHECK_PROGRAM, *inputs, "-o", output)
    return output


def assert_all_passed(completed: subprocess.CompletedProcess, count: int) -> None:
    assert completed.returncode == 0, completed.stdout[-2000:] + completed.stderr[-2000:]
    assert completed.stdout.strip().splitlines()[-1] == f"{count} passed, 0 failed"


def host_check(tmp_path, libraries) -> tuple[pathlib.Path, dict]:
    if native_build.this_platform() != "linux-x64":
        pytest.skip("the host check links against the linux-x64 library")
    library = libraries["linux-x64"]
    program = build_check(native_build.TARGET["linux-x64"].zig, tmp_path / "check", library)
    return program, {**os.environ, "LD_LIBRARY_PATH": str(library.parent)}


def test_the_reference_cases_hit_and_miss(cases):
    """The cases are not trivial: rays hit and miss spheres and quadrics, on every path;
    query points lie inside and outside spheres and ellipsoids."""
    indices = {}
    for name, arrays in cases:
        if name in ("spheres_nearest_brute", "quadrics_nearest"):
            indices.setdefault(name, []).append(arrays[-1])
        if name == "render_spheres":
            indices.setdefault(name, []).append(arrays[-3])
    for name, found in indices.items():
        index = np.concatenate(found)
        assert 0.2 < np.mean(index >= 0) < 0.9, name
    assert {name for name, _ in cases} == {
        "spheres_nearest_brute",
        "spheres_occluded_brute",
        "spheres_hit_geometry",
        "bvh_nearest",
        "bvh_occluded",
        "quadrics_nearest",
        "spheres_all_hits",
        "render_spheres",
        "bvh_closest",
        "ellipsoids_closest",
    }
    inside = [arrays[-1] for name, arrays in cases if name.endswith("_closest")]
    assert all(0 < np.count_nonzero(count) < len(count) for count in inside)
    every_hit = [arrays[-3] for name, arrays in cases if name == "spheres_all_hits"]
    assert sum(len(t) for t in every_hit) > 1000 and all(len(t) > 0 for t in every_hit)


def host_isas() -> list[str]:
    """The instruction sets this machine's CPU can run, from Linux's reading of CPUID."""
    info = pathlib.Path("/proc/cpuinfo")
    flags = set()
    if info.exists():
        line = next(x for x in info.read_text().splitlines() if x.startswith("flags"))
        flags = set(line.split())
    can = ["baseline"]
    if {"avx", "avx2", "bmi2", "popcnt"} <= flags:
        can.append("avx2")
        if {"avx512f", "avx512vl", "avx512bw", "avx512dq"} <= flags:
            can.append("avx512")
    return can


@pytest.mark.parametrize("isa", ISAS)
def test_linux_x64_library_matches_numpy(tmp_path, libraries, reference_file, cases, isa):
    if isa not in host_isas():
        pytest.skip(f"this CPU cannot run {isa}")
    program, environment = host_check(tmp_path, libraries)
    completed = subprocess.run(
        [program, reference_file],
        capture_output=True,
        text=True,
        env={**environment, "CG_GEOMETRY_ISA": isa},
    )
    assert completed.stdout.splitlines()[0] == f"isa: {isa}"
    assert_all_passed(completed, len(cases))


def test_the_check_program_runs_avx2_by_default_where_it_can(tmp_path, libraries, reference_file):
    program, environment = host_check(tmp_path, libraries)
    environment.pop("CG_GEOMETRY_ISA", None)
    completed = subprocess.run(
        [program, reference_file], capture_output=True, text=True, env=environment
    )
    default = "avx2" if "avx2" in host_isas() else "baseline"  # AVX-512 only when asked
    assert completed.stdout.splitlines()[0] == f"isa: {default}"


def test_a_cpu_without_avx_runs_the_baseline_under_qemu(tmp_path, libraries, reference_file, cases):
    """Westmere (SSE4.2, no AVX) under qemu: the library picks the baseline, which
    gives the numpy bits; forcing AVX2 there is refused, naming what is missing."""
    qemu = tool_or_skip(QEMU_X86, "qemu-user-static")
    program, environment = host_check(tmp_path, libraries)
    environment.pop("CG_GEOMETRY_ISA", None)
    command = [qemu, "-cpu", "Westmere", program, reference_file]
    completed = subprocess.run(
        command, capture_output=True, text=True, env=environment, timeout=300
    )
    assert completed.stdout.splitlines()[0] == "isa: baseline"
    assert_all_passed(completed, len(cases))
    forced = {**environment, "CG_GEOMETRY_ISA": "avx2"}
    completed = subprocess.run(command, capture_output=True, text=True, env=forced, timeout=300)
    assert completed.returncode == 3
    assert completed.stdout.strip() == "refused: avx2 needs AVX AVX2"


def test_the_loader_picks_the_baseline_on_a_cpu_without_avx2_under_qemu(libraries):
    """Sandy Bridge (AVX, no AVX2) under qemu, the add-on's own loader in Python (the
    test environment's numpy needs more than Westmere has): baseline, and asking for
    AVX2 is a clear error naming the features."""
    qemu = tool_or_skip(QEMU_X86, "qemu-user-static")
    if native_build.this_platform() != "linux-x64":
        pytest.skip("runs the linux-x64 library")
    code = (
        "import addon.geometry as g\n"
        "print(g.native.isa()); print(g.backend_status())\n"
        "try:\n    g.native.set_isa('avx2')\nexcept g.native.NativeError as error:\n"
        "    print(error)\n"
    )
    environment = {k: v for k, v in os.environ.items() if not k.startswith("CG_GEOMETRY_")}
    # the interpreter under qemu may not find this environment's packages by itself
    paths = [str(native_build.ROOT), *site.getsitepackages()]
    environment.update(
        PYTHONPATH=os.pathsep.join(paths), CG_GEOMETRY_NATIVE_LIB=str(libraries["linux-x64"])
    )
    completed = subprocess.run(
        [qemu, "-cpu", "SandyBridge", sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env=environment,
        timeout=300,
        cwd=native_build.ROOT,
    )
    assert completed.stdout.splitlines() == [
        "baseline",
        "native (linux-x64, baseline)",
        "this CPU cannot run avx2: it lacks AVX2, BMI2",
    ], completed.stderr[-2000:]


def test_the_check_program_reports_one_changed_bit(tmp_path, libraries, cases):
    program, environment = host_check(tmp_path, libraries)
    name, arrays = cases[0]
    t = arrays[-2].copy()
    hit = np.flatnonzero(np.isfinite(t))[0]
    t[hit] = np.nextafter(t[hit], np.inf)
    path = tmp_path / "changed.bin"
    reference.write_reference(path, [(name, (*arrays[:-2], t, arrays[-1])), *cases[1:]])
    completed = subprocess.run([program, path], capture_output=True, text=True, env=environment)
    assert completed.returncode == 1
    assert f"MISMATCH {name} output 0 element {hit}:" in completed.stdout
    assert completed.stdout.splitlines()[-1] == f"{len(cases) - 1} passed, 1 failed"


def test_linux_arm64_matches_numpy_under_qemu(tmp_path, reference_file, cases):
    qemu = tool_or_skip(QEMU, "qemu-user-static")
    sources = native_build.sources()
    program = build_check("aarch64-linux-musl", tmp_path / "check", "-static", *sources)
    assert binaries.read(program).machine == "aarch64"
    completed = subprocess.run(
        [qemu, program, reference_file], capture_output=True, text=True, timeout=300
    )
    assert_all_passed(completed, len(cases))


def test_windows_x64_matches_numpy_under_wine(tmp_path, libraries, reference_file, cases):
    wine = tool_or_skip(WINE, "wine64")
    library = shutil.copy(libraries["windows-x64"], tmp_path)  # the DLL beside the exe
    program = build_check("x86_64-windows-gnu", tmp_path / "check.exe", library)
    environment = {
        **os.environ,
        "WINEPREFIX": str(tmp_path / "wine"),
        "WINEDEBUG": "-all",
        "WINEDLLOVERRIDES": "mscoree,mshtml=",
    }
    shutil.copy(reference_file, tmp_path)
    try:
        completed = subprocess.run(
            [wine, program, reference_file.name],
            capture_output=True,
            text=True,
            timeout=300,
            env=environment,
            cwd=tmp_path,
        )
    finally:
        subprocess.run([WINESERVER, "-k"], env=environment, capture_output=True)
    assert_all_passed(completed, len(cases))


def header_functions() -> set[str]:
    """The functions ``cg_geometry.h`` declares with ``CG_API``."""
    return set(re.findall(r"^CG_API\s+[^;(]*?\b(cg_\w+)\s*\(", HEADER.read_text(), re.M))


@pytest.mark.parametrize("platform", list(native_build.TARGET))
def test_every_library_exports_the_header_and_needs_only_the_system(libraries, platform):
    library = binaries.read(libraries[platform])
    system, machine = platform.split("-")
    assert library.format == {"linux": "ELF", "windows": "PE", "macos": "Mach-O"}[system]
    assert library.machine == MACHINES[machine]
    assert {name for name in library.exports if name.startswith("cg_")} == header_functions()
    assert len(header_functions()) >= 12
    assert library.needed and all(SYSTEM_LIBRARIES[system].fullmatch(n) for n in library.needed)
    if system == "macos":
        assert library.minimum_os == "11.0"
