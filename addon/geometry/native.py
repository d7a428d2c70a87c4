# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The compiled ray casting backend (``native/`` in the repository), loaded with ctypes.

The library holds C11 kernels with the same float64 arithmetic as :mod:`.kernel` and
:mod:`.quadrics` (so the same bits): brute force and a 4-wide BVH for spheres, nearest,
any and every hit, points and normals of sphere hits, brute force for quadrics. It is loaded
once, on first use, from the first of:

1. the file named by the environment variable ``CG_GEOMETRY_NATIVE_LIB`` (when it is
   set, nothing else is tried);
2. the importable package ``cg_geometry_native`` (shipped in the per-platform wheel of
   the extension), through its ``library_path()``;
3. a development build in ``native/build/<platform-tag>/`` of the repository.

A library that is missing, of the wrong architecture or of another ABI version is not
an error here: :func:`load` returns ``None`` and :func:`load_error` says why, and the
numpy backend runs (see :mod:`.backend`). The search is :mod:`.native_library`.

The wrappers check every array (dtype, C order, shapes) before the call, so the C code,
which checks sizes and pointers only, never reads or writes out of bounds.
"""

import ctypes
import os
from functools import cache

import numpy as np

from .native_library import library_candidates, platform_tag

ABI_VERSION = 1
QUADRIC_DOUBLES = 36
ELLIPSOID_DOUBLES = 15
# Below this many ray/sphere pairs (or this many spheres) brute force beats building a BVH.
BRUTE_FORCE_PAIRS = 1 << 14
BRUTE_FORCE_SPHERES = 4

_double_p = ctypes.POINTER(ctypes.c_double)
_int64_p = ctypes.POINTER(ctypes.c_int64)
_uint8_p = ctypes.POINTER(ctypes.c_uint8)
_i64, _i32 = ctypes.c_int64, ctypes.c_int32
_RAYS = [_i64, _double_p, _double_p, _double_p, _double_p]
# n, origins, directions, the number of (t_min, t_max) pairs (n or 1), t_min, t_max
_BOUNDED_RAYS = [_i64, _double_p, _double_p, _i64, _double_p, _double_p]
# distance, point, normal, index and inside count of point queries
_CLOSEST_OUT = [_double_p, _double_p, _double_p, _int64_p, ctypes.POINTER(ctypes.c_int32)]
# t, index, point, normal, group, owner and element of cg_bvh_nearest_hits
_HITS_OUT = [_double_p, _int64_p, _double_p, _double_p, _int64_p, _int64_p, _int64_p]
_SIGNATURES = {
    "cg_abi_version": (_i32, []),
    "cg_processor_count": (_i32, []),
    "cg_spheres_nearest_brute": (
        _i32,
        [*_RAYS, _i64, _double_p, _double_p, _double_p, _int64_p, _i32],
    ),
    "cg_spheres_occluded_brute": (_i32, [*_RAYS, _i64, _double_p, _double_p, _uint8_p, _i32]),
    "cg_spheres_hit_geometry": (
        _i32,
        [
            _i64,
            _double_p,
            _double_p,
            _double_p,
            _int64_p,
            _i64,
            _double_p,
            _double_p,
            _double_p,
            _i32,
        ],
    ),
    "cg_bvh_build_threads": (ctypes.c_void_p, [_i64, _double_p, _double_p, _i32]),
    "cg_bvh_free": (None, [ctypes.c_void_p]),
    "cg_camera_terms_new": (ctypes.c_void_p, [ctypes.c_void_p, _double_p, _i32]),
    "cg_camera_terms_free": (None, [ctypes.c_void_p]),
    "cg_bvh_bytes": (_i64, [ctypes.c_void_p]),
    "cg_bvh_digest": (ctypes.c_uint64, [ctypes.c_void_p]),
    "cg_bvh_nearest": (_i32, [ctypes.c_void_p, *_RAYS, _i32, _double_p, _int64_p, _i32]),
    "cg_bvh_nearest_projected": (_i32, [ctypes.c_void_p, *_RAYS, _double_p, _int64_p, _i32]),
    "cg_bvh_projects": (_i32, [ctypes.c_void_p, _i64]),
    "cg_bvh_nearest_hits": (
        _i32,
        [ctypes.c_void_p, *_BOUNDED_RAYS, _double_p, _int64_p, _int64_p, _i64, *_HITS_OUT, _i32],
    ),
    "cg_bvh_occluded": (_i32, [ctypes.c_void_p, *_RAYS, _uint8_p, _i32]),
    "cg_bvh_occluded_bounds": (_i32, [ctypes.c_void_p, *_BOUNDED_RAYS, _uint8_p, _i32]),
    "cg_bvh_occluded_parallel": (_i32, [ctypes.c_void_p, *_RAYS, _uint8_p, _i32]),
    "cg_rows_scan": (_i32, [_i64, _double_p, _double_p, _double_p, _i32]),
    "cg_quadrics_nearest": (_i32, [*_RAYS, _i64, _double_p, _double_p, _int64_p, _i32]),
    "cg_bvh_closest": (_i32, [ctypes.c_void_p, _i64, _double_p, *_CLOSEST_OUT, _i32]),
    "cg_ellipsoids_closest": (_i32, [_i64, _double_p, _i64, _double_p, *_CLOSEST_OUT, _i32]),
    "cg_spheres_all_hits_count": (
        _i32,
        [ctypes.c_void_p, *_RAYS, _i64, _double_p, _double_p, _i64, _int64_p, _i32],
    ),
    "cg_spheres_all_hits_fill": (
        _i32,
        [
            ctypes.c_void_p,
            *_RAYS,
            _i64,
            _double_p,
            _double_p,
            _i64,
            _int64_p,
            _i64,
            _double_p,
            _int64_p,
            _uint8_p,
            _i32,
        ],
    ),
    "cg_render_spheres": (
        _i32,
        [
            ctypes.c_void_p,
            _i64,
            _double_p,
            _i64,
            _i64,
            _double_p,
            _double_p,
            _double_p,
            _i32,
            ctypes.c_double,
            ctypes.c_double,
            _i64,
            _i64,
            _i64,
            _double_p,
            _double_p,
            _int64_p,
            _double_p,
            _double_p,
            _double_p,
            ctypes.POINTER(ctypes.c_float),
            ctypes.c_void_p,
            _i32,
        ],
    ),
    "cg_render_frame": (
        _i32,
        [ctypes.c_void_p, _i64, _double_p, _i64, _i64, _i64, _double_p, _double_p]
        + [_double_p, _i32, ctypes.c_double, ctypes.c_double, _i64, _i64, _i64, _double_p]
        + [_double_p, _double_p, _i32]
        + [ctypes.POINTER(ctypes.c_float)] * 5
        + [_i64, ctypes.POINTER(ctypes.c_float), ctypes.POINTER(ctypes.c_float), _i64]
        + [ctypes.c_void_p, _i32],
    ),
    "cg_bvh_ambient_occlusion": (
        _i32,
        [
            ctypes.c_void_p,
            _i64,
            _double_p,
            _double_p,
            _int64_p,
            _i64,
            ctypes.c_double,
            ctypes.c_uint64,
            _double_p,
            _i32,
        ],
    ),
}
RENDER_LIGHT_DOUBLES = 8
_ERRORS = {
    -1: "an array size is out of range",
    -2: "a required array is missing",
    -3: "out of memory",
    -4: "the CPU lacks the instruction set",
    -5: "the rays do not suit the method",
}
UNSUITED = -5  # CG_ERR_UNSUITED
# The instruction-set variants (``CG_ISA_*`` of cg_geometry.h, in that order), the CPU
# features each needs (``CG_CPU_*`` bits), and the variable that forces one.
ISAS = ("baseline", "avx2", "avx512")
ISA_ENV = "CG_GEOMETRY_ISA"
_CPU_FEATURES = {
    "AVX (with the system's YMM state)": 1 << 1,
    "AVX2": 1 << 2,
    "BMI2": 1 << 3,
    "AVX-512F (with the system's ZMM state)": 1 << 4,
    "AVX-512VL": 1 << 5,
    "AVX-512BW": 1 << 6,
    "AVX-512DQ": 1 << 7,
    "POPCNT": 1 << 8,
}
_ISA_NEEDS = {
    "baseline": (),
    "avx2": ("AVX (with the system's YMM state)", "AVX2", "BMI2", "POPCNT"),
}
_ISA_NEEDS["avx512"] = (*_ISA_NEEDS["avx2"], *list(_CPU_FEATURES)[3:7])
# Optional entry points: a library built before the ISA variants lacks them (it runs its
# baseline kernels, and says so).
_ISA_SIGNATURES = {
    "cg_cpu_features": (_i32, []),
    "cg_isa_supported": (_i32, [_i32]),
    "cg_isa_select": (_i32, [_i32]),
    "cg_isa_active": (_i32, []),
}


class NativeError(RuntimeError):
    """The native library refused a call (a size, a missing array, memory)."""


@cache
def _loaded():
    """``(library, None)`` or ``(None, reason)``, decided once per process."""
    reasons = []
    for path in library_candidates():
        if not path.is_file():
            reasons.append(f"{path}: no such file")
            continue
        try:
            library = ctypes.CDLL(str(path))
            for name, (result, arguments) in _SIGNATURES.items():
                function = getattr(library, name)
                function.restype, function.argtypes = result, arguments
        except (OSError, AttributeError) as error:
            reasons.append(f"{path}: {error}")
            continue
        version = library.cg_abi_version()
        if version != ABI_VERSION:
            reasons.append(f"{path}: ABI version {version}, this add-on needs {ABI_VERSION}")
            continue
        _bind_isa(library)
        requested = os.environ.get(ISA_ENV, "").strip().lower()
        if requested:
            try:
                _select_isa(library, requested)
            except (ValueError, NativeError) as error:
                return None, f"{ISA_ENV}={requested}: {error}"
        return library, None
    return None, f"no native library for {platform_tag()} ({'; '.join(reasons)})"


def _bind_isa(library) -> None:
    for name, (result, arguments) in _ISA_SIGNATURES.items():
        function = getattr(library, name, None)
        if function is None:
            return
        function.restype, function.argtypes = result, arguments
    library.has_isa_variants = True


def _has_variants(library) -> bool:
    return getattr(library, "has_isa_variants", False)


def _missing_features(library, name: str) -> list[str]:
    features = library.cg_cpu_features() if _has_variants(library) else 0
    return [feature for feature in _ISA_NEEDS[name] if not features & _CPU_FEATURES[feature]]


def _select_isa(library, name: str) -> None:
    if name not in ISAS:
        raise ValueError(f"the instruction set must be one of {', '.join(ISAS)}, not {name!r}")
    if not _has_variants(library):
        if name != "baseline":
            raise NativeError(f"this native library ({platform_tag()}) has no {name} variant")
        return
    status = library.cg_isa_select(ISAS.index(name))
    if status != 0:
        missing = _missing_features(library, name)
        if missing:
            raise NativeError(f"this CPU cannot run {name}: it lacks {', '.join(missing)}")
        raise NativeError(f"this native library ({platform_tag()}) has no {name} variant")


def load():
    """The loaded library (a ``ctypes.CDLL``), or ``None`` when it cannot be loaded."""
    return _loaded()[0]


def load_error() -> str | None:
    """Why the library did not load (it names the platform), or ``None`` if it did."""
    return _loaded()[1]


def isa() -> str:
    """The instruction set the native kernels run on (``"baseline"``, ``"avx2"`` or
    ``"avx512"``; a library built without the variants runs ``"baseline"``).

    Raises
    ------
    NativeError
        When the library is not loaded.
    """
    library = _library()
    return ISAS[library.cg_isa_active()] if _has_variants(library) else "baseline"


def isa_note() -> str:
    """``isa()`` with, for a library without the variants, a word on why."""
    name = isa()
    return name if _has_variants(_library()) else f"{name}: this library has no ISA variants"


def supported_isas() -> tuple[str, ...]:
    """The instruction sets this CPU and library can run (``"baseline"`` always)."""
    library = _library()
    if not _has_variants(library):
        return ("baseline",)
    return tuple(name for code, name in enumerate(ISAS) if library.cg_isa_supported(code))


def set_isa(name: str) -> str:
    """Run the native kernels on ``name`` from now on (the whole process; every
    instruction set gives the same bits); returns the previous one.

    The start-up choice is AVX2 where the CPU has it (AVX-512, the same traversal
    compiled for it, measured no faster), else the baseline, or the one the environment
    variable ``CG_GEOMETRY_ISA`` names. Not to be called while other threads cast rays.

    Raises
    ------
    ValueError
        For a name not in :data:`ISAS`.
    NativeError
        When the library is not loaded, lacks the variant, or the CPU lacks a feature
        the variant needs (the message names it).
    """
    library = _library()
    previous = isa()
    _select_isa(library, name)
    return previous


def _library():
    library = load()
    if library is None:
        raise NativeError(load_error())
    return library


def thread_count(threads: int | None) -> int:
    """``threads`` checked (a positive int), or every core (``os.cpu_count()``) for None."""
    if threads is None:
        return os.cpu_count() or 1
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ValueError(f"threads must be a positive integer or None, not {threads!r}")
    return int(threads)


def _array(value, dtype, shape, name):
    """``value`` itself if it is a C-contiguous array of ``dtype`` and ``shape`` (None: any
    length in that axis); anything else is a programming error in the caller."""
    if not (
        isinstance(value, np.ndarray)
        and value.dtype == dtype
        and value.flags.c_contiguous
        and value.ndim == len(shape)
        and all(want is None or got == want for got, want in zip(value.shape, shape, strict=True))
    ):
        raise TypeError(f"{name} must be a C-contiguous {np.dtype(dtype)} array of shape {shape}")
    return value


def _pointer(array, kind):
    return array.ctypes.data_as(kind)


def _uniform(bounds, count: int) -> bool:
    """Whether ``bounds`` is one float64 value broadcast to ``count`` rays (stride 0, as
    :class:`.ray_scene.RayScene` passes a scalar interval)."""
    return (
        isinstance(bounds, np.ndarray)
        and bounds.dtype == np.float64
        and bounds.shape == (count,)
        and bounds.strides == (0,)
    )


def _bounded_rays(origins, directions, t_min, t_max):
    """``(count, pairs, pointers)`` of checked rays: ``pairs`` 1 when ``t_min`` and
    ``t_max`` are each one value broadcast to every ray (the C entry points that take a
    pair count then read one pair), else ``count``."""
    count = len(_array(origins, np.float64, (None, 3), "origins"))
    _array(directions, np.float64, (count, 3), "directions")
    pairs = 1 if count > 1 and _uniform(t_min, count) and _uniform(t_max, count) else count
    if pairs != count:
        t_min, t_max = t_min[:1], t_max[:1]
    else:  # a broadcast value alone is made an array of its own
        t_min, t_max = (
            np.ascontiguousarray(a) if _uniform(a, count) else a for a in (t_min, t_max)
        )
        _array(t_min, np.float64, (count,), "t_min")
        _array(t_max, np.float64, (count,), "t_max")
    return count, pairs, [_pointer(a, _double_p) for a in (origins, directions, t_min, t_max)]


def _rays(origins, directions, t_min, t_max):
    """``(count, pointers)`` of checked rays with a pair of bounds per ray (a value
    broadcast to every ray is made an array of its own)."""
    count = len(_array(origins, np.float64, (None, 3), "origins"))
    t_min, t_max = (np.ascontiguousarray(a) if _uniform(a, count) else a for a in (t_min, t_max))
    return count, _bounded_rays(origins, directions, t_min, t_max)[2]


def _hit_arrays(count: int, labels: bool, out=None) -> tuple:
    """The seven output arrays of :meth:`SphereBVH.nearest_hits`: ``out``'s, checked
    (writable, C-contiguous, of the dtypes and shapes below), or new ones; the last three
    None without ``labels``."""
    kinds = [(np.float64, (count,)), (np.int64, (count,))] + [(np.float64, (count, 3))] * 2
    kinds += [(np.int64, (count,))] * 3 if labels else [None] * 3
    names = ("t", "index", "point", "normal", "group", "owner", "element")
    if out is None:
        return tuple(None if kind is None else np.empty(kind[1], kind[0]) for kind in kinds)
    for name, kind, array in zip(names, kinds, out, strict=True):
        if kind is not None:
            _array(array, kind[0], kind[1], name)
            if not array.flags.writeable:
                raise TypeError(f"{name} must be writable")
    return tuple(None if kind is None else array for kind, array in zip(kinds, out, strict=True))


def _spheres(centers, radii):
    count = len(_array(centers, np.float64, (None, 3), "centers"))
    _array(radii, np.float64, (count,), "radii")
    return count, _pointer(centers, _double_p), _pointer(radii, _double_p)


def _check(status: int) -> None:
    if status != 0:
        raise NativeError(f"native ray casting failed: {_ERRORS.get(status, status)}")


class SphereBVH:
    """A native 4-wide BVH over validated spheres ``centers (M, 3)``, ``radii (M,)``,
    built on ``threads`` threads (None: every core); the tree is the same, byte for
    byte, whatever the thread count.

    The structure copies the spheres; :attr:`bytes` is its size. Free it with
    :meth:`close` (or let it be collected). The renders keep the perspective camera
    terms (``cg_camera_terms_new``) of the last camera location they were given, so a
    frame cast in steps, or frames from one viewpoint, make them once; an engine frame
    whose camera rays are projected (``cg_bvh_projects``) needs none.
    """

    def __init__(self, centers, radii, threads=None):
        library = _library()
        count, centers_p, radii_p = _spheres(centers, radii)
        if count < 1:
            raise ValueError("a BVH needs at least one sphere")
        threads = thread_count(threads)
        self._free = library.cg_bvh_free
        self._handle = library.cg_bvh_build_threads(count, centers_p, radii_p, threads)
        if not self._handle:
            raise NativeError("native ray casting failed: the BVH could not be built (memory)")
        self.bytes = int(library.cg_bvh_bytes(self._handle))
        self.count = count
        self._terms = None  # (location bytes, cg_camera_terms handle)
        self._free_terms = library.cg_camera_terms_free

    def close(self) -> None:
        if getattr(self, "_handle", None):  # none when __init__ refused the spheres
            self._drop_terms()
            self._free(self._handle)
            self._handle = None

    def _drop_terms(self) -> None:
        if self._terms is not None:
            self._free_terms(self._terms[1])
            self._terms = None

    @property
    def digest(self) -> int:
        """A hash of the structure's bytes (its nodes and sphere order): equal digests,
        equal trees."""
        return int(_library().cg_bvh_digest(self._handle))

    def prepare_camera(self, grid, threads=None) -> None:
        """Make the camera terms of ``grid``'s location now (a render would make them
        first), e.g. on the thread that built the BVH."""
        self._camera_terms(grid, threads)

    def _camera_terms(self, grid, threads):
        """The camera terms of ``grid``'s location (None for an orthographic camera)."""
        if grid.orthographic:
            return None
        location = np.ascontiguousarray(grid.location, dtype=np.float64)
        key = location.tobytes()
        if self._terms is None or self._terms[0] != key:
            self._drop_terms()
            handle = _library().cg_camera_terms_new(
                self._handle, _pointer(location, _double_p), thread_count(threads)
            )
            if not handle:
                raise NativeError("native ray casting failed: out of memory")
            self._terms = (key, handle)
        return self._terms[1]

    def _frame_terms(self, grid, count, threads):
        """The camera terms a frame of ``count`` pixels of ``grid`` traces with: none
        where its camera rays are projected (``cg_bvh_projects``), unless they are made
        already."""
        if grid.orthographic or not _library().cg_bvh_projects(self._handle, count):
            return self._camera_terms(grid, threads)
        location = np.ascontiguousarray(grid.location, dtype=np.float64).tobytes()
        return self._terms[1] if self._terms is not None and self._terms[0] == location else None

    def __del__(self):
        self.close()

    def nearest(self, origins, directions, t_min, t_max, shared_origin=False, threads=None):
        """``(t, index)`` of each ray's nearest sphere, as :func:`.kernel.nearest_hits_brute_force`.

        ``shared_origin`` promises that every ray starts at ``origins[0]``; without it the
        library checks (a scan that stops at the first other origin)."""
        count, rays = _rays(origins, directions, t_min, t_max)
        t, index = np.empty(count), np.empty(count, dtype=np.int64)
        _check(
            _library().cg_bvh_nearest(
                self._handle,
                count,
                *rays,
                int(bool(shared_origin)),
                _pointer(t, _double_p),
                _pointer(index, _int64_p),
                thread_count(threads),
            )
        )
        return t, index

    def nearest_projected(self, origin, directions, t_min, t_max, threads=None):
        """:meth:`nearest` of rays from the one ``origin`` ``(3,)`` by projecting the
        spheres onto their directions (``cg_bvh_nearest_projected``, which
        :meth:`nearest` picks by itself for large scenes); None where the rays do not
        suit it (see ``cg_geometry.h``)."""
        origin = np.ascontiguousarray(origin, dtype=np.float64).reshape(1, 3)
        count = len(_array(directions, np.float64, (None, 3), "directions"))
        _array(t_min, np.float64, (count,), "t_min")
        _array(t_max, np.float64, (count,), "t_max")
        rays = [_pointer(a, _double_p) for a in (origin, directions, t_min, t_max)]
        t, index = np.empty(count), np.empty(count, dtype=np.int64)
        status = _library().cg_bvh_nearest_projected(
            self._handle,
            count,
            *rays,
            _pointer(t, _double_p),
            _pointer(index, _int64_p),
            thread_count(threads),
        )
        if status == UNSUITED:
            return None
        _check(status)
        return t, index

    def nearest_hits(
        self, origins, directions, t_min, t_max, centers, labels=None, threads=None, out=None
    ):
        """:meth:`nearest` and, in the same pass, each hit's point and unit outward normal
        as :func:`sphere_hit_geometry` gives them (``centers``: the spheres this BVH was
        built from) and, with ``labels = (owner, element, group)`` (two ``(M,)`` int64
        arrays and the group's position), the hit's labels: ``group``, ``owner[index]``,
        ``element[index]``, -1 each on a miss.

        Returns ``(t, index, point, normal, group, owner, element)``, the last three None
        without ``labels``: new arrays, or the arrays of ``out`` (the same seven, checked
        writable) written in place."""
        count, pairs, rays = _bounded_rays(origins, directions, t_min, t_max)
        _array(centers, np.float64, (self.count, 3), "centers")
        owner = element = None
        position = 0
        if labels is not None:
            owner, element, position = labels
            _array(owner, np.int64, (self.count,), "owner")
            _array(element, np.int64, (self.count,), "element")
        t, index, point, normal, *found = _hit_arrays(count, labels is not None, out)
        _check(
            _library().cg_bvh_nearest_hits(
                self._handle,
                count,
                *rays[:2],
                pairs,
                *rays[2:],
                _pointer(centers, _double_p),
                *(None if a is None else _pointer(a, _int64_p) for a in (owner, element)),
                int(position),
                _pointer(t, _double_p),
                _pointer(index, _int64_p),
                _pointer(point, _double_p),
                _pointer(normal, _double_p),
                *(None if a is None else _pointer(a, _int64_p) for a in found),
                thread_count(threads),
            )
        )
        return (t, index, point, normal, *found)

    def render(
        self, centers, grid, begin, end, lights=None, image=False, threads=None, points=False
    ):
        """Pixels ``begin:end`` of a render of the BVH's spheres (``cg_render_spheres``).

        Parameters
        ----------
        centers : (M, 3) float64, the spheres the BVH was built over
        grid : camera.PixelGrid, the camera's pixel centres and rigid frame
        begin, end : int, pixels in image order (rows from the bottom)
        lights : (L, 8) float64 or None, as ``lighting.packed_lights`` makes them
        image : bool, whether to make the pass's image too (Shadow with lights, else Lambert)
        threads : int or None (every core)
        points : bool, whether to give the hit points too

        Returns
        -------
        t : (P,) float64, index : (P,) int64, normal : (P, 3) float64, point : (P, 3)
        float64 (None unless asked for), light : (P, 3) float64 (None without lights)
        and image : (P, 4) float32 (None unless asked for), ``P = end - begin``, as
        ``camera_rays``, the nearest hits, ``lighting.direct_light`` and
        ``camera.shade_pass`` give them.
        """
        x = _array(grid.x, np.float64, (None,), "x")
        y = _array(grid.y, np.float64, (None,), "y")
        frame = np.ascontiguousarray(np.concatenate([grid.rotation.ravel(), grid.location]))
        _array(frame, np.float64, (12,), "camera")
        _array(centers, np.float64, (self.count, 3), "centers")
        count = end - begin
        if not 0 <= begin <= end <= len(x) * len(y):
            raise ValueError(f"pixels {begin}:{end} are not within the image")
        packed = np.zeros((0, RENDER_LIGHT_DOUBLES)) if lights is None else lights
        _array(packed, np.float64, (None, RENDER_LIGHT_DOUBLES), "lights")
        t, index, normal = np.empty(count), np.empty(count, np.int64), np.empty((count, 3))
        point = np.empty((count, 3)) if points else None
        light = np.empty((count, 3)) if len(packed) else None
        image = np.empty((count, 4), np.float32) if image else None
        _check(
            _library().cg_render_spheres(
                self._handle,
                self.count,
                _pointer(centers, _double_p),
                len(x),
                len(y),
                _pointer(x, _double_p),
                _pointer(y, _double_p),
                _pointer(frame, _double_p),
                int(bool(grid.orthographic)),
                grid.clip[0],
                grid.clip[1],
                begin,
                end,
                len(packed),
                _pointer(packed, _double_p),
                _pointer(t, _double_p),
                _pointer(index, _int64_p),
                _pointer(normal, _double_p),
                None if point is None else _pointer(point, _double_p),
                None if light is None else _pointer(light, _double_p),
                None if image is None else _pointer(image, ctypes.POINTER(ctypes.c_float)),
                self._camera_terms(grid, threads),
                thread_count(threads),
            )
        )
        return t, index, normal, point, light, image

    def render_frame(self, centers, grids, begin, end, lights, shading, outputs, threads=None):
        """Pixels ``begin:end`` of an engine frame of the BVH's spheres (``cg_render_frame``).

        Parameters
        ----------
        centers : (M, 3) float64, the spheres the BVH was built over
        grids : sequence of camera.PixelGrid of one camera: the Combined pass's samples,
            the first one's hits the data passes'
        begin, end : int, pixels in image order (rows from the bottom)
        lights : (L, 8) float64 or None, as ``lighting.packed_lights`` makes them
        shading : ``(albedo (M, 3) float64, world (3,) float64, transparent)``
        outputs : dict of full-frame float32 arrays, each optional: ``combined``
            ``(N, 4)``, ``depth`` ``(N,)``, ``normal``, ``position``, ``shadow``
            ``(N, 3)``, ``tables`` ``(T, M + 1)`` with ``tables_out`` ``(T, N)``;
            ``N`` the grids' pixels. Pixels ``begin:end`` of each are written.
        threads : int or None (every core)
        """
        grid = grids[0]
        width, height = len(grid.x), len(grid.y)
        xs = np.ascontiguousarray(np.concatenate([g.x for g in grids]))
        ys = np.ascontiguousarray(np.concatenate([g.y for g in grids]))
        frame = np.ascontiguousarray(np.concatenate([grid.rotation.ravel(), grid.location]))
        _array(xs, np.float64, (len(grids) * width,), "xs")
        _array(ys, np.float64, (len(grids) * height,), "ys")
        _array(centers, np.float64, (self.count, 3), "centers")
        count = width * height
        if not 0 <= begin <= end <= count:
            raise ValueError(f"pixels {begin}:{end} are not within the image")
        packed = np.zeros((0, RENDER_LIGHT_DOUBLES)) if lights is None else lights
        _array(packed, np.float64, (None, RENDER_LIGHT_DOUBLES), "lights")
        albedo, world, transparent = shading
        _array(albedo, np.float64, (self.count, 3), "albedo")
        _array(world, np.float64, (3,), "world")
        float_p = ctypes.POINTER(ctypes.c_float)
        shapes = {"combined": (count, 4), "depth": (count,)}
        pointers = []
        for name in ("combined", "depth", "normal", "position", "shadow"):
            array = outputs.get(name)
            if array is not None:
                _array(array, np.float32, shapes.get(name, (count, 3)), name)
            pointers.append(None if array is None else _pointer(array[begin:], float_p))
        tables, tables_out = outputs.get("tables"), outputs.get("tables_out")
        table_count = 0 if tables is None else len(tables)
        if table_count:
            _array(tables, np.float32, (table_count, self.count + 1), "tables")
            _array(tables_out, np.float32, (table_count, count), "tables_out")
            tables_p = _pointer(tables, float_p)
            out_p = ctypes.cast(tables_out.ctypes.data + 4 * begin, float_p)
        else:
            tables_p = out_p = None
        _check(
            _library().cg_render_frame(
                self._handle,
                self.count,
                _pointer(centers, _double_p),
                width,
                height,
                len(grids),
                _pointer(xs, _double_p),
                _pointer(ys, _double_p),
                _pointer(frame, _double_p),
                int(bool(grid.orthographic)),
                grid.clip[0],
                grid.clip[1],
                begin,
                end,
                len(packed),
                _pointer(packed, _double_p),
                _pointer(albedo, _double_p),
                _pointer(world, _double_p),
                int(bool(transparent)),
                *pointers,
                table_count,
                tables_p,
                out_p,
                count,
                self._frame_terms(grid, end - begin, threads),
                thread_count(threads),
            )
        )

    def ambient_occlusion(
        self, points, normals, keys, samples, distance, seed_offset, threads=None
    ):
        """``(N,)`` the unoccluded fraction of ``samples`` cosine-weighted rays from each
        point ``(N, 3)`` with unit ``normals`` up to ``distance``, as
        ``lighting.ambient_occlusion`` computes it (``cg_bvh_ambient_occlusion``; keys
        ``(N,)`` int64, ``seed_offset`` the seed's SplitMix64 offset)."""
        count = len(_array(points, np.float64, (None, 3), "points"))
        _array(normals, np.float64, (count, 3), "normals")
        _array(keys, np.int64, (count,), "keys")
        out = np.empty(count)
        _check(
            _library().cg_bvh_ambient_occlusion(
                self._handle,
                count,
                _pointer(points, _double_p),
                _pointer(normals, _double_p),
                _pointer(keys, _int64_p),
                int(samples),
                float(distance),
                int(seed_offset),
                _pointer(out, _double_p),
                thread_count(threads),
            )
        )
        return out

    def closest(self, points, threads=None):
        """The nearest sphere surface of each point ``(N, 3)``, as
        :func:`.point_queries.closest_points` finds it: ``(distance, point, normal,
        index, inside)`` (signed ``(N,)``, ``(N, 3)``, ``(N, 3)``, int64 ``(N,)``, int64
        ``(N,)``)."""
        count = len(_array(points, np.float64, (None, 3), "points"))
        outputs = _closest_outputs(count)
        _check(
            _library().cg_bvh_closest(
                self._handle,
                count,
                _pointer(points, _double_p),
                *_closest_pointers(outputs),
                thread_count(threads),
            )
        )
        return _closest_results(outputs)

    def occluded(self, origins, directions, t_min, t_max, threads=None):
        """``(N,)`` bool: whether each ray hits any sphere with ``t_min <= t <= t_max``."""
        count, pairs, rays = _bounded_rays(origins, directions, t_min, t_max)
        out = np.empty(count, dtype=bool)
        _check(
            _library().cg_bvh_occluded_bounds(
                self._handle,
                count,
                *rays[:2],
                pairs,
                *rays[2:],
                _pointer(out, _uint8_p),
                thread_count(threads),
            )
        )
        return out

    def occluded_parallel(self, origins, direction, t_min, t_max, threads=None):
        """:meth:`occluded` of rays that share the one ``direction`` ``(3,)`` (sun shadow
        rays) by projecting the spheres along it (``cg_bvh_occluded_parallel``, which the
        render engine's frames of large scenes use); None where the rays do not suit it
        (see ``cg_geometry.h``)."""
        count = len(_array(origins, np.float64, (None, 3), "origins"))
        direction = np.ascontiguousarray(direction, dtype=np.float64).reshape(3)
        _array(t_min, np.float64, (count,), "t_min")
        _array(t_max, np.float64, (count,), "t_max")
        rays = [_pointer(a, _double_p) for a in (origins, direction, t_min, t_max)]
        out = np.empty(count, dtype=bool)
        status = _library().cg_bvh_occluded_parallel(
            self._handle, count, *rays, _pointer(out, _uint8_p), thread_count(threads)
        )
        if status == UNSUITED:
            return None
        _check(status)
        return out


def _uses_bvh(ray_count: int, sphere_count: int) -> bool:
    """Whether a BVH pays for itself over brute force on this many rays and spheres."""
    return sphere_count > BRUTE_FORCE_SPHERES and ray_count * sphere_count > BRUTE_FORCE_PAIRS


def nearest_sphere_hits(origins, directions, centers, radii, t_min, t_max, threads=None):
    """Each ray's nearest sphere ``(t, index)``, bit-identical to the numpy kernel.

    Parameters
    ----------
    origins, directions : (N, 3) float64, C order (validated by :func:`.rays.prepare_rays`)
    centers : (M, 3) float64 and radii : (M,) float64 (from ``prepare_spheres``)
    t_min, t_max : (N,) float64
    threads : int or None (every core)

    Returns
    -------
    t : (N,) float64 (``inf`` on a miss) and index : (N,) int64 (``-1`` on a miss)

    Raises
    ------
    NativeError when the library is not loaded or refuses the call.
    """
    library = _library()
    count, rays = _rays(origins, directions, t_min, t_max)
    sphere_count, centers_p, radii_p = _spheres(centers, radii)
    threads = thread_count(threads)
    if not _uses_bvh(count, sphere_count):
        t, index = np.empty(count), np.empty(count, dtype=np.int64)
        _check(
            library.cg_spheres_nearest_brute(
                count,
                *rays,
                sphere_count,
                centers_p,
                radii_p,
                _pointer(t, _double_p),
                _pointer(index, _int64_p),
                threads,
            )
        )
        return t, index
    bvh = SphereBVH(centers, radii, threads)
    try:
        return bvh.nearest(origins, directions, t_min, t_max, threads=threads)
    finally:
        bvh.close()


def occluded_rays_spheres(origins, directions, centers, radii, t_min, t_max, threads=None):
    """``(N,)`` bool: whether each ray hits any sphere with ``t_min <= t <= t_max``.

    Arguments as for :func:`nearest_sphere_hits` (validated arrays). The same hits count
    as there: a ray is occluded exactly when its nearest hit exists.
    """
    library = _library()
    count, rays = _rays(origins, directions, t_min, t_max)
    sphere_count, centers_p, radii_p = _spheres(centers, radii)
    threads = thread_count(threads)
    if not _uses_bvh(count, sphere_count):
        out = np.empty(count, dtype=np.uint8)
        _check(
            library.cg_spheres_occluded_brute(
                count, *rays, sphere_count, centers_p, radii_p, _pointer(out, _uint8_p), threads
            )
        )
        return out.astype(bool)
    bvh = SphereBVH(centers, radii, threads)
    try:
        return bvh.occluded(origins, directions, t_min, t_max, threads)
    finally:
        bvh.close()


def all_hits_rays_spheres(
    origins, directions, centers, radii, t_min, t_max, max_hits=None, threads=None, bvh=None
):
    """Every hit of each ray, as :func:`.queries.all_hits_prepared` lists them, bit for bit.

    Parameters
    ----------
    origins, directions, centers, radii, t_min, t_max, threads
        As for :func:`nearest_sphere_hits` (validated arrays).
    max_hits : int or None
        Keep at most this many hits per ray (the nearest); None keeps all.
    bvh : SphereBVH or None
        A BVH built over exactly these spheres (a ray scene's) to use instead of
        building one for this call.

    Returns
    -------
    offsets : (N + 1,) int64
        Ray ``i``'s hits are ``offsets[i]:offsets[i + 1]`` of the flat arrays.
    t : (H,) float64, sorted within each ray
    index : (H,) int64, the sphere
    entering : (H,) bool, True where the ray enters the sphere

    Raises
    ------
    ValueError
        ``max_hits`` not a whole number >= 0 (or None).
    NativeError
        When the library is not loaded or refuses the call.

    Two native passes: one counts each ray's hits, the second fills arrays of exactly
    the total size. Large scenes go through a BVH (as :func:`nearest_sphere_hits`).
    """
    library = _library()
    if max_hits is not None and (
        isinstance(max_hits, bool) or not isinstance(max_hits, (int, np.integer)) or max_hits < 0
    ):
        raise ValueError(f"max_hits must be a whole number >= 0 or None, not {max_hits!r}")
    count, rays = _rays(origins, directions, t_min, t_max)
    sphere_count, centers_p, radii_p = _spheres(centers, radii)
    threads = thread_count(threads)
    limit = -1 if max_hits is None else int(max_hits)
    if bvh is not None and bvh.count != sphere_count:
        raise ValueError(f"the BVH holds {bvh.count} spheres, not {sphere_count}")
    owned = bvh is None and _uses_bvh(count, sphere_count)
    if owned:
        bvh = SphereBVH(centers, radii, threads)
    try:
        spheres = (bvh._handle if bvh else None, count, *rays, sphere_count, centers_p, radii_p)
        counts = np.empty(count, dtype=np.int64)
        _check(
            library.cg_spheres_all_hits_count(*spheres, limit, _pointer(counts, _int64_p), threads)
        )
        offsets = np.zeros(count + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        total = int(offsets[-1])
        t, index = np.empty(total), np.empty(total, dtype=np.int64)
        entering = np.empty(total, dtype=np.uint8)
        _check(
            library.cg_spheres_all_hits_fill(
                *spheres,
                limit,
                _pointer(offsets, _int64_p),
                total,
                _pointer(t, _double_p),
                _pointer(index, _int64_p),
                _pointer(entering, _uint8_p),
                threads,
            )
        )
    finally:
        if owned:
            bvh.close()
    return offsets, t, index, entering.view(bool)


def rows_scan(rows, threads=1) -> tuple[float, float] | None:
    """``(largest magnitude, smallest squared row length)`` of ``rows (N, 3)`` in one pass
    (NaN, NaN when a value is NaN), as :func:`.rays.prepare_rays` checks them, large
    arrays on ``threads`` threads (a positive int; the same answer); None when the library
    is not loaded or ``rows`` is not a C-contiguous float64 array."""
    library = load()
    if library is None or not (rows.dtype == np.float64 and rows.flags.c_contiguous):
        return None
    largest, shortest = ctypes.c_double(), ctypes.c_double()
    _check(
        library.cg_rows_scan(
            len(rows),
            _pointer(rows, _double_p),
            ctypes.byref(largest),
            ctypes.byref(shortest),
            threads,
        )
    )
    return largest.value, shortest.value


def sphere_hit_geometry(origins, directions, centers, t, index, threads=None):
    """Points ``(N, 3)`` and unit outward normals ``(N, 3)`` of chosen sphere hits, as
    :func:`.kernel.hits_from_nearest` computes them (NaN rows on a miss)."""
    library = _library()
    count = len(_array(origins, np.float64, (None, 3), "origins"))
    _array(directions, np.float64, (count, 3), "directions")
    _array(t, np.float64, (count,), "t")
    _array(index, np.int64, (count,), "index")
    sphere_count = len(_array(centers, np.float64, (None, 3), "centers"))
    point, normal = np.empty((count, 3)), np.empty((count, 3))
    _check(
        library.cg_spheres_hit_geometry(
            count,
            _pointer(origins, _double_p),
            _pointer(directions, _double_p),
            _pointer(t, _double_p),
            _pointer(index, _int64_p),
            sphere_count,
            _pointer(centers, _double_p),
            _pointer(point, _double_p),
            _pointer(normal, _double_p),
            thread_count(threads),
        )
    )
    return point, normal


def nearest_quadric_hits(origins, directions, packed, t_min, t_max, threads=None):
    """Each ray's nearest quadric ``(t, index)`` over ``packed (K, 36)`` quadrics (the
    layout of ``CG_QUADRIC_DOUBLES`` in ``cg_geometry.h``), as ``quadrics._pair_t``."""
    library = _library()
    count, rays = _rays(origins, directions, t_min, t_max)
    quadric_count = len(_array(packed, np.float64, (None, QUADRIC_DOUBLES), "quadrics"))
    t, index = np.empty(count), np.empty(count, dtype=np.int64)
    _check(
        library.cg_quadrics_nearest(
            count,
            *rays,
            quadric_count,
            _pointer(packed, _double_p),
            _pointer(t, _double_p),
            _pointer(index, _int64_p),
            thread_count(threads),
        )
    )
    return t, index


def _closest_outputs(count: int):
    return (
        np.empty(count),
        np.empty((count, 3)),
        np.empty((count, 3)),
        np.empty(count, dtype=np.int64),
        np.empty(count, dtype=np.int32),
    )


def _closest_pointers(outputs):
    distance, point, normal, index, inside = outputs
    return (
        _pointer(distance, _double_p),
        _pointer(point, _double_p),
        _pointer(normal, _double_p),
        _pointer(index, _int64_p),
        _pointer(inside, ctypes.POINTER(ctypes.c_int32)),
    )


def _closest_results(outputs):
    distance, point, normal, index, inside = outputs
    return distance, point, normal, index, inside.astype(np.int64)


def closest_ellipsoids(points, frames, threads=None):
    """The nearest of ``frames (K, 15)`` ellipsoids (``EllipsoidFrames.packed``, K >= 1)
    for each point ``(N, 3)``: as :meth:`SphereBVH.closest`."""
    library = _library()
    count = len(_array(points, np.float64, (None, 3), "points"))
    ellipsoid_count = len(_array(frames, np.float64, (None, ELLIPSOID_DOUBLES), "frames"))
    outputs = _closest_outputs(count)
    _check(
        library.cg_ellipsoids_closest(
            count,
            _pointer(points, _double_p),
            ellipsoid_count,
            _pointer(frames, _double_p),
            *_closest_pointers(outputs),
            thread_count(threads),
        )
    )
    return _closest_results(outputs)
