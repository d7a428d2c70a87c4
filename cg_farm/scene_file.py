# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""A ray-casting scene as a ``.npz`` file: its arrays checked, and its surfaces built.

The arrays (every one optional, at least one surface in all):

========================  ============  ==============================================
``sphere_centers``        ``(K, 3)``    with ``sphere_radii`` ``(K,)``, radii > 0
``ellipsoid_matrices``    ``(E, 4, 4)`` unit spheres under affine world matrices
``point_positions``       ``(P, 3)``    with ``point_radii`` ``(P,)``: a point cloud
``quadric_forms``         ``(Q, 4, 4)`` with ``quadric_to_world`` ``(Q, 4, 4)`` and,
                                        optionally, ``quadric_z_ranges`` ``(Q, 2)``
========================  ============  ==============================================

A hit's ``group`` is the position of its kind in :data:`GROUPS` and its ``index`` the
element within that kind's arrays. :func:`read_scene` checks names, shapes, dtypes and
finiteness on the client, so a bad file is refused before any worker sees it; the
workers get a :class:`addon.geometry.ray_scene.RayScene` of the surfaces
(:func:`build_ray_scene`), built once per worker.
"""

import hashlib
import pathlib

import numpy as np

from .errors import FarmInputError

GROUPS = ("sphere", "ellipsoid", "point", "quadric")
SHAPES = {
    "sphere_centers": (None, 3),
    "sphere_radii": (None,),
    "ellipsoid_matrices": (None, 4, 4),
    "point_positions": (None, 3),
    "point_radii": (None,),
    "quadric_forms": (None, 4, 4),
    "quadric_to_world": (None, 4, 4),
    "quadric_z_ranges": (None, 2),
}
# Arrays that come in pairs (or a triple) of one length.
TOGETHER = (
    ("sphere_centers", "sphere_radii"),
    ("point_positions", "point_radii"),
    ("quadric_forms", "quadric_to_world"),
)


def _shape_text(shape) -> str:
    return "(" + ", ".join("N" if n is None else str(n) for n in shape) + ")"


def check_array(name: str, array, shape, where: str) -> np.ndarray:
    """``array`` as C-contiguous float64 of ``shape`` (None: any length), finite; else a
    :class:`FarmInputError` that names ``where`` and ``name``."""
    array = np.asarray(array)
    if array.dtype.kind not in "fiu":
        raise FarmInputError(f"{where}: {name} has dtype {array.dtype}, not a real number type")
    if array.ndim != len(shape) or any(
        n is not None and n != m for n, m in zip(shape, array.shape, strict=True)
    ):
        raise FarmInputError(f"{where}: {name} has shape {array.shape}, not {_shape_text(shape)}")
    array = np.ascontiguousarray(array, dtype=np.float64)
    bad = (
        np.flatnonzero(~np.isfinite(array.reshape(len(array), -1)).all(axis=1))
        if array.size
        else []
    )
    if len(bad):
        raise FarmInputError(f"{where}: {name}[{bad[0]}] is NaN or infinite")
    return array


def read_scene(path) -> dict[str, np.ndarray]:
    """The checked arrays of the scene file ``path`` (see the module docstring)."""
    file = pathlib.Path(path)
    if not file.is_file():
        raise FarmInputError(f"scene {file}: no such file")
    try:
        with np.load(file, allow_pickle=False) as archive:
            raw = {name: archive[name] for name in archive.files}
    except (OSError, ValueError, EOFError) as error:
        raise FarmInputError(f"scene {file}: not a .npz file of arrays ({error})") from None
    return check_scene(raw, f"scene {file}")


def check_scene(raw: dict, where: str = "scene") -> dict[str, np.ndarray]:
    """The scene arrays ``raw`` (name -> array, see the module docstring) checked and as
    C-contiguous float64, or :class:`FarmInputError` naming ``where`` and the array."""
    unknown = sorted(set(raw) - set(SHAPES))
    if unknown:
        raise FarmInputError(f"{where}: unknown array {unknown[0]!r} (known: {', '.join(SHAPES)})")
    arrays = {name: check_array(name, raw[name], SHAPES[name], where) for name in raw}
    for names in (*TOGETHER, ("quadric_forms", "quadric_z_ranges")):
        present = [name for name in names if name in arrays]
        if names[-1] == "quadric_z_ranges" and names[-1] not in arrays:
            continue
        if present and len(present) < len(names):
            missing = next(name for name in names if name not in arrays)
            raise FarmInputError(f"{where}: {present[0]} needs {missing} too")
        if len({len(arrays[name]) for name in present}) > 1:
            raise FarmInputError(f"{where}: {' and '.join(present)} differ in length")
    if not any(len(array) for array in arrays.values()):
        raise FarmInputError(f"{where}: no surface")
    try:
        build_surfaces(arrays)
    except (ValueError, ArithmeticError) as error:  # the geometry core's checks
        raise FarmInputError(f"{where}: {error}") from None
    return arrays


def scene_sha256(arrays: dict[str, np.ndarray]) -> str:
    digest = hashlib.sha256()
    for name in sorted(arrays):
        digest.update(name.encode() + repr(arrays[name].shape).encode())
        digest.update(arrays[name].tobytes())
    return digest.hexdigest()


def build_surfaces(arrays: dict[str, np.ndarray]):
    """The :class:`addon.geometry.SceneSurfaces` of checked scene arrays, groups in the
    order of :data:`GROUPS`."""
    from addon.geometry import EllipsoidGroup, SceneSurfaces, SphereGroup
    from addon.geometry.quadrics import Quadric, QuadricGroup
    from addon.geometry.surfaces import PointGroup

    def spheres(kind, centers, radii):
        return kind(arrays.get(centers, np.zeros((0, 3))), arrays.get(radii, np.zeros(0)))

    forms = arrays.get("quadric_forms", np.zeros((0, 4, 4)))
    to_world = arrays.get("quadric_to_world", np.zeros((0, 4, 4)))
    z_ranges = arrays.get("quadric_z_ranges")
    quadrics = [
        Quadric(form, matrix, None if z_ranges is None else tuple(z_ranges[index]))
        for index, (form, matrix) in enumerate(zip(forms, to_world, strict=True))
    ]
    return SceneSurfaces(
        spheres=spheres(SphereGroup, "sphere_centers", "sphere_radii"),
        ellipsoids=EllipsoidGroup(arrays.get("ellipsoid_matrices", np.zeros((0, 4, 4)))),
        extra=(spheres(PointGroup, "point_positions", "point_radii"), QuadricGroup(quadrics)),
    )


def build_ray_scene(arrays: dict[str, np.ndarray]):
    """The :class:`addon.geometry.ray_scene.RayScene` of checked scene arrays: built
    where it is made, and again where it is unpickled (once per worker)."""
    from addon.geometry.ray_scene import RayScene

    return RayScene(build_surfaces(arrays))
