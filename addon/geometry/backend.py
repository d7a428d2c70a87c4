# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Which ray casting backend runs: the compiled kernels (``"native"``) or numpy.

Both give the same bits (see :mod:`.native`); numpy is the readable reference and the
fallback. The start-up choice is the environment variable ``CG_GEOMETRY_BACKEND``
(``native`` or ``numpy``); without it, native runs wherever its library loads and numpy
everywhere else. :func:`set_backend` switches at run time.
"""

import os

from . import native
from .errors import GeometryError

BACKENDS = ("native", "numpy")
BACKEND_ENV = "CG_GEOMETRY_BACKEND"


class BackendUnavailableError(GeometryError):
    """The native backend was asked for where its library does not load (or the
    environment asks for a backend that does not exist)."""


def _require(name: str) -> str:
    if name not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, not {name!r}")
    if name == "native" and not native_available():
        raise BackendUnavailableError(
            "the native backend is not available on {platform}: {reason}",
            platform=native.platform_tag(),
            reason=native.load_error(),
        )
    return name


def _initial() -> str:
    requested = os.environ.get(BACKEND_ENV, "").strip().lower()
    if requested and requested not in BACKENDS:
        raise BackendUnavailableError(
            "{variable} must be native or numpy, not {value}", variable=BACKEND_ENV, value=requested
        )
    if requested:
        return _require(requested)
    return "native" if native_available() else "numpy"


def native_available() -> bool:
    """Whether the native library loads on this machine."""
    return native.load() is not None


_current = None


def backend() -> str:
    """The backend in use: ``"native"`` or ``"numpy"``.

    Raises
    ------
    BackendUnavailableError
        When ``CG_GEOMETRY_BACKEND`` asks for native where it does not load, or for a
        backend that does not exist.
    """
    global _current
    if _current is None:
        _current = _initial()
    return _current


def set_backend(name: str) -> str:
    """Switch to ``name`` (``"native"`` or ``"numpy"``); returns the previous backend.

    Raises
    ------
    ValueError
        For another name.
    BackendUnavailableError
        For ``"native"`` where the library cannot be loaded (the message names the
        platform and why).
    """
    global _current
    previous = _current or _initial_or_none()
    _current = _require(name)
    return previous


def _initial_or_none():
    """The start-up backend, or None when the environment's choice cannot be had (so
    that a script can still switch away from it)."""
    try:
        return _initial()
    except BackendUnavailableError:
        return None


def backend_status() -> str:
    """One line for reports: which backend runs, with the platform and the instruction
    set when native (``"native (linux-x64, avx2)"``), and the reason when numpy runs
    because the native library did not load."""
    name = backend()
    if name == "native":
        return f"native ({native.platform_tag()}, {native.isa_note()})"
    if not native_available():
        reason = native.load_error()
        if reason.startswith(native.ISA_ENV):
            return f"numpy ({reason})"
        return f"numpy (no native library for {native.platform_tag()})"
    return "numpy"
