# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Frame lists as written on the command line: ``1-250``, ``7``, ``1-9,20,30-40``."""

import re

from .errors import FarmInputError

_PART = re.compile(r"\s*(-?\d+)\s*(?:-\s*(-?\d+)\s*)?")


def parse_frames(text: str) -> list[int]:
    """The frames of ``text`` in order, each once: comma-separated frames and inclusive
    ranges ``A-B`` (``A <= B``). Raises :class:`FarmInputError` on an empty list, a
    reversed range or anything else."""
    frames = []
    for part in str(text).split(","):
        match = _PART.fullmatch(part)
        if match is None:
            raise FarmInputError(f"frames {text!r}: {part.strip()!r} is not a frame or A-B")
        first = int(match[1])
        last = first if match[2] is None else int(match[2])
        if last < first:
            raise FarmInputError(f"frames {text!r}: the range {first}-{last} is reversed")
        frames.extend(range(first, last + 1))
    unique = list(dict.fromkeys(frames))
    if not unique:
        raise FarmInputError(f"frames {text!r}: no frame")
    return unique


def check_in_scene(frames: list[int], first: int, last: int, blend: str) -> None:
    """Raise :class:`FarmInputError` if a frame is outside the scene's ``first..last``."""
    outside = [frame for frame in frames if not first <= frame <= last]
    if outside:
        raise FarmInputError(
            f"{blend}: frame {outside[0]} is outside the scene's frames {first}-{last}"
        )
