# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The installed extension runs the native library from its wheel.

The zip installed for the tests is this machine's platform's (linux-x64 in CI): it holds
that platform's wheel only, Blender extracts the wheel into the extensions'
``site-packages`` on install, and the add-on's loader finds the library through the
wheel's ``cg_geometry_native.library_path()``.
"""

import importlib
import pathlib
import tomllib
import zipfile

import bpy
import extension
import native_build


def test_the_zip_holds_this_platforms_wheel_only(extension_zip):
    platform = native_build.this_platform()
    wheel = native_build.wheel_name(native_build.TARGET[platform], extension.manifest()["version"])
    archive = zipfile.ZipFile(extension_zip)
    assert [n for n in archive.namelist() if n.startswith("wheels/")] == [f"wheels/{wheel}"]
    generated = tomllib.loads(archive.read("blender_manifest.toml").decode())["build"]["generated"]
    assert generated == {"platforms": [platform], "wheels": [f"./wheels/{wheel}"]}


def test_the_installed_extension_loads_the_wheels_library(installed_addon):
    import cg_geometry_native

    library = cg_geometry_native.library_path()
    site_packages = pathlib.Path(bpy.utils.user_resource("EXTENSIONS")) / ".local"
    assert library.is_relative_to(site_packages) and library.is_file()
    native = importlib.import_module(f"{installed_addon}.addon.geometry.native")
    backend = importlib.import_module(f"{installed_addon}.addon.geometry.backend")
    assert native.load_error() is None
    assert pathlib.Path(native.load()._name) == library
    assert backend.backend() == "native"
    isa = "avx2" if "avx2" in native.supported_isas() else "baseline"
    status = f"native ({native_build.this_platform()}, {isa})"
    assert backend.backend_status() == status
