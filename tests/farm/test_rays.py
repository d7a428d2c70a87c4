# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Ray batches on a local cluster of 2 worker processes: bit for bit one process.

The reference is :func:`addon.geometry.cast_scene` (or ``scene_occluded``) on every ray
in one call in this process. 2^18 rays in 8 chunks from memory-mapped ``.npy`` files, and
2^24 (``-m farm_long``: 80-130 s on the shared 2-core machine);
smaller batches for ``dask.array`` rays, one ``(N, 6)`` file, the occlusion and hit-count
modes (against a :class:`RayScene` in this process) and
rays that cannot be cast (the error names the file and the ray range, and no output
file is left).
"""

import numpy as np
import pytest

from addon.geometry import cast_scene
from addon.geometry.queries import scene_occluded
from addon.geometry.ray_scene import RayScene
from cg_farm import FarmInputError, cast_dask, cast_files
from cg_farm.scene_file import build_surfaces

NEAREST = ("t", "index", "group", "point", "normal")


@pytest.fixture(scope="module")
def scene(tmp_path_factory) -> dict:
    """Spheres, two ellipsoids and a point cloud in a 10-unit box."""
    random = np.random.default_rng(24)
    stretched = np.tile(np.eye(4), (2, 1, 1))
    stretched[:, :3, :3] *= [[1.5, 0.5, 0.8]]
    stretched[:, :3, 3] = [[3, 3, 3], [-3, -3, 3]]
    return {
        "sphere_centers": random.uniform(-5, 5, (64, 3)),
        "sphere_radii": random.uniform(0.2, 0.8, 64),
        "ellipsoid_matrices": stretched,
        "point_positions": random.uniform(-5, 5, (200, 3)),
        "point_radii": np.full(200, 0.1),
    }


def write_rays(folder, count: int, seed: int = 1):
    """``count`` incoherent rays from a 12-unit box in random directions."""
    folder.mkdir(parents=True, exist_ok=True)
    random = np.random.default_rng(seed)
    np.save(folder / "origins.npy", random.uniform(-6, 6, (count, 3)))
    np.save(folder / "directions.npy", random.normal(size=(count, 3)))
    return folder


def assert_nearest_equal(folder, reference):
    for name in NEAREST:
        written = np.load(folder / f"{name}.npy", mmap_mode="r")
        assert written.tobytes() == np.ascontiguousarray(getattr(reference, name)).tobytes(), name
        del written


@pytest.mark.parametrize("count", [1 << 18, pytest.param(1 << 24, marks=pytest.mark.farm_long)])
def test_rays_in_chunks_over_2_workers_equal_one_process(local_client, scene, tmp_path, count):
    rays = write_rays(tmp_path / "rays", count)
    origins, directions = (
        np.load(rays / f"{name}.npy", mmap_mode="r") for name in ("origins", "directions")
    )
    summary = cast_files(local_client, scene, rays, tmp_path / "out", chunk=count // 8)
    assert (summary.count, summary.retried, len(summary.workers)) == (count, 0, 2)
    reference = cast_scene(build_surfaces(scene), origins, directions)
    assert 0.2 < summary.hits / summary.count < 0.95  # a scene that is hit and missed
    assert summary.hits == np.count_nonzero(reference.index >= 0)
    assert set(np.unique(reference.group)) == {-1, 0, 1, 2}  # every kind of surface hit
    assert_nearest_equal(tmp_path / "out", reference)
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == sorted(
        f"{n}.npy" for n in NEAREST
    )


def test_one_ray_file_and_the_occlusion_and_count_modes(local_client, scene, tmp_path):
    random = np.random.default_rng(3)
    both = np.hstack([random.uniform(-6, 6, (5000, 3)), random.normal(size=(5000, 3))])
    np.save(tmp_path / "rays.npy", both)
    surfaces = build_surfaces(scene)
    cast_files(local_client, scene, tmp_path / "rays.npy", tmp_path / "nearest", chunk=999)
    assert_nearest_equal(tmp_path / "nearest", cast_scene(surfaces, both[:, :3], both[:, 3:]))
    cast_files(
        local_client, scene, tmp_path / "rays.npy", tmp_path / "occluded", "occluded", chunk=999
    )
    occluded = np.load(tmp_path / "occluded" / "occluded.npy")
    assert np.array_equal(occluded, scene_occluded(surfaces, both[:, :3], both[:, 3:]))
    cast_files(local_client, scene, tmp_path / "rays.npy", tmp_path / "counts", "counts", chunk=999)
    counts = np.load(tmp_path / "counts" / "count.npy")
    reference = RayScene(surfaces).all_hits(both[:, :3], both[:, 3:]).counts()
    assert np.array_equal(counts, reference) and counts.max() >= 4  # entering and leaving
    assert np.array_equal(counts > 0, occluded)


def test_dask_array_rays_equal_one_process(local_client, scene):
    import dask.array as da

    random = np.random.default_rng(5)
    origins, directions = random.uniform(-6, 6, (1 << 16, 3)), random.normal(size=(1 << 16, 3))
    result = cast_dask(
        scene,
        da.from_array(origins, chunks=(10_000, 3)),
        da.from_array(directions, chunks=(10_000, 3)),
    )
    assert result.numblocks == (7,) and result.dtype.names == NEAREST
    computed = local_client.compute(result).result(timeout=120)
    reference = cast_scene(build_surfaces(scene), origins, directions)
    for name in NEAREST:
        assert computed[name].tobytes() == np.ascontiguousarray(getattr(reference, name)).tobytes()


def test_rays_that_cannot_be_cast_name_their_range_and_leave_nothing(local_client, scene, tmp_path):
    rays = write_rays(tmp_path / "rays", 40_000)
    origins = np.load(rays / "origins.npy")
    origins[23_456, 1] = np.nan
    np.save(rays / "origins.npy", origins)
    output = tmp_path / "out"
    with pytest.raises(
        FarmInputError, match=r"rays .*rays, rays 20000-29999: ray 23456 is NaN or infinite"
    ):
        cast_files(local_client, scene, rays, output, chunk=10_000)
    assert list(output.iterdir()) == []

    origins[23_456, 1] = 0.0
    np.save(rays / "origins.npy", origins)
    directions = np.load(rays / "directions.npy")
    directions[31_000] = 0.0
    np.save(rays / "directions.npy", directions)
    with pytest.raises(FarmInputError, match=r"rays 30000-39999: .*direction"):
        cast_files(local_client, scene, rays, output, chunk=10_000)
    assert list(output.iterdir()) == []

    import dask.array as da

    with pytest.raises(FarmInputError, match=r"dask.array rays, rays 30000-39999"):
        local_client.compute(
            cast_dask(
                scene,
                da.from_array(origins, chunks=(10_000, 3)),
                da.from_array(directions, chunks=(10_000, 3)),
            )
        ).result(timeout=120)
