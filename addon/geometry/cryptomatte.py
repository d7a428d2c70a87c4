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
