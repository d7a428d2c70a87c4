# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""An 8-bit RGBA PNG file of float pixels, made fast, for images packed into a .blend.

Blender packs a generated image by writing it as PNG with strong compression, which
takes longer than the analytic render itself at 1920 × 1080. :func:`png_bytes` writes
the same 8-bit values (each float clamped to ``[0, 1]`` and rounded to the nearest of
256 levels, as Blender converts non-colour data) with the fastest zlib level: renders
are mostly flat regions, which compress well at any level. The format is the PNG
specification's (ISO/IEC 15948): signature, ``IHDR``, one ``IDAT`` of filter-0 rows
(top row first), ``IEND``, each chunk with its CRC-32.

Large images are encoded in bands of rows on several threads (numpy and zlib release
the GIL), as pigz does: each band is a raw deflate stream ended by a sync flush (so the
next starts on a byte boundary), the last one by the final block; the bands joined
behind one zlib header form a single valid stream, whose Adler-32 checksum is combined
from the bands' own (RFC 1950).
"""

import concurrent.futures
import os
import struct
import zlib

import numpy as np

SIGNATURE = b"\x89PNG\r\n\x1a\n"
# A band is at least this many pixels: smaller images are encoded on one thread.
PIXELS_PER_BAND = 1 << 18
# Float pixels quantised at a time within a band (a slice of rows about this size).
BYTES_PER_SLICE = 1 << 20
ADLER_BASE = 65521
ZLIB_HEADER = b"\x78\x01"  # deflate, 32 KiB window, fastest level (FCHECK makes it % 31 == 0)


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def adler32_combine(first: int, second: int, second_length: int) -> int:
    """The Adler-32 of two byte strings joined, from each one's and the second's length."""
    low = (first & 0xFFFF) + (second & 0xFFFF) - 1
    high = (first >> 16) + (second >> 16) + second_length * ((first & 0xFFFF) - 1)
    return (high % ADLER_BASE) << 16 | low % ADLER_BASE


def _band(pixels: np.ndarray, level: int, last: bool) -> tuple[bytes, int, int]:
    """Rows ``pixels`` ``(rows, width, 4)`` (top row first) as 8-bit filter-0 PNG rows,
    deflated raw: ``(deflate bytes, Adler-32 of the rows, their length)``. The rows go
    through in slices of about ``BYTES_PER_SLICE``, so the temporaries stay in cache."""
    height, width, _ = pixels.shape
    step = max(1, BYTES_PER_SLICE // (16 * width))
    rows = np.zeros((min(step, height), 1 + 4 * width), dtype=np.uint8)  # filter bytes 0
    scaled = np.empty((min(step, height), width, 4), dtype=np.float32)
    compressor = zlib.compressobj(level, zlib.DEFLATED, -zlib.MAX_WBITS)
    body, checksum = [], 1
    for top in range(0, height, step):
        count = min(step, height - top)
        np.clip(pixels[top : top + count], 0.0, 1.0, out=scaled[:count])
        scaled[:count] *= 255.0
        scaled[:count] += 0.5
        rows[:count, 1:] = scaled[:count].reshape(count, 4 * width)  # truncation rounds
        data = memoryview(rows[:count]).cast("B")
        checksum = zlib.adler32(data, checksum)
        body.append(compressor.compress(data))
    body.append(compressor.flush(zlib.Z_FINISH if last else zlib.Z_SYNC_FLUSH))
    return b"".join(body), checksum, height * (1 + 4 * width)


def png_bytes(pixels: np.ndarray, level: int = 1, bands: int | None = None) -> bytes:
    """A PNG file of ``pixels`` ``(height, width, 4)`` float RGBA, rows from the bottom
    (Blender's order); 8 bits per channel, straight alpha. ``bands``: how many bands of
    rows are encoded in parallel (default: one per core, each at least
    ``PIXELS_PER_BAND`` pixels)."""
    height, width, channels = pixels.shape
    if channels != 4:
        raise ValueError(f"pixels must be (height, width, 4), not {pixels.shape}")
    if bands is None:
        bands = min(os.cpu_count() or 1, height * width // PIXELS_PER_BAND)
    bands = max(1, min(int(bands), height))
    edges = np.linspace(0, height, bands + 1).astype(int)
    top_first = pixels[::-1]
    jobs = [(top_first[edges[i] : edges[i + 1]], level, i == bands - 1) for i in range(bands)]
    if bands == 1:
        parts = [_band(*jobs[0])]
    else:
        with concurrent.futures.ThreadPoolExecutor(bands) as pool:
            parts = list(pool.map(lambda job: _band(*job), jobs))
    checksum = 1  # the Adler-32 of no bytes
    for _, adler, length in parts:
        checksum = adler32_combine(checksum, adler, length)
    stream = ZLIB_HEADER + b"".join(body for body, _, _ in parts) + struct.pack(">I", checksum)
    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"IDAT", stream) + _chunk(b"IEND", b"")
