"""Start headless Blender with CG Geometry enabled, from either kind of script run.

Works both as ``blender --background --python script.py -- ARGS`` (Blender's own
executable) and as ``python script.py ARGS`` with the ``bpy`` module. In the second
case the user folder is a throwaway directory, so nothing touches the real user's
configuration; the extension is installed from the given zip, exactly as a user
installs it, or taken as already installed.
"""

import os
import pathlib
import sys
import tempfile

EXTENSION_MODULE = "bl_ext.user_default.cg_geometry"


def script_args(argv: list[str] | None = None) -> list[str]:
    """The script's own arguments: those after ``--`` under Blender, else ``argv[1:]``."""
    argv = sys.argv if argv is None else argv
    return argv[argv.index("--") + 1 :] if "--" in argv else argv[1:]


def start(zip_path: pathlib.Path | None = None):
    """Import ``bpy``, install ``zip_path`` if given, enable the extension; return ``bpy``."""
    if "bpy" not in sys.modules:
        os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="cg_geometry_"))
    import bpy

    bpy.context.preferences.use_preferences_save = False
    import addon_utils  # importable only once bpy is

    if zip_path is not None:
        bpy.ops.extensions.package_install_files(
            filepath=str(zip_path), repo="user_default", enable_on_install=True
        )
    if not addon_utils.check(EXTENSION_MODULE)[0]:
        addon_utils.enable(EXTENSION_MODULE, default_set=True)
    if not addon_utils.check(EXTENSION_MODULE)[1]:
        raise SystemExit(
            "CG Geometry is not installed: pass the zip from 'make build' or install it "
            "in Blender (Edit > Preferences > Get Extensions > Install from Disk)"
        )
    return bpy
