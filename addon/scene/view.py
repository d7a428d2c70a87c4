# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The scene as one depsgraph sees it, for the readers that take a ``context``.

The scene readers (:mod:`.surfaces`, :mod:`.quadrics`, :mod:`.point_clouds`,
:mod:`.lights`, :mod:`.camera`) read ``context.scene``, ``context.visible_objects`` and
``context.evaluated_depsgraph_get()``. An operator passes ``bpy.context``; a render
engine has a depsgraph of its own instead (the final render's, where what counts is
"shown in renders", or the viewport's). :class:`DepsgraphView` answers the same
questions from that depsgraph: its visible objects are the objects it evaluated, so
an object hidden in the viewport but enabled for rendering takes part in an F12
render, and one disabled for rendering does not (as in Cycles). It reads the evaluated
objects' world matrices in bulk (:meth:`DepsgraphView.unit_sphere_matrices`): an
animation frame of a thousand sphere Empties reads them in a fraction of a millisecond
instead of one object at a time.
"""

import numpy as np


class DepsgraphView:
    """The ``context`` of the scene readers for ``depsgraph`` (see the module)."""

    selected_objects = ()

    def __init__(self, depsgraph):
        self.depsgraph = depsgraph
        self.scene = depsgraph.scene
        self.view_layer = depsgraph.view_layer
        self.visible_objects = [obj.original for obj in depsgraph.objects]
        self._visible = {obj.name for obj in self.visible_objects}
        self._rows = None  # original object → its row of depsgraph.objects, when read

    def unit_sphere_matrices(self, objects) -> np.ndarray:
        """``(K, 4, 4)`` float64: the evaluated world matrix of each of ``objects``
        (originals among :attr:`visible_objects`) times its display size; read for all
        evaluated objects at once (Blender keeps both as float32: exact in float64)."""
        if self._rows is None:
            evaluated = self.depsgraph.objects
            count = len(self.visible_objects)
            matrices = np.empty(count * 16, dtype=np.float32)
            evaluated.foreach_get("matrix_world", matrices)
            sizes = np.empty(count, dtype=np.float32)
            evaluated.foreach_get("empty_display_size", sizes)
            # column-major as Blender stores them
            self._matrices = matrices.reshape(count, 4, 4).transpose(0, 2, 1).astype(np.float64)
            self._sizes = sizes.astype(np.float64)
            self._rows = {obj: row for row, obj in enumerate(self.visible_objects)}
        rows = np.fromiter((self._rows[obj] for obj in objects), dtype=np.intp, count=len(objects))
        matrices = self._matrices[rows]
        matrices[:, :3, :3] *= self._sizes[rows, np.newaxis, np.newaxis]
        return matrices

    def evaluated_depsgraph_get(self):
        return self.depsgraph

    def is_visible(self, obj) -> bool:
        return obj.name in self._visible


def is_visible(context, obj) -> bool:
    """Whether ``obj`` (an original object) is visible to ``context``: shown in the
    viewport for ``bpy.context``, evaluated for a :class:`DepsgraphView`."""
    if isinstance(context, DepsgraphView):
        return context.is_visible(obj)
    return obj.visible_get()
