# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Cryptomatte ids and manifests, as the Cryptomatte specification defines them.

The specification (Friedman and Jones, "Cryptomatte: ID mattes", Psyop 2015, v1.2):
a name's id is the 32-bit MurmurHash3 (x86, seed 0) of its UTF-8 bytes, stored in a
float32 channel as the float with those bits, except that an exponent of all zeros or
all ones (denormals, infinities and NaN) is moved to 1 or 254 so every id is a finite
normal float ("uint32_to_float32"). A layer's passes hold ``(id, coverage)`` pairs
ranked by coverage, two per RGBA pass; its metadata, under
``cryptomatte/<first 7 hex digits of the layer name's hash>/``, give the layer's
``name``, the ``hash`` ("MurmurHash3_32"), the ``conversion`` and the ``manifest``, a
JSON object from each name to its hash as 8 hex digits.

A pixel's coverage of an object is the fraction of its antialiasing samples (equal
weights, the box filter of the Combined pass) that hit the object
(:func:`ranked_coverage`); the background takes no rank, so a pixel's coverages sum to
the covered fraction, the Combined pass's alpha.
"""

import json

import numpy as np

_MASK = 0xFFFFFFFF


def _rotate(value: int, bits: int) -> int:
    return ((value << bits) | (value >> (32 - bits))) & _MASK


def murmurhash3_32(data: bytes, seed: int = 0) -> int:
    """MurmurHash3_x86_32 of ``data`` (Austin Appleby's reference, public domain)."""
    c1, c2 = 0xCC9E2D51, 0x1B873593
    h = seed & _MASK
    blocks = len(data) // 4
    for i in range(blocks):
        k = int.from_bytes(data[4 * i : 4 * i + 4], "little")
        k = (_rotate((k * c1) & _MASK, 15) * c2) & _MASK
        h = (_rotate(h ^ k, 13) * 5 + 0xE6546B64) & _MASK
    tail = data[4 * blocks :]
    k = int.from_bytes(tail, "little") if tail else 0
    if tail:
        h ^= (_rotate((k * c1) & _MASK, 15) * c2) & _MASK
    h ^= len(data)
    h ^= h >> 16
    h = (h * 0x85EBCA6B) & _MASK
    h ^= h >> 13
    h = (h * 0xC2B2AE35) & _MASK
    return h ^ (h >> 16)


def name_hash(name: str) -> int:
    """The Cryptomatte hash of ``name``."""
    return murmurhash3_32(name.encode("utf-8"))


def hash_to_float(value: int) -> np.float32:
    """The float32 that stores hash ``value`` (see the module)."""
    exponent = (value >> 23) & 0xFF
    exponent = min(max(exponent, 1), 254)
    bits = (value & 0x807FFFFF) | (exponent << 23)
    return np.array([bits], dtype=np.uint32).view(np.float32)[0]


def manifest(names) -> str:
    """The JSON manifest of ``names``: each name to its hash as 8 hex digits."""
    return json.dumps({name: f"{name_hash(name):08x}" for name in names}, sort_keys=True)


def layer_metadata(layer_name: str, names) -> dict:
    """The metadata fields of the Cryptomatte layer ``layer_name`` (see the module)."""
    identifier = f"{name_hash(layer_name):08x}"[:7]
    prefix = f"cryptomatte/{identifier}/"
    return {
        prefix + "name": layer_name,
        prefix + "hash": "MurmurHash3_32",
        prefix + "conversion": "uint32_to_float32",
        prefix + "manifest": manifest(names),
    }


def ranked_coverage(owners, depth: int):
    """Each pixel's objects ranked by coverage over its samples.

    ``owners`` ``(N, S)`` integer: the object each of a pixel's ``S`` samples hit, -1 for
    none. Returns ``(ranked, coverage)``, ``(N, depth)`` each: the objects of each pixel,
    highest coverage first (ties: the lower object first), -1 past the last, and their
    coverage ``hits / S`` as float32 (0 past the last). An object beyond ``depth`` ranks
    is dropped, as the specification's levels drop it.
    """
    owners = np.asarray(owners)
    count, samples = owners.shape
    ranked = np.full((count, depth), -1, dtype=np.int64)
    coverage = np.zeros((count, depth), dtype=np.float32)
    if count == 0 or depth == 0:
        return ranked, coverage
    if samples == 1:
        ranked[:, 0] = np.maximum(owners[:, 0], -1)
        coverage[:, 0] = owners[:, 0] >= 0
        return ranked, coverage
    # runs of one object in each pixel's sorted samples
    values = np.sort(owners, axis=1).ravel()
    pixel = np.repeat(np.arange(count), samples)
    first = np.ones(len(values), dtype=bool)
    first[1:] = (values[1:] != values[:-1]) | (pixel[1:] != pixel[:-1])
    starts = np.flatnonzero(first)
    lengths = np.diff(np.append(starts, len(values)))
    run_pixel, run_value = pixel[starts], values[starts]
    kept = run_value >= 0
    run_pixel, run_value, lengths = run_pixel[kept], run_value[kept], lengths[kept]
    order = np.lexsort((run_value, -lengths, run_pixel))
    run_pixel, run_value, lengths = run_pixel[order], run_value[order], lengths[order]
    rank = np.arange(len(run_pixel)) - np.searchsorted(run_pixel, run_pixel, side="left")
    shown = rank < depth
    ranked[run_pixel[shown], rank[shown]] = run_value[shown]
    coverage[run_pixel[shown], rank[shown]] = lengths[shown] / samples
    return ranked, coverage


def pass_pixels(ids, coverage, depth: int) -> list:
    """The RGBA passes of a layer ``depth`` ranks deep (two ranks per pass).

    ``ids`` ``(N, R)`` float32 and ``coverage`` ``(N, R)`` the ranked ``(id, coverage)``
    pairs of each pixel (``R`` ranks, highest coverage first; coverage 0 where none).
    Returns ``ceil(depth / 2)`` arrays ``(N, 4)`` float32: ``(id, coverage, id,
    coverage)`` of ranks ``2k`` and ``2k + 1``.
    """
    count = len(ids)
    passes = []
    for first in range(0, depth, 2):
        pixels = np.zeros((count, 4), dtype=np.float32)
        for offset in range(2):
            rank = first + offset
            if rank < ids.shape[1]:
                pixels[:, 2 * offset] = ids[:, rank]
                pixels[:, 2 * offset + 1] = coverage[:, rank]
        passes.append(pixels)
    return passes
