# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The scene's sun and point lights as :class:`~..geometry.lighting.Light` values.

From the evaluated depsgraph (animation and constraints count): a sun shines along its
local −Z axis, so the direction towards it is its world +Z axis; a point light sits at
its world location. Colour and strength (``energy``: W/m² for a sun, W for a point
light) are the light's own. Hidden lights, lights whose strength is zero and other
kinds (spot, area) are left out.
"""

import numpy as np

from ..geometry.lighting import Light
from .arrays import matrix_array
from .errors import SceneInputError
from .view import is_visible

KINDS = {"SUN": "SUN", "POINT": "POINT"}


def scene_lights(context, required: bool = True) -> list[Light]:
    """The visible sun and point lights of the view layer.

    Raises :class:`SceneInputError` when there is none (if ``required``), or when a light's transform is non-finite or a sun has no direction.
    """
    depsgraph = context.evaluated_depsgraph_get()
    lights = []
    for obj in context.visible_objects:
        if obj.type != "LIGHT" or not is_visible(context, obj):
            continue
        if obj.data.type not in KINDS:
            continue
        evaluated = obj.evaluated_get(depsgraph)
        matrix = matrix_array(evaluated.matrix_world)
        if not np.all(np.isfinite(matrix)):
            raise SceneInputError(
                '"{name}" has a non-finite transform (NaN or infinity); fix its location, '
                "rotation and scale (and its parents')",
                name=obj.name,
            )
        data = evaluated.data
        if data.energy <= 0.0:
            continue
        if data.type == "SUN":
            vector = matrix[:3, 2]
            length = float(np.linalg.norm(vector))
            if length == 0.0:
                raise SceneInputError(
                    'The sun "{name}" has a zero scale on Z, so it shines in no direction; '
                    "give it a non-zero scale",
                    name=obj.name,
                )
            vector = vector / length
        else:
            vector = matrix[:3, 3].copy()
        lights.append(Light(KINDS[data.type], vector, np.array(data.color[:]), float(data.energy)))
    if required and not lights:
        raise SceneInputError(
            "The Shadow pass is lit by sun and point lights, and the scene has none that "
            "shines: add one (Add › Light › Sun), visible and with a strength above zero "
            "(spot and area lights are not used)"
        )
    return lights
