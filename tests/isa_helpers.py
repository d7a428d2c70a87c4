# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Helpers for the native tests: a call on a chosen instruction set."""

from addon.geometry import native


def on_isa(isa, function, *arguments, **keywords):
    """``function(*arguments, **keywords)`` with the native library on ``isa`` (baseline,
    avx2, avx512); the instruction set in use before is restored afterwards."""
    previous = native.set_isa(isa)
    try:
        return function(*arguments, **keywords)
    finally:
        native.set_isa(previous)
