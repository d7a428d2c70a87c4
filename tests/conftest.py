# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Test harness.

- Pure geometry tests (``tests/geometry``) import ``addon.geometry`` from the source
  tree and never touch ``bpy``.
- Blender tests (``tests/blender``) run against the INSTALLED extension, as a user gets
  it: the session builds the zip with Blender's extension tool, installs it with
  ``bpy.ops.extensions.package_install_files`` into a throwaway user folder (never the
  real user's configuration) and enables it. Each Blender test starts from an empty
  scene with the add-on still enabled (see ``tests/blender/conftest.py``).
- OpenBLAS runs single-threaded. The suite's matrices are tiny (4 x 4 inverses, 3 x 3
  SVDs), and the OpenBLAS 0.3.23 inside numpy 1.26 threads even those: on a loaded
  2-core machine a 4 x 4 ``np.linalg.inv`` took 40 times longer with its threads, and a
  run of 10,000 casts stalled. Set before numpy is first imported (Blender's included).
- The hypothesis profile is derandomized, which also means no example database: the
  examples follow from the tests' and the project's source (hypothesis draws on the
  literals it finds there), the same on every machine. Its cache of those literals goes
  to ``$CG_GEOMETRY_CACHE/hypothesis`` (default ``~/.cache/cg-geometry/hypothesis``),
  outside the work tree, so a test run leaves the checkout as it was.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import pathlib
import subprocess
import sys
import tempfile

import pytest
from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir

from helpers import ADDON_MODULE, EXTENSION_ID, EXTENSION_REPO

ROOT = pathlib.Path(__file__).resolve().parents[1]

# Blender reads these when bpy is first imported, so they are set before any test
# module can import it: preferences, extensions and scripts go to a throwaway folder.
USER_RESOURCES = tempfile.mkdtemp(prefix="cg_geometry_user_")
os.environ["BLENDER_USER_RESOURCES"] = USER_RESOURCES

CACHE = pathlib.Path(
    os.environ.get("CG_GEOMETRY_CACHE")
    or pathlib.Path(os.environ.get("XDG_CACHE_HOME") or pathlib.Path.home() / ".cache")
    / "cg-geometry"
)
set_hypothesis_home_dir(CACHE / "hypothesis")
settings.register_profile("cg_geometry", deadline=None, derandomize=True, max_examples=60)
settings.load_profile("cg_geometry")


@pytest.fixture(scope="session")
def extension_zip(tmp_path_factory) -> pathlib.Path:
    """The extension zip, built and validated by Blender's tool for this test session."""
    output_dir = tmp_path_factory.mktemp("dist")
    completed = subprocess.run(
        [
            sys.executable,
            str(ROOT / "tools" / "extension.py"),
            "build",
            "--output-dir",
            str(output_dir),
        ],
        check=True,
        capture_output=True,
        text=True,
    )
    return pathlib.Path(completed.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="session")
def installed_addon(extension_zip) -> str:
    """Install the zip into the throwaway user folder, enable it; return the module name."""
    import addon_utils
    import bpy

    bpy.context.preferences.use_preferences_save = False
    result = bpy.ops.extensions.package_install_files(
        filepath=str(extension_zip), repo=EXTENSION_REPO, enable_on_install=True
    )
    assert result == {"FINISHED"}
    enabled, loaded = addon_utils.check(ADDON_MODULE)
    assert enabled and loaded, f"{ADDON_MODULE} did not install and enable from {extension_zip}"
    installed_dir = (
        pathlib.Path(bpy.utils.user_resource("EXTENSIONS")) / EXTENSION_REPO / EXTENSION_ID
    )
    assert str(installed_dir).startswith(USER_RESOURCES)
    return ADDON_MODULE


_session = {}


def pytest_sessionfinish(session, exitstatus):
    _session["exit_status"] = int(exitstatus)


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    """Leave without C++ static destructors once Blender was loaded: bpy 4.5's can hang at
    exit (``pthread_cond_destroy`` waiting on its delayed file-close thread) after the
    summary is printed. The exit status stays pytest's."""
    if "bpy" in sys.modules and "exit_status" in _session:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_session["exit_status"])
