# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""What differs in Blender's Python API between the supported releases, 4.5 LTS to 5.3.

Everything else in the add-on is written once against the API both sides share; each
function here asks Blender whether it has the newer feature (never its version
number) and falls back on the older spelling.

- F-Curve creation in an action's channelbag: 5.0 added ``group_name`` to
  ``ActionChannelbagFCurves.new()``; 4.5 creates the curve outside any group, so it is
  put in the (found or new) group afterwards.
- Multilayer OpenEXR output: 5.0 made it a media type of its own
  (``image_settings.media_type = 'MULTI_LAYER_IMAGE'``); 4.5 spells it as a file format
  (``file_format = 'OPEN_EXR_MULTILAYER'``).
- Node-based materials and worlds: 5.0 made every material and world use its nodes
  and deprecated ``use_nodes`` (reading it warns).
- The Compositor's node tree: 5.0 made it a node group of its own
  (``scene.compositing_node_group``, its result through a Group Output); 5.3 deprecated
  that property (reading it warns) for the node group of a compositor effect
  (``scene.compositor_effects``); 4.5 has ``scene.node_tree`` after
  ``scene.use_nodes = True``, its result through a Composite node.
- Render pass names: 5.0 renamed Cycles' (and every engine's) built-in passes
  "IndexOB" to "Object Index" and "AO" to "Ambient Occlusion", in the release that
  made media types; the media type stands for the rename (the names themselves exist
  only once a render has run).
"""

import bpy


def _has_parameter(struct, function: str, parameter: str) -> bool:
    """Whether the RNA function ``struct.function`` takes ``parameter``."""
    return parameter in struct.bl_rna.functions[function].parameters


FCURVE_NEW_TAKES_GROUP = _has_parameter(bpy.types.ActionChannelbagFCurves, "new", "group_name")


def new_fcurve(bag, data_path: str, index: int, group_name: str):
    """A new F-Curve of ``data_path[index]`` in the channelbag ``bag``, in the group named
    ``group_name`` (created when the channelbag has none of that name)."""
    if FCURVE_NEW_TAKES_GROUP:
        return bag.fcurves.new(data_path, index=index, group_name=group_name)
    fcurve = bag.fcurves.new(data_path, index=index)
    fcurve.group = bag.groups.get(group_name) or bag.groups.new(group_name)
    return fcurve


HAS_MEDIA_TYPE = "media_type" in bpy.types.ImageFormatSettings.bl_rna.properties


def set_multilayer_exr(image_settings) -> None:
    """Make ``image_settings`` (e.g. ``scene.render.image_settings``) write multilayer
    OpenEXR files, every pass of every view layer in one file."""
    if HAS_MEDIA_TYPE:
        image_settings.media_type = "MULTI_LAYER_IMAGE"
    image_settings.file_format = "OPEN_EXR_MULTILAYER"


def set_image_format(image_settings, file_format: str) -> None:
    """Make ``image_settings`` write single images of ``file_format`` ("PNG",
    "OPEN_EXR", ...; 5.x offers them under the media type "IMAGE" only)."""
    if HAS_MEDIA_TYPE:
        image_settings.media_type = "IMAGE"
    image_settings.file_format = file_format


def is_multilayer_exr(image_settings) -> bool:
    """Whether ``image_settings`` write multilayer OpenEXR files."""
    if HAS_MEDIA_TYPE and image_settings.media_type != "MULTI_LAYER_IMAGE":
        return False
    return image_settings.file_format == "OPEN_EXR_MULTILAYER"


# The built-in passes whose names differ (see the module); the others are the same.
PASS_NAMES = {"IndexOB": "Object Index", "AO": "Ambient Occlusion"} if HAS_MEDIA_TYPE else {}


def pass_name(name: str) -> str:
    """The running Blender's name of the built-in pass 4.5 calls ``name``."""
    return PASS_NAMES.get(name, name)


def uses_nodes(datablock) -> bool:
    """Whether a material or world renders through its node tree (always, where
    ``use_nodes`` is deprecated)."""
    prop = type(datablock).bl_rna.properties.get("use_nodes")
    if prop is None or getattr(prop, "is_deprecated", False):
        return True
    return datablock.use_nodes


def _scene_property(name: str):
    """The RNA property ``Scene.name`` where it exists and is not deprecated, else None
    (asked of the RNA, so that a deprecated one is never read)."""
    prop = bpy.types.Scene.bl_rna.properties.get(name)
    return None if prop is None or getattr(prop, "is_deprecated", False) else prop


# How the running Blender keeps the compositor's node group (see the module).
COMPOSITOR_EFFECTS = _scene_property("compositor_effects") is not None
COMPOSITING_NODE_GROUP = _scene_property("compositing_node_group") is not None


def new_compositor_tree(scene):
    """An empty compositor node tree for ``scene`` and the node whose first input is the
    composited image: ``(tree, output node)``."""
    if COMPOSITOR_EFFECTS or COMPOSITING_NODE_GROUP:
        tree = bpy.data.node_groups.new("Compositing", "CompositorNodeTree")
        if COMPOSITOR_EFFECTS:
            scene.compositor_effects.new("Compositing").node_group = tree
        else:
            scene.compositing_node_group = tree
        tree.interface.new_socket("Image", in_out="OUTPUT", socket_type="NodeSocketColor")
        return tree, tree.nodes.new("NodeGroupOutput")
    scene.use_nodes = True
    tree = scene.node_tree
    for node in list(tree.nodes):
        tree.nodes.remove(node)
    return tree, tree.nodes.new("CompositorNodeComposite")
