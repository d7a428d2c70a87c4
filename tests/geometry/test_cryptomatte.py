# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Cryptomatte coverage ranks (``cryptomatte.ranked_coverage``): hand-counted pixels and
a per-pixel count with ``collections.Counter`` as the reference on random samples."""

from collections import Counter

import numpy as np
import pytest

from addon.geometry.cryptomatte import pass_pixels, ranked_coverage


def test_hand_counted_pixels_rank_by_coverage_without_the_background():
    owners = np.array(
        [
            [2, 2, -1, 5],  # 2 covers half, 5 a quarter; the background takes no rank
            [-1, -1, -1, -1],  # nothing
            [7, 7, 7, 7],  # one object, all of it
            [3, 1, 3, 1],  # a tie: the lower object first
            [4, 0, 9, 4],  # 4 half, then the tie 0 and 9 a quarter each
        ]
    )
    ranked, coverage = ranked_coverage(owners, 3)
    np.testing.assert_array_equal(
        ranked, [[2, 5, -1], [-1, -1, -1], [7, -1, -1], [1, 3, -1], [4, 0, 9]]
    )
    np.testing.assert_array_equal(
        coverage,
        [[0.5, 0.25, 0], [0, 0, 0], [1, 0, 0], [0.5, 0.5, 0], [0.5, 0.25, 0.25]],
    )
    assert coverage.dtype == np.float32
    # a depth of one rank keeps the first only (the 0.25s of the last pixel are dropped)
    ranked, coverage = ranked_coverage(owners, 1)
    np.testing.assert_array_equal(ranked[:, 0], [2, -1, 7, 1, 4])
    np.testing.assert_array_equal(coverage[:, 0], [0.5, 0, 1, 0.5, 0.5])


def test_one_sample_is_the_centres_object_with_coverage_one():
    ranked, coverage = ranked_coverage(np.array([[3], [-1], [0]]), 2)
    np.testing.assert_array_equal(ranked, [[3, -1], [-1, -1], [0, -1]])
    np.testing.assert_array_equal(coverage, [[1, 0], [0, 0], [1, 0]])


def test_no_pixels_and_no_ranks_are_empty():
    ranked, coverage = ranked_coverage(np.zeros((0, 4), dtype=np.int64), 2)
    assert ranked.shape == coverage.shape == (0, 2)
    ranked, coverage = ranked_coverage(np.zeros((3, 4), dtype=np.int64), 0)
    assert ranked.shape == coverage.shape == (3, 0)


@pytest.mark.parametrize(("samples", "objects", "dtype"), [(4, 3, np.int8), (16, 40, np.int32)])
def test_random_samples_match_a_per_pixel_count(samples, objects, dtype):
    rng = np.random.default_rng(7)
    owners = rng.integers(-1, objects, (500, samples)).astype(dtype)
    depth = 6
    ranked, coverage = ranked_coverage(owners, depth)
    for pixel in range(len(owners)):
        counts = Counter(int(v) for v in owners[pixel] if v >= 0)
        expected = sorted(counts.items(), key=lambda item: (-item[1], item[0]))[:depth]
        got = [
            (int(o), float(c))
            for o, c in zip(ranked[pixel], coverage[pixel], strict=True)
            if o >= 0
        ]
        assert got == [(o, np.float32(n / samples)) for o, n in expected], pixel
        # every rank kept: the coverages sum to the covered fraction
        if len(counts) <= depth:
            covered = np.count_nonzero(owners[pixel] >= 0) / samples
            assert coverage[pixel].sum() == pytest.approx(covered, abs=1e-6)


def test_pass_pixels_pair_the_ranks_two_per_pass():
    ids = np.array([[1.5, 2.5, 3.5]], dtype=np.float32)
    coverage = np.array([[0.5, 0.25, 0.25]], dtype=np.float32)
    first, second = pass_pixels(ids, coverage, 4)
    np.testing.assert_array_equal(first, [[1.5, 0.5, 2.5, 0.25]])
    np.testing.assert_array_equal(second, [[3.5, 0.25, 0, 0]])
