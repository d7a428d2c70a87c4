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
"""

import struct
import zlib

import numpy as np

SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png_bytes(pixels: np.ndarray, level: int = 1) -> bytes:
    """A PNG file of ``pixels`` ``(height, width, 4)`` float RGBA, rows from the bottom
    (Blender's order); 8 bits per channel, straight alpha."""
    height, width, channels = pixels.shape
    if channels != 4:
        raise ValueError(f"pixels must be (height, width, 4), not {pixels.shape}")
    rows = np.zeros((height, 1 + 4 * width), dtype=np.uint8)  # a filter byte 0 per row
    scaled = np.clip(pixels[::-1], 0.0, 1.0) * 255.0 + 0.5
    rows[:, 1:] = scaled.reshape(height, 4 * width)  # truncation after + 0.5 rounds
    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return (
        SIGNATURE
        + _chunk(b"IHDR", header)
        + _chunk(b"IDAT", zlib.compress(rows.tobytes(), level))
        + _chunk(b"IEND", b"")
    )
