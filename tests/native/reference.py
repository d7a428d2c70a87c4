# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Reference cases for ``native/tests/check_reference.c``, computed by the numpy backend.

Each case names a library entry point, holds its inputs and the outputs the numpy
reference gives for them (format in the C file's header comment). The scenes cover
what the bit-identity promise is about: random rays and spheres, rays starting inside
spheres, grazing rays, huge and tiny spheres together, camera rays from one origin
(the BVH's shared-origin path), finite ``t`` intervals (every hit too, with and
without the BVH and ``max_hits``), every quadric shape,
clipped and transformed, and the point queries on spheres and ellipsoids, on one and on
several threads.
"""

import pathlib
import struct

import numpy as np

from addon.geometry import (
    CameraParameters,
    SceneSurfaces,
    SphereGroup,
    kernel,
    point_queries,
    quadrics,
    queries,
    set_backend,
)
from addon.geometry.camera import pixel_grid
from addon.geometry.lighting import Light, packed_lights
from addon.geometry.pixels import PixelCaster
from addon.geometry.surfaces import EllipsoidGroup

MAGIC = b"CGREF001"
KINDS = {np.dtype(np.float64): b"d", np.dtype(np.int64): b"q", np.dtype(np.uint8): b"b"}


def _write_case(out, name: str, *arrays) -> None:
    out.write(struct.pack("<I", len(name)) + name.encode() + struct.pack("<I", len(arrays)))
    for value in arrays:
        value = np.ascontiguousarray(value)
        out.write(KINDS[value.dtype] + bytes(7) + struct.pack("<q", value.size))
        out.write(value.astype(value.dtype.newbyteorder("<"), copy=False).tobytes())


def _unit(rng, count):
    v = rng.normal(size=(count, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def sphere_scenes(rng) -> dict:
    """name -> (origins, directions, t_min, t_max, centers, radii)."""
    scenes = {}
    n, m = 96, 40
    centers, radii = rng.uniform(-4, 4, (m, 3)), rng.uniform(0.2, 1.5, m)
    origins = rng.uniform(-6, 6, (n, 3))
    toward = centers[rng.integers(0, m, n)] - origins
    aimed = np.where(rng.random((n, 1)) < 0.5, toward + rng.normal(0, 0.5, (n, 3)), toward)
    scenes["random"] = (
        origins,
        np.where(rng.random((n, 1)) < 0.3, -aimed, aimed),
        0.0,
        np.inf,
        centers,
        radii,
    )
    inside = centers[rng.integers(0, m, n)] + rng.uniform(-0.1, 0.1, (n, 3))
    scenes["inside"] = (inside, _unit(rng, n), 0.0, np.inf, centers, radii)
    # grazing: passing each sphere at its radius, or a hair inside or outside it
    chosen, along = rng.integers(0, m, n), _unit(rng, n)
    side = np.cross(_unit(rng, n), along)
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    offset = radii[chosen] * (1 + rng.choice([-1e-12, 0.0, 1e-12], n))
    start = centers[chosen] - 8 * along + side * offset[:, None]
    scenes["grazing"] = (start, along, 0.0, np.inf, centers, radii)
    huge_tiny_radii = np.where(np.arange(m) % 2 == 0, 1e6, 1e-6)
    scenes["huge_and_tiny"] = (origins * 1e3, toward, 0.0, np.inf, centers * 1e3, huge_tiny_radii)
    t_min, t_max = rng.uniform(0, 0.5, n), rng.uniform(0.5, 2.0, n)
    scenes["intervals"] = (origins, toward, t_min, t_max, centers, radii)
    # camera rays: one origin, a 16 x 16 grid of directions, 300 spheres ahead
    u, v = np.meshgrid(np.linspace(-0.5, 0.5, 16), np.linspace(-0.4, 0.4, 16))
    camera = np.stack([u.ravel(), v.ravel(), -np.ones(u.size)], axis=1)
    cloud = rng.uniform([-6, -5, -30], [6, 5, -5], (300, 3))
    scenes["camera"] = (np.zeros((256, 3)), camera, 0.0, np.inf, cloud, rng.uniform(0.1, 1, 300))
    return scenes


def quadric_list() -> list:
    """Every shape, clipped and transformed."""
    move = np.array([[0.8, -0.6, 0, 0.5], [0.6, 0.8, 0, -1], [0, 0, 1, 2], [0, 0, 0, 1]])
    shear = np.array([[1, 0.3, 0, 0], [0, 1.5, 0, 0], [0, 0, 0.7, -1], [0, 0, 0, 1]])
    return [
        quadrics.sphere(1.5),
        quadrics.ellipsoid(1, 2, 0.5).transformed(move),
        quadrics.cylinder(0.7, z_range=(-1, 1)).transformed(shear),
        quadrics.cone(1.0, z_range=(-2, 0.5)).transformed(move),
        quadrics.paraboloid(0.5, 1.5, z_range=(0, 3)),
        quadrics.hyperboloid_one_sheet(1, 1, 2, z_range=(-1, 1)).transformed(shear),
        quadrics.hyperboloid_two_sheets(1, 2, 1, z_range=(-4, 4)).transformed(move),
    ]


def _params(*values) -> np.ndarray:
    return np.array(values, dtype=np.int64)


def reference_cases(threads: int) -> list[tuple[str, tuple]]:
    """``(entry point, arrays)`` of every case: inputs, parameters, expected outputs."""
    rng = np.random.default_rng(20261216)
    cases = []
    for scene in sphere_scenes(rng).values():
        o, d, centers, radii = (
            np.ascontiguousarray(a, dtype=np.float64) for a in (*scene[:2], *scene[4:])
        )
        bounds = (np.broadcast_to(b, len(o)).astype(np.float64) for b in scene[2:4])
        rays = (o, d, *bounds, centers, radii)
        t, index = kernel.nearest_hits_brute_force(o, d, centers, radii, *rays[2:4])
        occluded = (index >= 0).astype(np.uint8)
        hits = kernel.hits_from_nearest(o, d, centers, t.copy(), index.copy())
        for count in (1, threads):
            cases += [
                ("spheres_nearest_brute", (*rays, _params(count), t, index)),
                ("spheres_occluded_brute", (*rays, _params(count), occluded)),
                ("bvh_occluded", (*rays, _params(count), occluded)),
                (
                    "spheres_hit_geometry",
                    (o, d, t, index, centers, _params(count), hits.point, hits.normal),
                ),
            ]
            for shared in (0, 1) if np.all(o == o[0]) else (0,):
                cases.append(("bvh_nearest", (*rays, _params(count, shared), t, index)))
            for max_hits, bvh in ((-1, 0), (-1, 1), (1, 1), (3, 0)):
                every = queries.all_hits_numpy(
                    o, d, centers, radii, *rays[2:4], None if max_hits < 0 else max_hits
                )
                entering = every.entering.astype(np.uint8)
                params = _params(count, max_hits, bvh)
                cases.append(("spheres_all_hits", (*rays, params, *every[:3], entering)))
    cases += render_cases(rng, threads)
    shapes = quadric_list()
    packed = quadrics._native_layout(quadrics._pack(shapes))
    o, d = rng.uniform(-5, 5, (128, 3)), _unit(rng, 128)
    hits = quadrics.intersect_rays_quadrics(o, d, shapes)
    rays = (o, d, np.zeros(128), np.full(128, np.inf), packed)
    for count in (1, threads):
        cases.append(("quadrics_nearest", (*rays, _params(count), hits.t, hits.index)))
    cases += point_query_cases(rng, threads)
    return cases


def point_query_cases(rng, threads: int) -> list[tuple[str, tuple]]:
    """``bvh_closest`` and ``ellipsoids_closest`` cases: points around spheres (some at a
    centre, some on a surface) and around ellipsoids (some on their axes and planes)."""
    centers, radii = rng.uniform(-4, 4, (60, 3)), rng.uniform(0.2, 1.5, 60)
    points = np.concatenate(
        [
            rng.uniform(-6, 6, (150, 3)),
            centers[:5],
            centers[5:10] + radii[5:10, None] * _unit(rng, 5),
        ]
    )
    spheres = point_queries.closest_points_spheres(points, centers, radii)
    matrices = np.tile(np.eye(4), (4, 1, 1))
    matrices[:, :3, :3] = rng.normal(size=(4, 3, 3))
    matrices[0, :3, :3] = np.diag([3.0, 2.0, 1.0])
    matrices[:, :3, 3] = rng.uniform(-3, 3, (4, 3))
    frames = point_queries.EllipsoidFrames.from_matrices(matrices)
    axes = matrices[0, :3, 3] + np.array([[3.0, 0, 0], [0, 1.0, 0], [0, 0, 0.5], [1.0, 1.0, 0]])
    around = np.concatenate([rng.uniform(-5, 5, (120, 3)), matrices[:, :3, 3], axes])
    ellipsoids = point_queries.closest_points(
        around, SceneSurfaces(ellipsoids=EllipsoidGroup(matrices))
    )
    cases = []
    for count in (1, threads):
        for name, inputs, result in (
            ("bvh_closest", (points, centers, radii), spheres),
            ("ellipsoids_closest", (around, frames.packed()), ellipsoids),
        ):
            outputs = (result.distance, result.point, result.normal, result.index, result.inside)
            cases.append((name, (*inputs, _params(count), *outputs)))
    return cases


def render_cases(rng, threads: int) -> list[tuple[str, tuple]]:
    """``render_spheres`` cases: a perspective camera with a sun and a point light, an
    orthographic one without lights, both computed by the reference pipeline."""
    centers, radii = rng.uniform(-6, 6, (200, 3)), rng.uniform(0.2, 1.2, 200)
    surfaces = SceneSurfaces(spheres=SphereGroup(centers, radii))
    matrix = np.array([[1, 0, 0, 0.3], [0, 0, -1, -25], [0, 1, 0, 0.1], [0, 0, 0, 1.0]])
    lights = [
        Light("SUN", np.array([0.3, -0.6, 0.7]), np.array([1.0, 0.9, 0.8]), 3.0),
        Light("POINT", np.array([1.0, -9.0, 5.0]), np.array([0.4, 0.6, 1.0]), 500.0),
    ]
    cases = []
    for orthographic, shining in ((False, lights), (True, None)):
        camera = CameraParameters(
            matrix, (24, 16), orthographic=orthographic, ortho_scale=14.0, clip=(0.5, 80.0)
        )
        hits = PixelCaster(camera, surfaces, shining).cast(0, 24 * 16)
        grid = pixel_grid(camera)
        frame = np.concatenate([grid.rotation.ravel(), grid.location])
        packed = packed_lights(shining) if shining else np.zeros((0, 8))
        index = np.where(hits.owner >= 0, hits.owner, -1)
        inputs = (centers, radii, grid.x, grid.y, frame, np.array(grid.clip), packed)
        light = hits.light if shining else np.zeros(0)
        for count in (1, threads):
            params = _params(count, int(orthographic))
            cases.append(("render_spheres", (*inputs, params, hits.t, index, hits.normal, light)))
    return cases


def numpy_cases(threads: int = 3) -> list[tuple[str, tuple]]:
    """:func:`reference_cases` computed on the numpy backend (whichever was chosen)."""
    previous = set_backend("numpy")
    try:
        return reference_cases(threads)
    finally:
        set_backend(previous)


def write_reference(path: pathlib.Path, cases: list[tuple[str, tuple]]) -> None:
    """Write ``cases`` in the format ``check_reference.c`` reads."""
    with open(path, "wb") as out:
        out.write(MAGIC)
        for name, arrays in cases:
            _write_case(out, name, *arrays)
