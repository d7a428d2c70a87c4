# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The committed demo files: each opens headless, ready to try, and its feature works in it.

Each test opens ``demo_scenes/<name>.blend`` with ``wm.open_mainfile`` (the installed
add-on stays enabled), runs the feature's operator the way the README text block says,
and checks the result against an independent computation. The files are also checked to
be what the builder script makes today (rebuilt in memory and compared object by object),
small, and laid out as promised: the sidebar open and the README showing. And ``make
demo``, the main job, run on a fresh copy of the repository, writes every file outside
the tracked tree, draws the committed pictures byte for byte, and leaves ``git status``
empty.
"""

import importlib
import math
import os
import pathlib
import re
import shutil
import struct
import subprocess
import sys

import bpy
import numpy as np
import pytest
from scene_state import differences, snapshot

from helpers import ADDON_MODULE

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEMO_DIR = ROOT / "demo_scenes"
IMAGE_DIR = ROOT / "docs" / "images"
if str(DEMO_DIR) not in sys.path:
    sys.path.append(str(DEMO_DIR))

from build_demos import DEMO_MODULES  # noqa: E402
from common import PNG_METADATA_CHUNKS, png_chunks  # noqa: E402

MAX_BLEND_BYTES = 1 << 20
MAX_IMAGE_BYTES = 100_000
MAX_IMAGE_SIZE = (480, 320)


def demo(name: str):
    return importlib.import_module(name)


def open_demo(name: str):
    """Open the committed demo file ``name`` (its builder module's BLEND)."""
    bpy.ops.wm.open_mainfile(filepath=str(DEMO_DIR / demo(name).BLEND))
    return bpy.context.scene


def world_matrix(obj) -> np.ndarray:
    return np.array(obj.matrix_world, dtype=np.float64)


def emitter_ray(name: str = "Ray Emitter"):
    """The default ray of Cast Ray from the emitter: its location and unit −Z axis."""
    matrix = world_matrix(bpy.data.objects[name])
    direction = -matrix[:3, 2]
    return matrix[:3, 3], direction / np.linalg.norm(direction)


def nearest_root(a: float, b: float, c: float) -> float:
    """The smaller root of a t² + b t + c = 0, by the textbook formula (a different
    arithmetic from the add-on's, so agreement is a real check)."""
    return (-b - math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)


@pytest.mark.parametrize("name", DEMO_MODULES)
def test_demo_file_is_small_and_opens_ready(name):
    path = DEMO_DIR / demo(name).BLEND
    assert path.exists(), f"{path.name} is not committed: make demo-update writes it"
    assert path.stat().st_size < MAX_BLEND_BYTES
    open_demo(name)
    text = bpy.data.texts["README"]
    assert "CG Geometry" in text.as_string()
    screen = bpy.context.window.screen
    views = [a.spaces.active for a in screen.areas if a.type == "VIEW_3D"]
    assert views and all(view.show_region_ui for view in views)
    editors = [a.spaces.active for a in screen.areas if a.type == "TEXT_EDITOR"]
    assert [editor.text for editor in editors] == [text]


def _user_attributes(attributes: dict) -> dict:
    """The attributes a user sees: Blender's internal layers (names starting with ".",
    such as the selection and UV selection, stored differently by each release) left out."""
    return {name: value for name, value in attributes.items() if not name.startswith(".")}


def _scene_of_file(path: pathlib.Path) -> dict:
    """The file's scene state as any supported Blender reads it: objects, transforms
    (float32, as Blender stores them), settings and results, mesh and point cloud data
    with the attributes a user sees, each mesh's edges as a sorted list (Blender derives
    the edges of faces in parallel, so their order may differ from run to run), README."""
    bpy.ops.wm.open_mainfile(filepath=str(path))
    if bpy.context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    state = snapshot()
    for name, mesh in state["meshes"].items():
        del mesh["edges"]
        mesh["attributes"] = _user_attributes(mesh["attributes"])
        mesh["edge_set"] = sorted(tuple(sorted(e.vertices)) for e in bpy.data.meshes[name].edges)
    state["pointclouds"] = {
        name: _user_attributes(attributes) for name, attributes in state["pointclouds"].items()
    }
    state["readme"] = bpy.data.texts["README"].as_string()
    return state


TRANSFORM_KEYS = ("matrix_world", "matrix_basis", "rotation")
# How far a stored float32 transform may move between two builds: a few float32 units in
# the last place. The builders aim cameras and emitters with trigonometry, and each
# platform's libm (glibc 2.36 and 2.41 alike) may round those last bits differently.
TRANSFORM_ULPS = 8


def _pop_transforms(state: dict) -> dict:
    """Take each object's matrices and rotations out of ``state``, as flat float arrays."""
    return {
        (name, key): np.hstack([np.ravel(part) for part in obj.pop(key)])
        for name, obj in state["objects"].items()
        for key in TRANSFORM_KEYS
    }


def _transform_differences(committed: dict, rebuilt: dict) -> list[str]:
    """The transforms further apart than TRANSFORM_ULPS float32 steps of their size."""
    lines = []
    for key in sorted(set(committed) | set(rebuilt)):
        a, b = committed.get(key), rebuilt.get(key)
        if a is None or b is None or a.shape != b.shape:
            lines.append(f"{key}: {a} != {b}")
            continue
        scale = max(1.0, float(np.max(np.abs(a))))
        tolerance = TRANSFORM_ULPS * float(np.finfo(np.float32).eps) * scale
        if np.max(np.abs(a - b)) > tolerance:
            lines.append(f"{key}: {a} != {b} (tolerance {tolerance:.2g})")
    return lines


@pytest.mark.parametrize("name", DEMO_MODULES)
def test_demo_file_is_reproducible_from_its_script(name, tmp_path):
    """The builder's file today has the committed file's objects, data and settings.

    Both are compared as saved and opened again: saving normalises some mesh data (the
    face order of a fresh UV sphere, for one), so a file is compared with a file. The
    committed files are made by the oldest supported Blender; a newer one reads them
    and rebuilds the scene its own way, and the two must still agree: exactly, but for
    the last float32 bits of the transforms.
    """
    committed = _scene_of_file(DEMO_DIR / demo(name).BLEND)
    bpy.ops.wm.read_homefile(use_empty=True)
    demo(name).set_up()
    rebuilt = tmp_path / demo(name).BLEND
    demo("common").save_blend(rebuilt)
    rebuilt_state = _scene_of_file(rebuilt)
    assert not _transform_differences(_pop_transforms(committed), _pop_transforms(rebuilt_state))
    assert not differences(committed, rebuilt_state)


def test_ray_spheres_cast_hits_the_large_sphere():
    open_demo("ray_spheres")
    assert bpy.context.active_object.name == "Ray Emitter"
    origin, direction = emitter_ray()
    bpy.ops.cg_geometry.cast_ray()
    ray = bpy.context.scene.cg_geometry.ray
    assert (ray.hit, ray.object_name, ray.surface, ray.kind) == (
        True,
        "Sphere Large",
        "SPHERE",
        "SECANT",
    )
    sphere = bpy.data.objects["Sphere Large"]
    centre = world_matrix(sphere)[:3, 3]
    radius = sphere.empty_display_size
    f = origin - centre
    expected = nearest_root(1.0, 2.0 * f @ direction, f @ f - radius * radius)
    assert ray.t == pytest.approx(expected, rel=1e-6)  # ray.t is stored as float32
    assert np.allclose(ray.point, origin + expected * direction, atol=1e-5)
    assert {"Ray", "Ray Hit"} <= set(bpy.data.objects.keys())


def test_ray_ellipsoid_cast_hits_the_exact_ellipsoid():
    open_demo("ray_ellipsoid")
    origin, direction = emitter_ray()
    bpy.ops.cg_geometry.cast_ray()
    ray = bpy.context.scene.cg_geometry.ray
    assert (ray.hit, ray.object_name, ray.surface) == (True, "Ellipsoid", "ELLIPSOID")
    # In the Empty's local frame the ellipsoid is the unit sphere (display size 1).
    inverse = np.linalg.inv(world_matrix(bpy.data.objects["Ellipsoid"]))
    o = inverse[:3, :3] @ origin + inverse[:3, 3]
    d = inverse[:3, :3] @ direction
    expected = nearest_root(d @ d, 2.0 * o @ d, o @ o - 1.0)
    assert ray.t == pytest.approx(expected, rel=1e-6)
    point = np.asarray(ray.point)
    local = inverse[:3, :3] @ point + inverse[:3, 3]
    assert np.linalg.norm(local) == pytest.approx(1.0, abs=1e-5)


def test_quadrics_cast_hits_the_clipped_cylinder():
    open_demo("quadrics")
    origin, direction = emitter_ray()
    bpy.ops.cg_geometry.cast_ray()
    ray = bpy.context.scene.cg_geometry.ray
    assert (ray.hit, ray.object_name, ray.surface) == (True, "Cylinder", "QUADRIC")
    cylinder = bpy.data.objects["Cylinder"]
    radius = cylinder.cg_geometry.quadric.radius
    inverse = np.linalg.inv(world_matrix(cylinder))
    o = inverse[:3, :3] @ origin + inverse[:3, 3]
    d = inverse[:3, :3] @ direction
    # x² + y² = r² in the local frame.
    expected = nearest_root(d[:2] @ d[:2], 2.0 * o[:2] @ d[:2], o[:2] @ o[:2] - radius**2)
    assert ray.t == pytest.approx(expected, rel=1e-6)
    assert 0.0 <= (o + expected * d)[2] <= 2.0  # inside the clipped height range
    quadrics = [obj for obj in bpy.data.objects if obj.cg_geometry.quadric.enabled]
    assert len(quadrics) == len(demo("quadrics").QUADRICS)


def cloud_spheres(name: str = "Point Cloud") -> tuple[np.ndarray, np.ndarray]:
    """World centres and radii of the point cloud's points (its world matrix is identity
    in the demo, checked here)."""
    cloud = bpy.data.objects[name]
    assert np.allclose(world_matrix(cloud), np.eye(4))
    count = len(cloud.data.points)
    positions = np.empty(count * 3, dtype=np.float32)
    radii = np.empty(count, dtype=np.float32)
    cloud.data.attributes["position"].data.foreach_get("vector", positions)
    cloud.data.attributes["radius"].data.foreach_get("value", radii)
    return positions.reshape(-1, 3).astype(np.float64), radii.astype(np.float64)


def nearest_sphere_hits(origins, directions, centres, radii):
    """Brute force over every (ray, sphere) pair with the textbook roots: ``t`` (inf on a
    miss) and the sphere index of each ray's nearest hit with t >= 0."""
    f = origins[:, None, :] - centres[None, :, :]
    a = np.einsum("ij,ij->i", directions, directions)[:, None]
    b = np.einsum("rkj,rj->rk", f, directions)
    c = np.einsum("rkj,rkj->rk", f, f) - radii[None, :] ** 2
    disc = b * b - a * c
    root = np.sqrt(np.where(disc >= 0.0, disc, np.nan))
    near, far = (-b - root) / a, (-b + root) / a
    t = np.where(near >= 0.0, near, far)
    t = np.where(np.isfinite(t) & (t >= 0.0), t, np.inf)
    index = np.argmin(t, axis=1)
    return t[np.arange(len(t)), index], index


def test_ray_point_cloud_cast_hits_the_nearest_point():
    scene = open_demo("ray_point_cloud")
    origin, direction = emitter_ray()
    bpy.ops.cg_geometry.cast_ray()
    ray = scene.cg_geometry.ray
    assert (ray.hit, ray.object_name, ray.surface) == (True, "Point Cloud", "POINT")
    centres, radii = cloud_spheres()
    assert len(radii) == demo("ray_point_cloud").POINT_COUNT
    t, index = nearest_sphere_hits(origin[None], direction[None], centres, radii)
    assert ray.point_index == index[0]
    assert ray.t == pytest.approx(t[0], rel=1e-6)


def test_closest_points_field_is_the_distance_to_the_nearest_sphere():
    """As the README says: select Field and click Closest Points from Mesh; every vertex's
    cg_distance is the smallest |p - C| - r over the cloud's spheres (brute force)."""
    open_demo("closest_points")
    field, samples = bpy.data.objects["Field"], bpy.data.objects["Samples"]
    committed = np.array([a.value for a in field.data.attributes["cg_distance"].data])
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj == field)
    assert bpy.ops.cg_geometry.closest_points_from_mesh() == {"FINISHED"}
    data = field.data
    distance = np.array([a.value for a in data.attributes["cg_distance"].data])
    inside = np.array([a.value for a in data.attributes["cg_inside"].data])
    element = np.array([a.value for a in data.attributes["cg_closest_element"].data])
    assert np.array_equal(distance, committed)  # the file holds the same field
    centres = np.array([tuple(samples.matrix_world @ p.co) for p in samples.data.points])
    radii = np.array([a.value for a in samples.data.attributes["radius"].data])
    vertices = np.array([tuple(field.matrix_world @ v.co) for v in data.vertices])
    gaps = np.linalg.norm(vertices[:, None] - centres[None], axis=2) - radii[None]
    nearest = np.argmin(np.abs(gaps), axis=1)
    assert np.array_equal(element, nearest)
    assert np.allclose(distance, gaps[np.arange(len(vertices)), nearest], atol=1e-6)
    assert np.array_equal(inside, (gaps < 0).any(axis=1))
    assert inside.any() and not inside.all()


def test_ray_point_cloud_renders_the_exact_depth_from_the_camera():
    """The analytic render's depth against brute force through Blender's camera frame."""
    scene = open_demo("ray_point_cloud")
    scene.render.resolution_percentage = 5  # 48 × 32 pixels
    bpy.ops.cg_geometry.render_surfaces(render_pass="DEPTH")
    props = scene.cg_geometry.render
    assert (props.has_result, props.width, props.height) == (True, 48, 32)
    assert props.hit_pixels > 0 and "CG Geometry Render" in bpy.data.images
    render = importlib.import_module(f"{ADDON_MODULE}.addon.api")
    result = render.render_surfaces(bpy.context, "DEPTH")
    # Pixel centres on Blender's own view frame (its corners at distance 1 in front).
    camera = scene.camera
    corners = np.array([tuple(v) for v in camera.data.view_frame(scene=scene)])
    top_right, bottom_right, bottom_left = corners[0], corners[1], corners[2]
    u = (np.arange(result.width) + 0.5) / result.width
    v = (np.arange(result.height) + 0.5) / result.height
    across, up = top_right - bottom_right, bottom_right - bottom_left
    local = bottom_left + v[:, None, None] * across + u[None, :, None] * up
    matrix = world_matrix(camera)
    directions = local.reshape(-1, 3) @ matrix[:3, :3].T
    origins = np.broadcast_to(matrix[:3, 3], directions.shape)
    t, _ = nearest_sphere_hits(origins, directions, *cloud_spheres())
    depth = (t * np.linalg.norm(directions, axis=1)).reshape(result.height, result.width)
    assert np.array_equal(np.isfinite(depth), np.isfinite(result.depth))
    hit = np.isfinite(depth)
    assert hit.sum() == props.hit_pixels
    # view_frame's corners are float32, so the reference rays are good to about 1e-7.
    assert np.allclose(result.depth[hit], depth[hit], rtol=1e-6)


def test_barycentric_weights_of_the_cursor_on_the_triangle():
    scene = open_demo("barycentric")
    assert bpy.context.mode == "EDIT_MESH"
    bpy.ops.cg_geometry.barycentric_weights()
    props = scene.cg_geometry.barycentric
    assert (props.face_count, props.inside_count) == (4, 1)
    active = props.active
    assert (active.object_name, active.face, active.inside) == ("Faces", 0, True)
    weights = [corner.weight for corner in active.corners]
    assert weights == pytest.approx(demo("barycentric").CURSOR_WEIGHTS, abs=1e-6)
    # The weights rebuild the cursor from the triangle's world corners.
    rebuilt = sum(
        (corner.weight * np.asarray(corner.position) for corner in active.corners), np.zeros(3)
    )
    assert np.allclose(rebuilt, scene.cursor.location, atol=1e-5)


def test_barycentric_colors_give_every_triangle_red_green_blue():
    open_demo("barycentric")
    bpy.ops.cg_geometry.barycentric_colors(show_in_viewport=False)
    bpy.ops.object.mode_set(mode="OBJECT")
    mesh = bpy.data.objects["Faces"].data
    colors = np.empty(len(mesh.loops) * 4, dtype=np.float32)
    mesh.color_attributes["barycentric"].data.foreach_get("color", colors)
    colors = colors.reshape(-1, 4)[:, :3]
    triangle = colors[:3]  # face 0 is the triangle: one corner of each primary color
    assert sorted(map(tuple, triangle)) == [(0, 0, 1), (0, 1, 0), (1, 0, 0)]
    assert np.all(colors.sum(axis=1) == 1.0)


def test_quaternion_slerp_keys_from_the_panel_settings():
    scene = open_demo("quaternion_slerp")
    props = scene.cg_geometry.quaternion
    pointer = bpy.context.active_object
    target = props.target_object
    assert (pointer.name, target.name) == ("Pointer", "Target Pose")
    start = pointer.matrix_world.to_quaternion()
    end = target.matrix_world.to_quaternion()
    bpy.ops.cg_geometry.slerp_keyframes(
        target=props.target,
        target_name=target.name,
        frame_start=props.frame_start,
        frame_end=props.frame_end,
        keys=props.keys,
    )
    middle = (props.frame_start + props.frame_end) // 2
    share = (middle - props.frame_start) / (props.frame_end - props.frame_start)
    for frame, expected in (
        (props.frame_start, start),
        (middle, start.slerp(end, share)),
        (props.frame_end, end),
    ):
        scene.frame_set(frame)
        rotation = pointer.matrix_world.to_quaternion()
        assert np.allclose(rotation.to_matrix(), expected.to_matrix(), atol=1e-6)
    assert scene.cg_geometry.quaternion.slerp_deviation < math.radians(1e-3)


def test_quaternion_slerp_turns_about_a_fixed_axis_at_constant_speed():
    """Every frame's orientation lies on the arc: the same axis, evenly spaced angles."""
    scene = open_demo("quaternion_slerp")
    props = scene.cg_geometry.quaternion
    pointer = bpy.context.active_object
    start = pointer.matrix_world.to_quaternion()
    bpy.ops.cg_geometry.slerp_keyframes(
        target_name=props.target_object.name,
        frame_start=props.frame_start,
        frame_end=props.frame_end,
    )
    module = demo("quaternion_slerp")
    axis = np.array(module.TARGET_AXIS) / np.linalg.norm(module.TARGET_AXIS)
    frames = range(props.frame_start, props.frame_end + 1)
    for index, frame in enumerate(frames):
        scene.frame_set(frame)
        turn = start.rotation_difference(pointer.matrix_world.to_quaternion())
        expected = module.TARGET_ANGLE * index / (len(frames) - 1)
        assert turn.angle == pytest.approx(expected, abs=1e-5)
        if index:
            assert np.allclose(turn.axis, axis, atol=1e-4)


def test_line_fit_with_the_panel_settings_matches_ordinary_least_squares():
    scene = open_demo("line_fit")
    assert bpy.context.mode == "EDIT_MESH"
    settings = scene.cg_geometry.line_fit
    bpy.ops.cg_geometry.fit_line(
        method=settings.method,
        plane=settings.plane,
        space=settings.space,
        residual_edges=settings.residual_edges,
    )
    samples = bpy.data.objects["Samples"]
    points = np.array([samples.matrix_world @ v.co for v in samples.data.vertices])
    x, y = points[:, 0], points[:, 1]
    # Closed-form OLS from centred sums.
    slope = ((x - x.mean()) @ (y - y.mean())) / ((x - x.mean()) @ (x - x.mean()))
    intercept = y.mean() - slope * x.mean()
    assert settings.slope == pytest.approx(slope, rel=1e-6)
    assert settings.intercept == pytest.approx(intercept, rel=1e-6)
    assert settings.point_count == len(points) == demo("line_fit").SAMPLE_COUNT
    assert settings.slope == pytest.approx(demo("line_fit").SLOPE, abs=0.1)
    fitted = bpy.data.objects["Fitted Line"]
    assert len(fitted.data.edges) == 1 + len(points)  # the line and one residual each


def test_line_fit_orthogonal_in_the_demo():
    scene = open_demo("line_fit")
    bpy.ops.cg_geometry.fit_line(method="ORTHOGONAL")
    samples = bpy.data.objects["Samples"]
    points = np.array([samples.matrix_world @ v.co for v in samples.data.vertices])
    centred = points - points.mean(axis=0)
    direction = np.linalg.svd(centred)[2][0]
    fit = scene.cg_geometry.line_fit
    assert abs(np.dot(fit.direction, direction)) == pytest.approx(1.0, abs=1e-6)
    assert np.allclose(fit.point, points.mean(axis=0), atol=1e-5)


def _png_size(path: pathlib.Path) -> tuple[int, int]:
    kind, header = next(png_chunks(path.read_bytes()))
    assert kind == b"IHDR", f"{path.name} does not start with its header"
    return struct.unpack(">II", header[:8])


def test_readme_pictures_exist_and_are_small():
    pages = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    text = "\n".join(page.read_text(encoding="utf-8") for page in pages)
    referenced = sorted(set(re.findall(r"(?:docs/)?images/([\w.-]+\.png)", text)))
    assert referenced, "the README and docs show no pictures"
    for name in referenced:
        path = IMAGE_DIR / name
        assert path.exists(), f"the docs show {name}, which is missing"
        assert path.stat().st_size < MAX_IMAGE_BYTES
        width, height = _png_size(path)
        assert width <= MAX_IMAGE_SIZE[0] and height <= MAX_IMAGE_SIZE[1]


def test_shape_fits_robust_sphere_finds_the_ball():
    scene = open_demo("shape_fits")
    module = demo("shape_fits")
    assert scene.cg_geometry.fit.robust and bpy.context.mode == "EDIT_MESH"
    assert bpy.ops.cg_geometry.fit_sphere(robust=True) == {"FINISHED"}
    fit = scene.cg_geometry.fit
    outliers = int(module.OUTLIERS * module.POINTS)
    # The ball's points are inliers (some outliers fall near the sphere by chance).
    assert module.POINTS - outliers <= fit.inlier_count < module.POINTS - outliers + 30
    assert fit.radius == pytest.approx(module.RADIUS, abs=0.005)
    np.testing.assert_allclose(fit.centre, module.CENTRE, atol=0.005)
    assert bpy.ops.cg_geometry.fit_sphere(robust=False) == {"FINISHED"}
    assert abs(scene.cg_geometry.fit.radius - module.RADIUS) > 0.05


def _git(*args: str, cwd: pathlib.Path) -> str:
    return subprocess.run(
        ["git", *args], cwd=cwd, capture_output=True, text=True, check=True
    ).stdout


def _fresh_clone(target: pathlib.Path) -> pathlib.Path:
    """A new repository at ``target`` holding the tracked files as they are in the work
    tree (so uncommitted changes are tested too), committed: a clean clone."""
    for name in _git("ls-files", "-z", cwd=ROOT).split("\0"):
        source = ROOT / name
        if name and source.is_file():  # a file deleted in the work tree stays out
            (target / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target / name)
    _git("init", "-q", cwd=target)
    _git("add", "-A", cwd=target)
    identity = ("-c", "user.name=CG Geometry tests", "-c", "user.email=tests@invalid")
    _git(*identity, "commit", "-q", "-m", "clean clone", cwd=target)
    return target


def test_make_demo_on_a_clean_clone_leaves_the_tree_clean(extension_zip, tmp_path):
    """The README's main job on a fresh clone: every demo file and picture goes to
    build/demo/ (the session's zip and the cached environment stand in for `make
    build`), the pictures carry no metadata and are the committed ones byte for byte,
    and `git status --porcelain` prints nothing."""
    clone = _fresh_clone(tmp_path / "clone")
    # A make of its own (not one of the `make test` that may run this), and a throwaway
    # user folder of its own for the extension it installs.
    environment = {
        name: value
        for name, value in os.environ.items()
        if name not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES")
    }
    environment["BLENDER_USER_RESOURCES"] = str(tmp_path / "user")
    completed = subprocess.run(
        ["make", "--no-print-directory", "-o", "build", "demo", f"ZIP={extension_zip}"],
        cwd=clone,
        env=environment,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert completed.returncode == 0, completed.stdout + completed.stderr
    written = [
        pathlib.Path(line.removeprefix("wrote "))
        for line in completed.stdout.splitlines()
        if line.startswith("wrote ")
    ]
    output = clone / "build" / "demo"
    assert all(path.is_relative_to(output) and path.is_file() for path in written), written
    blends = {path.name for path in written if path.suffix == ".blend"}
    assert blends == {demo(name).BLEND for name in DEMO_MODULES}
    pictures = {path.name: path for path in written if path.suffix == ".png"}
    uncommitted = set(pictures) - {path.name for path in IMAGE_DIR.glob("*.png")}
    assert pictures and not uncommitted, f"{uncommitted} not committed: run make demo-update"
    for name, path in pictures.items():
        data = path.read_bytes()
        assert not {kind for kind, _ in png_chunks(data)} & PNG_METADATA_CHUNKS, name
        assert data == (IMAGE_DIR / name).read_bytes(), f"{name} differs: run make demo-update"
    assert _git("status", "--porcelain", cwd=clone) == ""


def test_render_engine_demo_renders_every_object_with_the_engine(tmp_path):
    from engine_scenes import read_exr

    open_demo("render_engine")
    scene = bpy.context.scene
    assert scene.render.engine == "CG_ANALYTIC"
    scene.render.resolution_percentage = 20
    scene.render.filepath = str(tmp_path / "frame.exr")
    bpy.ops.render.render(write_still=True)
    passes = read_exr(tmp_path / "frame.exr")
    assert set(np.unique(passes["IndexOB"])) == {0.0, 1.0, 2.0, 3.0, 4.0}
    assert "CryptoObject00" in passes and np.any(passes["CG Point Index"] >= 0)
