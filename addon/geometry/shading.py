# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The render engine's Combined pass: diffuse surfaces under lights and a uniform world.

A surface of albedo ``ρ`` (linear RGB) reflects as a Lambertian (diffuse) surface, the
way Cycles' Diffuse BSDF (and the diffuse part of its Principled BSDF) does: its
radiance is ``ρ / π`` times the irradiance it receives,

- from the sun and point lights, ``Σ color · E · max(0, n·l) · V`` with hard shadows
  (:func:`.lighting.direct_light`, the Shadow pass's light);
- from a uniform world of radiance ``L_w``: ``π L_w`` times the cosine-weighted
  fraction of the hemisphere that sees the world, ``A`` (the ambient occlusion of
  :func:`.lighting.ambient_occlusion`, or 1 when occlusion is not traced).

So ``L = ρ (light / π + L_w A)``. Where no surface is hit the pixel shows the world,
``L_w`` with alpha 1, or nothing (alpha 0) on a transparent film. Antialiasing averages
these pixels over the samples (:func:`.camera.pixel_samples`): alpha is then the
fraction of samples that hit a surface (the coverage).
"""

import numpy as np


def shade_combined(albedo, light, world, visibility, hit, transparent: bool) -> np.ndarray:
    """One sample of the Combined pass: ``(P, 4)`` float64 linear RGBA.

    Parameters
    ----------
    albedo : (P, 3) float64
        The surface colour of each pixel's hit (read where ``hit`` only).
    light : (P, 3) float64 or None
        The irradiance of the lights (see the module); None without lights.
    world : (3,) float64
        The world's radiance.
    visibility : (P,) float64 or None
        The fraction of the world each hit sees; None: all of it.
    hit : (P,) bool
        Whether the pixel's ray hit a surface.
    transparent : bool
        A transparent film: the background has alpha 0 and no colour.

    Returns
    -------
    (P, 4) float64
    """
    world = np.asarray(world, dtype=np.float64)
    rgba = np.zeros((len(hit), 4))
    rows = np.flatnonzero(hit)
    received = np.broadcast_to(world, (len(rows), 3))
    if visibility is not None:
        received = received * np.asarray(visibility)[rows, np.newaxis]
    if light is not None:
        received = received + np.asarray(light)[rows] / np.pi
    rgba[rows, :3] = np.asarray(albedo)[rows] * received
    rgba[rows, 3] = 1.0
    if not transparent:
        misses = np.flatnonzero(~hit)
        rgba[misses, :3] = world
        rgba[misses, 3] = 1.0
    return rgba
