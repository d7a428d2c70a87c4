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
render, and one disabled for rendering does not (as in Cycles).
"""


class DepsgraphView:
    """The ``context`` of the scene readers for ``depsgraph`` (see the module)."""

    selected_objects = ()

    def __init__(self, depsgraph):
        self.depsgraph = depsgraph
        self.scene = depsgraph.scene
        self.view_layer = depsgraph.view_layer
        self.visible_objects = [obj.original for obj in depsgraph.objects]
        self._visible = {obj.name for obj in self.visible_objects}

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
