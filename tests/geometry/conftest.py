# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Fixtures of the geometry tests: every ray test runs on numpy and on the native backend
on each of its instruction sets (baseline, AVX2, AVX-512) that this CPU can run."""

import pytest

from addon.geometry import native, set_backend


@pytest.fixture(params=["numpy", *(f"native-{isa}" for isa in native.ISAS)])
def each_backend(request):
    """Run the test on numpy and natively on each instruction set (which must load:
    ``make native`` builds it; an instruction set the CPU lacks is skipped, saying
    which); the previous backend and instruction set are restored afterwards."""
    name, _, isa = request.param.partition("-")
    if name == "native" and native.load() is None:
        pytest.fail(f"the native library is not built: {native.load_error()} (run make native)")
    if isa and isa not in native.supported_isas():
        pytest.skip(f"this CPU or library cannot run {isa}")
    previous = set_backend(name)
    previous_isa = native.set_isa(isa) if isa else None
    yield name
    if previous_isa:
        native.set_isa(previous_isa)
    set_backend(previous)
