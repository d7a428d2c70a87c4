# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Runs inside Blender's window (Debian's build on Xvfb) and plays one scenario there.

Started as ``blender --python driver.py -- SCENARIO.py OUT_DIR``. The scenario module
has ``run(ui)``, a generator: each value it yields is a pause in seconds, during which
Blender handles its events (the clicks and keys that :class:`UI` sends through
xdotool, redraws, modal operators). The scenario is advanced by ``bpy.app.timers``, so
everything happens inside the running interface as it does for a user. What the
scenario records goes to ``OUT_DIR/results.json``; screenshots go to ``OUT_DIR``.
Blender quits when the scenario ends (or fails: the traceback is recorded).

Screen positions: Blender's window fills the X screen (no window manager), so a
region's pixel ``(x, y)`` is the screen pixel ``(region.x + x, height - (region.y +
y))``, Blender counting from the bottom and X from the top.
"""

import contextlib
import importlib.util
import json
import os
import pathlib
import re
import subprocess
import sys
import time
import traceback

import bpy

ADDON_PACKAGE = "bl_ext.user_default.cg_geometry"
SIDEBAR_CATEGORY = "CG Geometry"
# Pause between moving the pointer and clicking: a click arriving with the move is ignored.
MOVE_PAUSE = 0.5
# Pause after a move over the sidebar before asking what is under the pointer, and the
# longer one that confirms a find (a quick probe may still see the previous button).
PROBE_PAUSE = 0.03
CONFIRM_PAUSE = 0.4


class UI:
    """What a scenario can do: events, screenshots, positions and a record of results."""

    def __init__(self, out_dir: pathlib.Path):
        self.out_dir = out_dir
        self.results: dict = {}
        self.started = time.monotonic()
        self.window = bpy.context.window_manager.windows[0]
        self.panel_log: list = []

    # -- the screen ---------------------------------------------------------------
    @property
    def screen(self):
        return self.window.screen

    @property
    def area(self):
        """The largest 3D View (the main viewport of the startup file)."""
        areas = [a for a in self.screen.areas if a.type == "VIEW_3D"]
        return max(areas, key=lambda a: a.width * a.height)

    def region(self, kind: str):
        return next(r for r in self.area.regions if r.type == kind)

    @property
    def sidebar(self):
        return self.region("UI")

    @property
    def viewport(self):
        return self.region("WINDOW")

    def override(self, region=None):
        """A context override for the 3D View (its main region unless told)."""
        return bpy.context.temp_override(
            window=self.window,
            screen=self.screen,
            area=self.area,
            region=region or self.viewport,
        )

    def to_screen(self, region, x: float, y: float) -> tuple[int, int]:
        """X screen position of the pixel ``(x, y)`` of ``region``."""
        return round(region.x + x), round(self.window.height - (region.y + y))

    def world_to_screen(self, location) -> tuple[int, int]:
        from bpy_extras.view3d_utils import location_3d_to_region_2d

        region = self.viewport
        xy = location_3d_to_region_2d(region, region.data, location)
        assert xy is not None, f"{tuple(location)} is behind the view"
        return self.to_screen(region, xy.x, xy.y)

    def show_sidebar(self):
        """Open the 3D View's sidebar on the CG Geometry tab."""
        self.area.spaces.active.show_region_ui = True
        self.redraw()
        yield 0.5  # the tabs exist once the sidebar has been drawn
        with self.override(self.sidebar):
            self.sidebar.active_panel_category = SIDEBAR_CATEGORY
        self.redraw()
        yield 0.5

    def redraw(self) -> None:
        for area in self.screen.areas:
            area.tag_redraw()

    # -- events ---------------------------------------------------------------------
    @staticmethod
    def xdotool(*args) -> None:
        subprocess.run(["xdotool", *map(str, args)], check=True)

    def move(self, xy, pause: float = MOVE_PAUSE):
        self.xdotool("mousemove", *xy)
        yield pause

    def click(self, xy, button: int = 1, pause: float = 0.5):
        """Move to ``xy``, wait, press and release ``button`` (1 left, 3 right)."""
        yield from self.move(xy)
        self.xdotool("click", button)
        yield pause

    def key(self, name: str, pause: float = 0.5):
        self.xdotool("key", name)
        yield pause

    def press_key_code(self, xkb_name: str, pause: float = 0.5):
        """Press and release the key the X keymap names ``xkb_name`` (``FK12``: F12) by
        its keycode, with no modifier. ``xdotool key F12`` is not that: xdotool sends a
        keysym on the first level of its key it finds, with that level's modifiers, and
        F12's key (type ``CTRL+ALT``: F12 on four levels) came with Alt, so Blender saw
        Alt+F12; a number is a keycode to xdotool, pressed as is (XTEST)."""
        keymap = subprocess.run(
            ["xkbcomp", "-xkb", os.environ["DISPLAY"], "-"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        found = re.search(rf"<{re.escape(xkb_name)}>\s*=\s*(\d+);", keymap)
        assert found, f"the X keymap has no key <{xkb_name}>"
        self.xdotool("key", found.group(1))
        yield pause

    def until(self, predicate, timeout: float, step: float = 0.05):
        """Wait until ``predicate()`` is true (or ``timeout`` seconds pass); the wait
        itself is recorded by the caller through the predicate's final value."""
        end = time.monotonic() + timeout
        while not predicate() and time.monotonic() < end:
            yield step

    def shot(self, name: str, crop: tuple[int, int, int, int] | None = None) -> str:
        """Screenshot of the X screen (``crop``: x, y, width, height) as ``name``.png."""
        path = self.out_dir / f"{name}.png"
        command = ["import", "-window", "root"]
        if crop is not None:
            x, y, w, h = crop
            command += ["-crop", f"{w}x{h}+{x}+{y}", "+repage"]
        subprocess.run([*command, str(path)], check=True)
        return path.name

    def sidebar_box(self) -> tuple[int, int, int, int]:
        """The sidebar region on the screen, as ``(x, y, width, height)``."""
        region = self.sidebar
        x, y = self.to_screen(region, 0, region.height)
        return x, y, region.width, region.height

    # -- what is under the pointer ---------------------------------------------------
    def hovered(self) -> str | None:
        """The Python command of the operator button under the pointer, the data path
        of the property button under it, or None (a label, a header, nothing)."""
        wm = bpy.context.window_manager
        with self.override(self.sidebar):
            for op, kwargs in (
                (bpy.ops.ui.copy_python_command_button, {}),
                (bpy.ops.ui.copy_data_path_button, {"full_path": True}),
            ):
                if op.poll():
                    wm.clipboard = ""
                    with contextlib.suppress(RuntimeError):
                        op(**kwargs)
                    if wm.clipboard:
                        return wm.clipboard
        return None

    def find_in_sidebar(self, wanted: str, columns=(0.3, 0.75), step: int = 16):
        """Scan the sidebar from the top for the first button whose :meth:`hovered`
        text contains ``wanted``; its screen position goes to ``self.found`` (None when
        not found). The pointer moves down in ``step`` pixels (less than a button's
        height), over ``columns`` (fractions of the sidebar's width)."""
        self.found = None
        region = self.sidebar
        # A busy machine may not have handled a quick move yet: then once more, slowly.
        for pause in (PROBE_PAUSE, CONFIRM_PAUSE):
            for y in range(region.height - step // 2, 0, -step):
                for fraction in columns:
                    xy = self.to_screen(region, region.width * fraction, y)
                    yield from self.move(xy, pause)
                    if wanted in (self.hovered() or ""):
                        yield from self.move(xy, CONFIRM_PAUSE)
                        if wanted in (self.hovered() or ""):
                            self.found = xy
                            return

    # -- results ---------------------------------------------------------------------
    def mark(self, label: str) -> None:
        """Note how long the scenario has run when it reaches ``label``."""
        elapsed = round(time.monotonic() - self.started, 2)
        self.results.setdefault("timeline", []).append((label, elapsed))
        print(f"scenario: {label} at {elapsed} s", flush=True)

    def watch_panels(self) -> None:
        """Wrap the draw of every panel of the add-on in the sidebar, so each call is
        logged as ``(state, panel, outcome)``; errors are re-raised, so Blender reports
        them as it does for a user. (Blender passes arguments by the function's own
        signature, so the wrapper has draw's.)"""
        for cls in self.tab_panels():
            cls.draw = self._watched(cls.bl_idname, cls.draw)

    def open_closed_panels(self) -> list:
        """Re-register the add-on's sidebar panels that start closed as open ones (a
        closed panel's draw is never called); before the sidebar is first drawn, so
        the region has no closed instance of them yet. Returns their ids."""
        opened = []
        for cls in self.tab_panels():
            if "DEFAULT_CLOSED" in getattr(cls, "bl_options", set()):
                bpy.utils.unregister_class(cls)
                cls.bl_options = set(cls.bl_options) - {"DEFAULT_CLOSED"}
                bpy.utils.register_class(cls)
                opened.append(cls.bl_idname)
        return opened

    def _watched(self, idname, draw):
        log = self.panel_log

        def watched_draw(panel, context):
            try:
                draw(panel, context)
            except Exception as error:
                log.append((self.state, idname, f"error: {error!r}"))
                raise
            log.append((self.state, idname, "ok"))

        return watched_draw

    def polls(self) -> dict:
        """``{panel: poll result}`` of the add-on's sidebar panels now (True: no poll)."""
        return {
            cls.bl_idname: bool(cls.poll(bpy.context)) if "poll" in vars(cls) else True
            for cls in self.tab_panels()
        }

    state = "startup"

    @staticmethod
    def tab_panels() -> list:
        """The registered panels of the add-on in the 3D View's sidebar."""
        return [
            cls
            for cls in bpy.types.Panel.__subclasses__()
            if cls.__module__.startswith(ADDON_PACKAGE)
            and getattr(cls, "bl_space_type", "") == "VIEW_3D"
            and getattr(cls, "bl_region_type", "") == "UI"
        ]


def load_scenario(path: pathlib.Path):
    spec = importlib.util.spec_from_file_location("scenario", path)
    module = importlib.util.module_from_spec(spec)
    sys.path.insert(0, str(path.parent))
    spec.loader.exec_module(module)
    return module


def main() -> None:
    args = sys.argv[sys.argv.index("--") + 1 :]
    scenario_path, out_dir = pathlib.Path(args[0]), pathlib.Path(args[1])
    out_dir.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()

    def finish(ui, error=None) -> None:
        if ui is not None:
            ui.results["panel_log"] = ui.panel_log
            ui.results["seconds"] = time.monotonic() - started
            results = ui.results
        else:
            results = {}
        if error is not None:
            results["error"] = error
        (out_dir / "results.json").write_text(json.dumps(results, indent=1, default=str))
        sys.stdout.flush()
        bpy.ops.wm.quit_blender()

    state = {"ui": None, "steps": None}

    def tick():
        try:
            if state["steps"] is None:
                state["ui"] = UI(out_dir)
                state["steps"] = load_scenario(scenario_path).run(state["ui"])
            delay = next(state["steps"])
        except StopIteration:
            finish(state["ui"])
            return None
        except Exception:
            traceback.print_exc()
            finish(state["ui"], traceback.format_exc())
            return None
        return max(float(delay or 0.0), 0.01)

    bpy.context.preferences.view.show_splash = False
    bpy.context.preferences.use_preferences_save = False
    # The first tick waits for the window to be drawn once.
    bpy.app.timers.register(tick, first_interval=1.0)


main()
