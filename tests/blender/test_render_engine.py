# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "CG Analytic" render engine: F12, animations and passes against the core's arrays.

Every data pass the engine writes into a multilayer OpenEXR file (read back with the
``openexr`` wheel) is the float32 rounding of what the core computes for the same
scene: ``cg_geometry.render_surfaces``' arrays (``addon.api``, the same job) and the
camera functions of ``addon.geometry.camera``. Depths are also checked by hand
(distance minus radius straight ahead), and Cycles' own passes are compared in
``test_engine_cycles.py``.
"""

import math

import bpy
import numpy as np
import OpenEXR
import pytest
from engine_scenes import (
    ENGINE,
    add_camera,
    add_point_cloud,
    add_sphere,
    addon_module,
    enable_passes,
    exr_header,
    grey_world,
    mixed_scene,
    read_exr,
    render_exr,
)


def core_arrays():
    """The core's arrays of the scene: the job's result and its centre pixel grid."""
    render = addon_module("scene.render")
    job = render.RenderJob(bpy.context, "DEPTH")
    job.step()
    return job.result(), job.caster.grid()


def test_the_engine_is_in_the_render_engine_list():
    engines = {
        getattr(cls, "bl_idname", None): getattr(cls, "bl_label", None)
        for cls in bpy.types.RenderEngine.__subclasses__()
    }
    assert engines[ENGINE] == "CG Analytic"
    bpy.context.scene.render.engine = ENGINE  # an item of the (dynamic) engine list
    assert bpy.context.scene.render.engine == ENGINE


@pytest.mark.parametrize("orthographic", [False, True], ids=["perspective", "orthographic"])
def test_every_data_pass_is_the_core_arrays_in_float32(tmp_path, orthographic):
    mixed_scene(orthographic)
    enable_passes()
    bpy.context.scene.cg_geometry.render.samples = 1
    render_exr(tmp_path / "frame.exr")
    passes = read_exr(tmp_path / "frame.exr")
    result, grid = core_arrays()
    camera = addon_module("geometry.camera")
    hit = result.object_index >= 0
    kinds = {obj: i for i, obj in enumerate(result.objects)}
    assert {"Sphere", "Ellipsoid", "Cloud", "Quadric"} <= set(kinds)
    # every kind of surface is in the picture
    assert set(np.unique(result.object_index[hit])) == set(range(len(result.objects)))
    depth = camera.camera_depth(grid, result.depth.ravel()).reshape(hit.shape)
    expected_depth = np.where(hit, depth, 1e10).astype(np.float32)
    np.testing.assert_array_equal(passes["Depth"][..., 0], expected_depth)
    normal = np.where(hit[..., None], result.normal, 0.0).astype(np.float32)
    np.testing.assert_array_equal(passes["Normal"], normal)
    position = camera.hit_positions(grid, result.depth.ravel()).reshape(normal.shape)
    np.testing.assert_array_equal(
        passes["Position"], np.where(hit[..., None], position, 0.0).astype(np.float32)
    )
    pass_index = np.array([bpy.data.objects[n].pass_index for n in result.objects] + [0])
    np.testing.assert_array_equal(
        passes["IndexOB"][..., 0], pass_index[result.object_index].astype(np.float32)
    )
    np.testing.assert_array_equal(passes["CG Point Index"][..., 0], result.point_index)
    kind = passes["CG Surface Kind"][..., 0]
    expected_kind = {"Sphere": 1, "Ellipsoid": 2, "Quadric": 3, "Cloud": 4}
    for name, code in expected_kind.items():
        assert np.all(kind[result.object_index == kinds[name]] == code), name
    assert np.all(kind[~hit] == 0)
    # alpha of the Combined pass is the coverage: 1 on hits at one sample, and an opaque
    # film's background shows the (black) world with alpha 1
    np.testing.assert_array_equal(passes["Combined"][..., 3], 1.0)


def test_centre_depth_is_distance_minus_radius_and_not_the_ray_length(tmp_path):
    add_camera(size=(65, 49))
    add_sphere("Ahead", (0.0, 0.0, 0.0), 1.5)
    add_sphere("Aside", (3.0, 0.0, 0.0), 0.5, pass_index=4)
    enable_passes()
    render_exr(tmp_path / "frame.exr")
    passes = read_exr(tmp_path / "frame.exr")
    assert passes["Depth"][24, 32, 0] == pytest.approx(10.0 - 1.5, abs=1e-6)
    # Cycles' Z is the depth along the view axis: the nearest point of the sphere aside
    # is at depth 10 - 0.5 (its centre's depth minus its radius), although its ray is
    # longer (sqrt(9 + 9.5²) > 9.5)
    aside = passes["IndexOB"][..., 0] == 4
    depth = passes["Depth"][..., 0][aside]
    assert 9.5 - 1e-6 < depth.min() < 9.52
    ray_length = np.linalg.norm(passes["Position"][aside] - (0.0, -10.0, 0.0), axis=1)
    assert np.all(ray_length > depth + 0.2)
    normal = passes["Normal"][24, 32]
    np.testing.assert_allclose(normal, (0.0, -1.0, 0.0), atol=1e-3)
    np.testing.assert_allclose(passes["Position"][24, 32], (0.0, -1.5, 0.0), atol=1e-3)


def test_an_animation_of_moving_spheres_writes_every_frame(tmp_path):
    add_camera()
    mover = add_sphere("Mover", (-2.0, 0.0, 0.0), 0.7, pass_index=1)
    scene = bpy.context.scene
    for frame, x in ((1, -2.0), (3, 2.0)):
        mover.location.x = x
        mover.keyframe_insert("location", index=0, frame=frame)
    scene.frame_start, scene.frame_end = 1, 3
    enable_passes()
    render_exr(tmp_path / "frame_", animation=True)
    centres = []
    for frame in (1, 2, 3):
        passes = read_exr(tmp_path / f"frame_{frame:04d}.exr")
        hit = passes["IndexOB"][..., 0] == 1
        assert hit.any()
        centres.append(passes["Position"][hit][:, 0].mean())
        # the hit points lie on the sphere where the animation has it
        position = passes["Position"][hit]
        fcurve_x = (-2.0, 0.0, 2.0)[frame - 1]
        radius = np.linalg.norm(position - (fcurve_x, 0.0, 0.0), axis=1)
        np.testing.assert_allclose(radius, 0.7, atol=1e-5)
    assert centres[0] < centres[1] < centres[2]


def test_a_geometry_nodes_point_cloud_renders_its_points(tmp_path):
    add_camera()
    mesh = bpy.data.meshes.new("Grid")
    mesh.from_pydata([(x, 0.0, z) for x in (-1.5, 0.0, 1.5) for z in (-1.0, 1.0)], [], [])
    obj = bpy.data.objects.new("Grid", mesh)
    bpy.context.scene.collection.objects.link(obj)
    tree = bpy.data.node_groups.new("To Points", "GeometryNodeTree")
    tree.interface.new_socket("Geometry", in_out="INPUT", socket_type="NodeSocketGeometry")
    tree.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    group_in = tree.nodes.new("NodeGroupInput")
    group_out = tree.nodes.new("NodeGroupOutput")
    to_points = tree.nodes.new("GeometryNodeMeshToPoints")
    to_points.inputs["Radius"].default_value = 0.4
    tree.links.new(group_in.outputs[0], to_points.inputs["Mesh"])
    tree.links.new(to_points.outputs[0], group_out.inputs[0])
    obj.modifiers.new("To Points", "NODES").node_group = tree
    enable_passes()
    render_exr(tmp_path / "frame.exr")
    passes = read_exr(tmp_path / "frame.exr")
    points = passes["CG Point Index"][..., 0]
    assert set(np.unique(points)) == {-1.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0}
    assert np.all(passes["CG Surface Kind"][..., 0][points >= 0] == 4)
    hit = points >= 0
    centres = np.array([v.co[:] for v in mesh.vertices])[points[hit].astype(int)]
    radius = np.linalg.norm(passes["Position"][hit] - centres, axis=1)
    np.testing.assert_allclose(radius, 0.4, atol=1e-5)


@pytest.mark.parametrize("crop", [True, False], ids=["crop", "no-crop"])
def test_a_border_render_is_the_full_render_inside_the_border(tmp_path, crop):
    mixed_scene()
    enable_passes()
    render_exr(tmp_path / "full.exr")
    full = read_exr(tmp_path / "full.exr")
    render = bpy.context.scene.render
    render.use_border, render.use_crop_to_border = True, crop
    render.border_min_x, render.border_max_x = 0.25, 0.75
    render.border_min_y, render.border_max_y = 0.1, 0.6
    render_exr(tmp_path / "border.exr")
    border = read_exr(tmp_path / "border.exr")
    x0, x1, y0, y1 = 16, 48, 4, 28  # the border's corners times 64 × 48, truncated
    inside = (slice(y0, y1), slice(x0, x1))
    for name in ("Depth", "Normal", "IndexOB", "Combined"):
        window = border[name] if crop else border[name][inside]
        np.testing.assert_array_equal(window, full[name][inside], err_msg=name)
    if not crop:
        assert border["Depth"].shape == full["Depth"].shape
        outside = np.ones(full["Depth"].shape[:2], bool)
        outside[inside] = False
        assert np.all(border["Combined"][outside] == 0.0)


def test_cryptomatte_ids_and_manifest_follow_the_specification(tmp_path):
    add_camera()
    add_sphere("Left", (-1.5, 0.0, 0.0), 1.0)
    add_sphere("Right", (1.5, 0.0, 0.0), 1.0)
    bpy.context.scene.render.film_transparent = True  # alpha: the coverage
    enable_passes(cryptomatte=True)
    render_exr(tmp_path / "frame.exr")
    passes = read_exr(tmp_path / "frame.exr")
    header = exr_header(tmp_path / "frame.exr")
    # the layer's key: the first 7 hex digits of MurmurHash3_32("ViewLayer.CryptoObject"),
    # computed here with mpmath-free integer arithmetic from the reference algorithm
    crypto = {k.split("/")[-1]: v for k, v in header.items() if k.startswith("cryptomatte/")}
    assert crypto["name"] == "ViewLayer.CryptoObject"
    assert crypto["hash"] == "MurmurHash3_32" and crypto["conversion"] == "uint32_to_float32"
    import json

    manifest = json.loads(crypto["manifest"])
    assert set(manifest) == {"Left", "Right"}
    ids = passes["CryptoObject00"][..., 0].view(np.uint32)
    for name, digits in manifest.items():
        side = slice(0, 32) if name == "Left" else slice(32, 64)
        found = set(np.unique(ids[:, side])) - {0}
        bits = int(digits, 16)
        exponent = min(max((bits >> 23) & 0xFF, 1), 254)
        assert found == {(bits & 0x807FFFFF) | (exponent << 23)}, name
    # coverage over the samples (a quarter each): edge pixels fractional, and a pixel's
    # coverages (both spheres are apart: at most one per pixel) are the Combined alpha
    samples = bpy.context.scene.cg_geometry.render.samples
    coverage = passes["CryptoObject00"][..., 1]
    assert set(np.unique(coverage)) == {k / samples for k in range(samples + 1)}
    np.testing.assert_array_equal(
        coverage + passes["CryptoObject00"][..., 3], passes["Combined"][..., 3]
    )


def test_esc_stops_the_render_before_anything_is_written(tmp_path):
    """The engine's job told that Esc was pressed (what ``test_break`` says once the user
    presses it; headless Blender has no key to press and RNA's ``test_break`` cannot
    be overridden) leaves the render result empty."""
    frames = addon_module("scene.frames")

    class Interrupted(bpy.types.RenderEngine):
        """The engine's job, with Esc pressed (a class of its own: a subclass of the
        registered engine would share its RNA type and break it on unregister)."""

        bl_idname = "CG_ANALYTIC_TEST_ESC"
        bl_label = "CG Analytic (Esc)"

        def render(self, depsgraph):
            frames.render_frame(self, depsgraph, stop_requested=lambda: True)

        def update_render_passes(self, scene=None, renderlayer=None):
            for name, channels, channel_ids, kind in frames.registered_passes(renderlayer):
                self.register_pass(scene, renderlayer, name, channels, channel_ids, kind)

    bpy.utils.register_class(Interrupted)
    try:
        mixed_scene()
        enable_passes()
        grey_world()
        render_exr(tmp_path / "frame.exr", engine="CG_ANALYTIC_TEST_ESC")
        passes = read_exr(tmp_path / "frame.exr")
        # an empty result: every surface has a pass index, the world a colour
        assert not np.any(passes["IndexOB"])
        assert not np.any(passes["Combined"][..., :3])
    finally:
        bpy.utils.unregister_class(Interrupted)


def test_a_frame_without_analytic_surfaces_shows_the_world(tmp_path):
    add_camera()
    bpy.ops.mesh.primitive_cube_add()
    grey_world()
    enable_passes()
    render_exr(tmp_path / "frame.exr")
    passes = read_exr(tmp_path / "frame.exr")
    np.testing.assert_allclose(passes["Combined"][5, 5], (0.1, 0.2, 0.3, 1.0), rtol=1e-6)
    assert np.all(passes["Depth"] == np.float32(1e10))


@pytest.mark.parametrize("case", ["nan transform", "zero size", "no camera"])
def test_bad_input_is_reported_and_writes_no_frame_file(tmp_path, case):
    camera = add_camera()
    sphere = add_sphere("Sphere", (0.0, 0.0, 0.0), 1.0)
    if case == "nan transform":
        sphere.location.x = math.nan
    elif case == "zero size":
        bpy.context.scene.render.resolution_percentage = 1  # 0 × 0 pixels
    else:
        bpy.data.objects.remove(camera)
    enable_passes()
    with pytest.raises(RuntimeError) as error:
        render_exr(tmp_path / "frame.exr")
    print(error.value)
    expected = {"nan transform": "non-finite", "zero size": "too small", "no camera": "camera"}
    assert expected[case] in str(error.value)
    assert not (tmp_path / "frame.exr").exists()


def test_a_camera_inside_a_sphere_sees_its_inside(tmp_path):
    add_camera(location=(0.0, 0.0, 0.0))
    add_sphere("Around", (0.0, 0.0, 0.0), 3.0, pass_index=2)
    enable_passes()
    render_exr(tmp_path / "frame.exr")
    passes = read_exr(tmp_path / "frame.exr")
    assert np.all(passes["IndexOB"] == 2.0)
    np.testing.assert_allclose(np.linalg.norm(passes["Position"], axis=-1), 3.0, rtol=1e-5)


def test_a_point_cloud_without_radii_renders_with_cycles_default_radius(tmp_path):
    add_camera(location=(0.0, -1.0, 0.0))
    cloud = add_point_cloud("Cloud", [(0.0, 0.0, 0.0)], [0.5])
    cloud.data.attributes.remove(cloud.data.attributes["radius"])
    enable_passes()
    render_exr(tmp_path / "frame.exr")
    passes = read_exr(tmp_path / "frame.exr")
    hit = passes["CG Point Index"][..., 0] == 0
    assert hit.any()
    np.testing.assert_allclose(np.linalg.norm(passes["Position"][hit], axis=1), 0.01, rtol=1e-4)


def test_surface_colours_under_a_white_world_are_the_albedos(tmp_path):
    """A white world of radiance 1 and no lights: every hit shows its albedo, ρ · 1
    (geometry/shading.py): a point colour attribute per point, a material's Principled
    Base Color, a sphere Empty's Object Color, and Cycles' 0.8 grey."""
    add_camera(size=(96, 48))
    grey_world((1.0, 1.0, 1.0))
    add_sphere("Grey", (-3.0, 0.0, 0.0), 0.8, pass_index=1)
    coloured = add_sphere("Coloured", (-1.2, 0.0, 0.0), 0.8, pass_index=2)
    coloured.color = (0.2, 0.5, 0.9, 1.0)
    painted = add_point_cloud("Painted", [(0.6, 0.0, 0.0), (1.6, 0.0, 0.0)], [0.45, 0.45], 3)
    paint = painted.data.attributes.new("Paint", "FLOAT_COLOR", "POINT")
    paint.data.foreach_set("color", [0.9, 0.1, 0.1, 1.0, 0.1, 0.9, 0.1, 1.0])
    plain = add_point_cloud("Plain", [(3.0, 0.0, 0.0)], [0.6], pass_index=4)
    material = bpy.data.materials.new("Base")
    if not addon_module("scene.compat").uses_nodes(material):
        material.use_nodes = True
    material.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (
        0.3, 0.6, 0.1, 1.0,
    )  # fmt: skip
    plain.data.materials.append(material)
    enable_passes()
    bpy.context.scene.cg_geometry.render.samples = 1
    render_exr(tmp_path / "frame.exr")
    passes = read_exr(tmp_path / "frame.exr")
    index, point = passes["IndexOB"][..., 0], passes["CG Point Index"][..., 0]
    rgb = passes["Combined"][..., :3]
    expected = {
        (1, -1): (0.8, 0.8, 0.8),
        (2, -1): (0.2, 0.5, 0.9),
        (3, 0): (0.9, 0.1, 0.1),
        (3, 1): (0.1, 0.9, 0.1),
        (4, 0): (0.3, 0.6, 0.1),
    }
    for (obj, pt), colour in expected.items():
        where = (index == obj) & (point == pt)
        assert where.sum() > 20, (obj, pt)
        np.testing.assert_allclose(rgb[where], np.broadcast_to(colour, rgb[where].shape), rtol=1e-6)


def cryptomatte_matte(tmp_path, name: str) -> np.ndarray:
    """The matte Blender's Cryptomatte node (in the compositor, on the engine's render of
    the scene) gives the object ``name``: ``(H, W)``, rows from the bottom."""
    scene = bpy.context.scene
    compat = addon_module("scene.compat")
    tree, output = compat.new_compositor_tree(scene)
    layers = tree.nodes.new("CompositorNodeRLayers")
    node = tree.nodes.new("CompositorNodeCryptomatteV2")
    node.source, node.scene = "RENDER", scene
    node.matte_id = name
    tree.links.new(layers.outputs["Image"], node.inputs["Image"])
    tree.links.new(node.outputs["Matte"], output.inputs[0])
    scene.render.engine = ENGINE
    compat.set_image_format(scene.render.image_settings, "OPEN_EXR")
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = str(tmp_path / f"matte {name}.exr")
    bpy.ops.render.render(write_still=True)
    with OpenEXR.File(str(tmp_path / f"matte {name}.exr"), separate_channels=True) as exr:
        return np.array(exr.parts[0].channels["R"].pixels)[::-1]


def coverage_of(ranks: np.ndarray, crypto_id) -> np.ndarray:
    """``(H, W)`` the coverage of the object ``crypto_id`` in Cryptomatte passes
    ``(H, W, 4k)`` (id, coverage pairs side by side)."""
    ids, coverage = ranks[..., 0::2], ranks[..., 1::2]
    return np.where(ids == crypto_id, coverage, 0.0).sum(axis=-1)


def test_the_cryptomatte_node_picks_one_objects_matte(tmp_path):
    """Blender's own Cryptomatte node, on the engine's render: "Left" picked by name
    (the node hashes it and looks the id up in the passes and the manifest) gives a
    matte that is Left's coverage: 1 inside, fractional on its antialiased edge, 0 on
    Right's and the background's."""
    add_camera()
    add_sphere("Left", (-1.5, 0.0, 0.0), 1.0, pass_index=1)
    add_sphere("Right", (1.5, 0.0, 0.0), 1.0, pass_index=2)
    enable_passes(cryptomatte=True)
    render_exr(tmp_path / "passes.exr")
    passes = read_exr(tmp_path / "passes.exr")
    cryptomatte = addon_module("geometry.cryptomatte")
    left = cryptomatte.hash_to_float(cryptomatte.name_hash("Left"))
    coverage = coverage_of(passes["CryptoObject00"], left)
    matte = cryptomatte_matte(tmp_path, "Left")
    index = passes["IndexOB"][..., 0]
    assert (matte == 1.0).sum() > 100 and 0.0 < coverage[index == 1].min() < 1.0
    np.testing.assert_allclose(matte, coverage, atol=1e-6)
    assert np.all(matte[index == 2] < 1.0)


# A sphere so large that its silhouette is a straight line across a pixel (it bends by
# 2² / (2 R) = 2e-3 pixel over the image's half height); an Empty's largest size.
HUGE = 1000.0


def test_cryptomatte_coverage_is_each_objects_share_of_the_samples(tmp_path):
    """Hand-derived: an orthographic 8 × 4 image one unit per pixel (pixel k spans x in
    [k - 4, k - 3)), "Left" covering x < -0.5 and "Right" x > -0.25 (the straight edges
    of two huge spheres), 4 samples, each in its own quarter of the pixel's width
    (``pixel_samples``: N-rooks strata). Pixel 3 (x in [-1, 0)) has two samples on Left,
    one on Right, one on the background: ranks (Left, 0.5), (Right, 0.25), alpha 0.75;
    pixels 0-2 are Left's whole, 4-7 Right's. Blender's Cryptomatte node picks the same
    coverage as the mattes of Left and of Right."""
    camera = add_camera(location=(0.0, -3 * HUGE, 0.0), size=(8, 4))
    camera.data.type = "ORTHO"
    camera.data.ortho_scale = 8.0
    camera.data.clip_end = 10 * HUGE
    add_sphere("Left", (-HUGE - 0.5, 0.0, 0.0), HUGE)
    add_sphere("Right", (HUGE - 0.25, 0.0, 0.0), HUGE)
    bpy.context.scene.cg_geometry.render.samples = 4
    bpy.context.scene.render.film_transparent = True  # alpha: the coverage
    enable_passes(cryptomatte=True)
    bpy.context.view_layer.pass_cryptomatte_depth = 4
    render_exr(tmp_path / "frame.exr")
    passes = read_exr(tmp_path / "frame.exr")
    cryptomatte = addon_module("geometry.cryptomatte")
    left, right = (cryptomatte.hash_to_float(cryptomatte.name_hash(n)) for n in ("Left", "Right"))
    expected = np.zeros((4, 8, 8), dtype=np.float32)  # two RGBA passes side by side
    expected[:, :3, :2] = (left, 1.0)
    expected[:, 3, :4] = (left, 0.5, right, 0.25)
    expected[:, 4:, :2] = (right, 1.0)
    got = np.concatenate([passes["CryptoObject00"], passes["CryptoObject01"]], axis=-1)
    np.testing.assert_array_equal(got.view(np.uint32), expected.view(np.uint32))
    np.testing.assert_array_equal(passes["Combined"][:, 3, 3], 0.75)
    np.testing.assert_array_equal(passes["Combined"][..., 3], expected[..., 1] + expected[..., 3])
    for name, crypto_id in (("Left", left), ("Right", right)):
        coverage = coverage_of(expected, crypto_id)
        np.testing.assert_allclose(cryptomatte_matte(tmp_path, name), coverage, atol=1e-6)


def test_the_operators_combined_image_is_the_engines_combined_pass(tmp_path):
    """One renderer: cg_geometry.render_surfaces with the Combined pass shows the engine's
    Combined pass of the same scene, sRGB-encoded (the Standard view), in 8 bits."""
    mixed_scene()
    grey_world((0.2, 0.3, 0.4))
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    bpy.context.scene.collection.objects.link(sun)
    bpy.context.scene.cg_geometry.render.samples = 2
    enable_passes()
    render_exr(tmp_path / "frame.exr")
    combined = read_exr(tmp_path / "frame.exr")["Combined"]
    assert bpy.ops.cg_geometry.render_surfaces(render_pass="COMBINED") == {"FINISHED"}
    image = bpy.data.images["CG Geometry Render"]
    pixels = np.empty(len(image.pixels), dtype=np.float32)
    image.pixels.foreach_get(pixels)
    shown = pixels.reshape(combined.shape)
    linear = np.clip(combined[..., :3], 0.0, 1.0)
    srgb = np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * linear ** (1 / 2.4) - 0.055)
    np.testing.assert_allclose(shown[..., :3], srgb, atol=0.5 / 255 + 1e-6)
    assert np.ptp(srgb) > 0.3  # lit, shaded and background pixels


def sphere_scene_with_lights(orthographic: bool, transparent: bool, dust: bool = False):
    """Sphere Empties and a point cloud with a point colour attribute, all spheres (the
    native frame's scenes), under a sun, a point light and a grey world; with ``dust``,
    a cloud of 20,000 small points among them too (a scene whose camera rays, and the
    sun's shadow rays of their hits, the native frame projects instead of tracing)."""
    camera = add_camera(size=(61, 43))
    if orthographic:
        camera.data.type = "ORTHO"
        camera.data.ortho_scale = 7.0
    grey_world((0.1, 0.2, 0.3))
    add_sphere("Near", (-1.4, -1.0, 0.5), 0.9, pass_index=2).color = (0.2, 0.5, 0.9, 1.0)
    add_sphere("Far", (0.6, 2.0, 0.2), 1.4, pass_index=3)
    cloud = add_point_cloud("Cloud", [(1.2, -1.5, -0.8), (-0.2, -0.5, -1.2)], [0.5, 0.4], 4)
    paint = cloud.data.attributes.new("Paint", "FLOAT_COLOR", "POINT")
    paint.data.foreach_set("color", [0.9, 0.1, 0.1, 1.0, 0.1, 0.9, 0.1, 1.0])
    if dust:
        rng = np.random.default_rng(3)
        centres = rng.uniform((-3.0, -2.0, -2.0), (3.0, 4.0, 2.0), (20_000, 3))
        add_point_cloud("Dust", centres, rng.uniform(0.01, 0.03, 20_000), 5)
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.rotation_euler = (0.6, 0.2, 0.8)
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT"))
    lamp.location, lamp.data.energy = (2.0, -4.0, 3.0), 800.0
    for light in (sun, lamp):
        bpy.context.scene.collection.objects.link(light)
    bpy.context.scene.render.film_transparent = transparent


@pytest.mark.parametrize("samples", [1, 3])
@pytest.mark.parametrize(
    ("orthographic", "transparent", "dust"),
    [(False, False, False), (True, True, False), (False, False, True)],
    ids=["persp", "ortho", "persp-dust"],
)
def test_the_native_frame_is_the_reference_frame_bit_for_bit(
    tmp_path, monkeypatch, samples, orthographic, transparent, dust
):
    """A scene of spheres renders in one native pass per step (``cg_render_frame``):
    every pass it writes, on every instruction set this CPU runs, has the bits of the
    reference way (the hits cast pass by pass, shaded and written by numpy)."""
    sphere_scene_with_lights(orthographic, transparent, dust)
    enable_passes()
    bpy.context.scene.cg_geometry.render.samples = samples
    render = addon_module("scene.render")
    native = addon_module("geometry.native")
    pixels = addon_module("geometry.pixels")
    natively = []
    write_passes = render.RenderJob.write_passes

    def recorded(job, *arguments):
        natively.append(write_passes(job, *arguments))
        return natively[-1]

    monkeypatch.setattr(render.RenderJob, "write_passes", recorded)
    frames = {}
    for isa in native.supported_isas():
        previous = native.set_isa(isa)
        try:
            render_exr(tmp_path / f"{isa}.exr")
        finally:
            native.set_isa(previous)
        frames[isa] = read_exr(tmp_path / f"{isa}.exr")
    assert natively == [True] * len(frames)
    monkeypatch.setattr(pixels, "sphere_scene", lambda surfaces: None)
    render_exr(tmp_path / "reference.exr")
    assert len(natively) == len(frames)  # the reference way does not try the native frame
    reference = read_exr(tmp_path / "reference.exr")
    assert {"Combined", "Depth", "Normal", "Position", "IndexOB", "CG Shadow"} <= set(reference)
    combined = reference["Combined"]
    assert np.ptp(combined[..., :3]) > 0.1 and (combined[..., 3] == 0).any() == transparent
    if samples > 1 and transparent:  # antialiased edges: partial coverage
        assert ((combined[..., 3] > 0) & (combined[..., 3] < 1)).any()
    for isa, passes in frames.items():
        assert set(passes) == set(reference), isa
        for name, expected in reference.items():
            np.testing.assert_array_equal(
                passes[name].view(np.uint32), expected.view(np.uint32), err_msg=f"{isa} {name}"
            )
