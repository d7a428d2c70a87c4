# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The bad-input matrix: every operator of the add-on in every hostile scene.

Rows are the operators (``dir(bpy.ops.cg_geometry)``: an operator missing from
:data:`MATRIX` fails :func:`test_every_operator_is_in_the_matrix`), columns the scenes of
``tests/hostile_scenes.py`` (an operator must state what it does in each). Each cell
is one or more :class:`Variant` (operator options and the expected outcome):

- :class:`Poll`: ``poll()`` is False and its poll message says why;
- :class:`Error`: the operator reports an ERROR with this message (a ``RuntimeError``
  in a script) and the scene is exactly what it was (``snapshot()``);
- :class:`Skip`: it finishes as a no-op (CANCELLED) with this report, nothing changed;
- :class:`Done`: it finishes, with exactly the given warning (or none);
- :class:`Starts`: a modal operator whose ``poll()`` passes (its clicks need a window's
  event loop, which background Blender does not run).

In every cell no Python traceback reaches the console, no "Internal error" is reported,
no data-block is left without users, and no object the user had is lost.
"""

import pathlib
import re
from typing import NamedTuple

import bpy
import hostile_scenes
import pytest
from hostile_scenes import CASES, INF, NAN
from scene_state import snapshot

from helpers import view3d_override_args


class Poll(NamedTuple):
    message: str


class Error(NamedTuple):
    message: str


class Skip(NamedTuple):
    message: str


class Done(NamedTuple):
    warning: str | None = None


class Starts(NamedTuple):
    pass


class Variant(NamedTuple):
    expect: object
    options: dict


def variant(expect, **options) -> Variant:
    return Variant(expect, options)


# --- shared outcomes ------------------------------------------------------------------------

OBJECT_MODE = Poll("Switch to Object Mode first")
EDIT_MESH = Poll("Enter Edit Mode on a mesh first")
NO_SURFACE = Error("No visible sphere Empty or quadric to cast against")
NOT_FINITE = r"non-finite|not a finite number|NaN or infinity"
MESH_EDIT_CASES = (
    "mesh_edit_mode",
    "nan_arguments_edit",
    "nan_vertices",
    "degenerate_faces",
    "coincident_vertices",
    "empty_mesh_edit",
)
EDIT_CASES = (*MESH_EDIT_CASES, "curve_edit_mode")


def in_edit_mode(expect) -> dict:
    """The same outcome in every Edit Mode case (mesh or curve)."""
    return dict.fromkeys(EDIT_CASES, expect)


def in_object_mode(expect) -> dict:
    """The same outcome in every Object Mode case."""
    return {name: expect for name in CASES if name not in EDIT_CASES}


# --- the matrix -----------------------------------------------------------------------------
# Adding something: an object at the cursor, into the active collection or, when that
# cannot take objects (a library's), into its nearest editable parent, as Blender does.

ADD_SPHERE = {
    **in_object_mode(Done()),
    **in_edit_mode(OBJECT_MODE),
    "zero_arguments": [variant(Done(), radius=0.0), variant(Done(), location=(0, 0, 0))],
    "negative_arguments": variant(Done(), radius=-1.0),  # clamped to the minimum radius
    "nan_arguments": [
        variant(Error("Radius must be a finite number"), radius=NAN),
        variant(Error("Location must be a finite number"), location=(NAN, 0, 0)),
        variant(Done(), radius=INF),  # clamped to the maximum radius
    ],
}

ADD_QUADRIC = {
    **in_object_mode(Done()),
    **in_edit_mode(OBJECT_MODE),
    "zero_arguments": [
        variant(Error("radius must be positive"), radius=0.0),
        variant(Error("semi-axis a must be positive"), shape="ELLIPSOID", semi_axes=(0, 1, 1)),
        variant(Error("the height range is empty"), shape="CYLINDER", z_min=0.0, z_max=0.0),
    ],
    "negative_arguments": [
        variant(Error("radius must be positive"), radius=-1.0),  # clamped to 0
        variant(Error("the height range is empty"), shape="CONE", z_min=1.0, z_max=-1.0),
    ],
    "nan_arguments": [
        variant(Error("Radius must be a finite number"), radius=NAN),
        variant(Error("Z Max must be a finite number"), z_max=NAN),
        variant(Done(), shape="CYLINDER", use_clip=True, z_max=INF),  # clamped to 3.4e38
        variant(Error("Location must be a finite number"), location=(0, NAN, 0)),
        variant(Error("Rotation must be a finite number"), rotation=(0, 0, NAN)),
    ],
}

CAST_RAY = {
    **in_object_mode(Done()),
    **in_edit_mode(OBJECT_MODE),
    "wrong_types": NO_SURFACE,
    "empty_geometry": NO_SURFACE,
    "no_camera": NO_SURFACE,
    "disabled_collection": NO_SURFACE,
    "hidden_collection": NO_SURFACE,
    "excluded_collection": NO_SURFACE,
    "zero_scale_axis": Error(r'Sphere Empty "Sphere" has a zero scale on some axis'),
    "zero_scale_parent": Error(r'"Mesh" has no −Z axis to cast along \(zero scale on Z\)'),
    "nan_location": Error(r'"Mesh" has a non-finite transform'),  # the active object
    # RNA clamps an infinite scale to 3.4e38: a finite but numerically singular matrix.
    "inf_scale": Error(r'Sphere Empty "Sphere" has a zero scale on some axis'),
    "nan_rotation": Error(r'"Mesh" has a non-finite transform'),
    "nan_other_object": Error(r'Sphere Empty "Sphere" has a non-finite transform'),
    "nan_quadric": Error(r'Quadric "Quadric": radius is not a finite number'),
    "nan_point_cloud": Error(r'Point cloud "Points" has a non-finite position'),
    "nan_radii": Error(r'Point cloud "Points" has a non-finite radius .* at point 1'),
    "zero_arguments": [
        variant(Error("direction has zero length"), direction=(0, 0, 0)),
        variant(Error("direction has zero length"), direction=(0, 0, 0), all_hits=True),
        variant(Done(), origin=(0, 0, 0), direction=(0, 0, -1)),
        variant(Done(), origin=(0, 0, 0), direction=(0, 0, -1), all_hits=True),
        variant(Done(), miss_length=0.0),  # clamped to the minimum
    ],
    "negative_arguments": variant(Done(), miss_length=-5.0),
    "nan_arguments": [
        variant(Error("origin contains 1 non-finite"), origin=(NAN, 0, 0)),
        variant(Error("direction contains 1 non-finite"), direction=(0, 0, NAN)),
        variant(Error("origin contains 1 non-finite"), origin=(NAN, 0, 0), all_hits=True),
        variant(Done(), direction=(INF, 0, 0)),  # clamped to 3.4e38: a valid direction
    ],
}

# The render casts from the scene camera, which test_cell adds to every scene that has
# none but "no_camera" (it is not the hostile part elsewhere); it works in any mode.
RENDER_PASSES = ("LAMBERT", "DEPTH", "NORMAL", "INDEX")
NO_RENDER_SURFACE = Error("No visible sphere Empty or quadric to cast against, nor a point cloud")
RENDER = {
    **{name: Done() for name in CASES},
    **dict.fromkeys(
        (
            "wrong_types",
            "nan_vertices",
            "degenerate_faces",
            "coincident_vertices",
            "empty_mesh_edit",
            "empty_geometry",
            "disabled_collection",
            "hidden_collection",
            "excluded_collection",
        ),
        NO_RENDER_SURFACE,
    ),
    "no_camera": Error("The scene has no camera: add a camera and make it the active camera"),
    "nan_camera": Error("camera matrix contains 1 non-finite value"),
    "zero_scale_camera": Error("the camera has a zero scale"),
    "zero_scale_axis": Error(r'Sphere Empty "Sphere" has a zero scale on some axis'),
    "zero_scale_parent": Error(r'Sphere Empty "Sphere" has a zero scale on some axis'),
    "inf_scale": Error(r'Sphere Empty "Sphere" has a zero scale on some axis'),
    "nan_location": Error(r'Sphere Empty "Sphere" has a non-finite transform'),
    "nan_rotation": Error(r'Sphere Empty "Sphere" has a non-finite transform'),
    "nan_other_object": Error(r'Sphere Empty "Sphere" has a non-finite transform'),
    "nan_quadric": Error(r'Quadric "Quadric": radius is not a finite number'),
    "nan_point_cloud": Error(r'Point cloud "Points" has a non-finite position .* at point 1'),
    "nan_radii": Error(r'Point cloud "Points" has a non-finite radius .* at point 1'),
    "healthy_objects": [
        *(variant(Done(), render_pass=name) for name in RENDER_PASSES),
        variant(Error("The Shadow pass is lit by sun and point lights"), render_pass="SHADOW"),
        variant(Done(), render_pass="AMBIENT_OCCLUSION", ao_samples=2),
    ],
    # Clamped to 1 sample and 1e-6 m.
    "zero_arguments": variant(
        Done(), render_pass="AMBIENT_OCCLUSION", ao_samples=0, ao_distance=0.0
    ),
    "negative_arguments": variant(
        Done(), render_pass="AMBIENT_OCCLUSION", ao_samples=-3, ao_distance=-1.0
    ),
    "nan_arguments": [
        variant(
            Error("AO Distance must be a finite number"),
            render_pass="AMBIENT_OCCLUSION",
            ao_distance=NAN,
        ),
        variant(Done(), render_pass="AMBIENT_OCCLUSION", ao_samples=2, ao_distance=INF),
    ],
}

# Picking rays is modal: each click casts (bad input is then a warning in the header,
# through the same cast as cast_ray); only the poll can be checked without events.
PICK_RAY = {**in_object_mode(Starts()), **in_edit_mode(OBJECT_MODE), "no_view3d": Poll("3D View")}

FEW_OBJECTS = Error(r"Select at least 2 objects to fit a line through their origins")
FIT_LINE = {
    **in_object_mode(Done()),
    **dict.fromkeys(MESH_EDIT_CASES, Done()),
    "curve_edit_mode": Poll("Use Object Mode, or Edit Mode on meshes"),
    "nothing_selected": Poll("Select at least one object"),
    "excluded_collection": Poll("Select at least one object"),
    "disabled_collection": Poll("Select at least one object"),
    "hidden_collection": Poll("Select at least one object"),
    "no_camera": Poll("Select at least one object"),
    "nan_quadric": FEW_OBJECTS,
    "nan_location": Error("points contains 3 non-finite"),
    "zero_scale_parent": Error(r"All 3 points coincide at \(0, 0, 0\)"),
    "coincident_objects": Error(r"All 3 points coincide at \(1, 1, 1\)"),
    "empty_geometry": Error(r"All 2 points coincide at \(0, 0, 0\)"),
    "nan_vertices": Error("points contains 6 non-finite"),
    "coincident_vertices": [
        variant(Error(r"All 5 points coincide at \(1, 1, 1\)")),
        variant(Error("the line is vertical"), method="LEAST_SQUARES"),
    ],
    "empty_mesh_edit": Error(r"Select at least 2 vertices to fit a line \(0 selected\)"),
    "degenerate_faces": Done(),  # collinear vertices: a perfect line
    "healthy_objects": [
        variant(Done()),
        variant(Done(), method="LEAST_SQUARES", space="LOCAL", residual_edges=True),
    ],
    "zero_scale_axis": [
        variant(Done()),
        variant(
            Error("has a zero scale, so it has no local space"),
            method="LEAST_SQUARES",
            space="LOCAL",
        ),
    ],
    "nan_rotation": [
        variant(Done()),  # the origins are finite
        variant(
            Error("'Mesh' has a non-finite transform .*, so it has no local space"),
            method="LEAST_SQUARES",
            space="LOCAL",
        ),
    ],
    "mesh_edit_mode": [variant(Done()), variant(Done(), method="LEAST_SQUARES", plane="YZ")],
}

NO_FIT_SELECTION = Poll("Select at least one object")
NO_SELECTION_CASES = (
    "nothing_selected",
    "excluded_collection",
    "disabled_collection",
    "hidden_collection",
    "no_camera",
)


def shape_fit(**cells) -> dict:
    """A row of a plane, circle or sphere fit: the line fit's polls, its own outcomes."""
    return {
        **in_object_mode(Done()),
        **dict.fromkeys(MESH_EDIT_CASES, Done()),
        "curve_edit_mode": Poll("Use Object Mode, or Edit Mode on meshes"),
        **dict.fromkeys(NO_SELECTION_CASES, NO_FIT_SELECTION),
        "healthy_objects": [variant(Done()), variant(Done(), robust=True)],
        "nan_arguments": [
            variant(Error("Inlier Threshold must be a finite number"), robust=True, threshold=NAN),
            variant(Done(), robust=True, threshold=INF),  # every point is an inlier
        ],
        "negative_arguments": variant(Done(), robust=True, threshold=-1.0),  # clamped to 0
        **cells,
    }


def flat_fits(shape: str) -> dict:
    """The cells where a plane or circle fit finds too few or degenerate points."""
    objects = rf"Select at least 3 objects to fit a {shape} through their origins"
    return {
        **dict.fromkeys(
            ("empty_geometry", "nan_other_object", "nan_point_cloud", "nan_radii"),
            Error(rf"{objects} \(2 selected\)"),
        ),
        "nan_quadric": Error(rf"{objects} \(1 selected\)"),
        "empty_mesh_edit": Error(rf"Select at least 3 vertices to fit a {shape} \(0 selected\)"),
        "nan_location": Error("points contains 3 non-finite"),
        "nan_vertices": Error("points contains 6 non-finite"),
        "zero_scale_parent": Error(rf"All 3 points coincide at \(0, 0, 0\): a {shape} needs"),
        "coincident_objects": Error(rf"All 3 points coincide at \(1, 1, 1\): a {shape} needs"),
        "coincident_vertices": Error(rf"All 5 points coincide at \(1, 1, 1\): a {shape}"),
        "degenerate_faces": Error(f"The 5 points are collinear: they do not determine a {shape}"),
    }


FIT_PLANE = shape_fit(**flat_fits("plane"))
FIT_CIRCLE = shape_fit(**flat_fits("circle"))
# The hostile scenes select at most 3 objects, and their meshes lie in planes: a sphere
# fit is refused in every one of them (its successes are in test_fit_shapes.py).
THREE_OBJECTS = Error(
    r"Select at least 4 objects to fit a sphere through their origins \(3 selected\)"
)
FIT_SPHERE = {
    **shape_fit(),
    **in_object_mode(THREE_OBJECTS),
    "healthy_objects": [variant(THREE_OBJECTS), variant(THREE_OBJECTS, robust=True)],
    "nan_arguments": variant(THREE_OBJECTS, robust=True, threshold=INF),
    **dict.fromkeys(
        ("mesh_edit_mode", "nan_arguments_edit", "linked_results"),
        Error("The 5 points are coplanar: they do not determine a sphere"),
    ),
    **dict.fromkeys(
        ("empty_geometry", "nan_other_object", "nan_point_cloud", "nan_radii"),
        Error(r"Select at least 4 objects to fit a sphere through their origins \(2 selected\)"),
    ),
    "nan_quadric": Error(r"Select at least 4 objects .* \(1 selected\)"),
    "wrong_types": Done(),  # four origins not in a plane: any object's origin is a point
    "empty_mesh_edit": Error(r"Select at least 4 vertices to fit a sphere \(0 selected\)"),
    "nan_vertices": Error("points contains 6 non-finite"),
    "coincident_vertices": Error(r"All 5 points coincide at \(1, 1, 1\): a sphere"),
    "degenerate_faces": Error("The 5 points are collinear: they do not determine a sphere"),
    **dict.fromkeys(NO_SELECTION_CASES, NO_FIT_SELECTION),
}

ROTATE = {
    **in_object_mode(Done()),
    **in_edit_mode(OBJECT_MODE),
    "nothing_selected": Poll("Select at least one object"),
    "excluded_collection": Poll("Select at least one object"),
    "disabled_collection": Poll("Select at least one object"),
    "hidden_collection": Poll("Select at least one object"),
    "no_camera": Poll("Select at least one object"),
    "linked_library": Error(r"Select at least one \(editable\) object to rotate"),
    "linked_active_collection": Error(r"Select at least one \(editable\) object to rotate"),
    "library_override": Error(r"Select at least one \(editable\) object to rotate"),
    "linked_results": Done(),  # the local objects turn, the linked ones are left alone
    "zero_scale_parent": Error(r"Nothing was rotated: .* 3 have zero scale"),
    "nan_location": Error(r'"Mesh" has a non-finite transform'),
    "nan_rotation": [
        variant(Error(r'"Mesh" has a non-finite transform')),
        variant(Error(r'"Mesh" has a non-finite transform'), orientation="LOCAL"),
    ],
    "nan_other_object": [
        variant(Error(r'"Sphere" has a non-finite transform'), orientation="LOCAL"),
        variant(Error(r'"Sphere" has a non-finite transform'), pivot="INDIVIDUAL_ORIGINS"),
    ],
    "zero_arguments": [
        variant(Error("axis has zero length"), axis=(0, 0, 0)),
        variant(Error("q is a zero quaternion"), input_mode="QUATERNION", quaternion=(0, 0, 0, 0)),
        variant(Done(), angle=0.0),
    ],
    "nan_arguments": [
        variant(Error(NOT_FINITE), angle=NAN),
        variant(Done(), axis=(INF, 0, 0)),  # clamped to 3.4e38: a valid axis
        variant(Error(NOT_FINITE), input_mode="QUATERNION", quaternion=(1, NAN, 0, 0)),
    ],
    "healthy_objects": [
        variant(Done(), orientation="LOCAL", pivot="ACTIVE_ELEMENT"),
        variant(Done(), pivot="CURSOR", use_quaternion_mode=True),
    ],
    "no_view3d": variant(Done("No 3D View here"), orientation="VIEW"),
}

ANIMATE_ACTIVE = Poll("Make the object to animate active")
TO_QUATERNION = {"target": "QUATERNION", "target_quaternion": (0.5, 0.5, 0.5, 0.5)}
SLERP = {
    **in_object_mode(variant(Done(), **TO_QUATERNION)),
    **in_edit_mode(OBJECT_MODE),
    "nothing_selected": ANIMATE_ACTIVE,
    "excluded_collection": ANIMATE_ACTIVE,
    "no_camera": ANIMATE_ACTIVE,
    "healthy_objects": [
        variant(Done(), **TO_QUATERNION),
        variant(Error(r"select exactly one object besides the active one \(2 selected\)")),
        variant(Done(), target="OBJECT", target_name="Quadric", keys="ENDS"),
        variant(Error(r"key at least 2 orientations .* \(0 keyed there\)"), interpolation="SQUAD"),
    ],
    "linked_library": variant(
        Error(r"Make the \(editable\) object to animate active"), **TO_QUATERNION
    ),
    "linked_active_collection": variant(
        Error(r"Make the \(editable\) object to animate active"), **TO_QUATERNION
    ),
    "library_override": variant(
        Error(r"Make the \(editable\) object to animate active"), **TO_QUATERNION
    ),
    "nan_location": variant(Error(r'"Mesh" has a non-finite transform'), **TO_QUATERNION),
    "nan_rotation": variant(Error(r'"Mesh" has a non-finite transform'), **TO_QUATERNION),
    "nan_other_object": variant(Error(r'"Sphere" has a non-finite transform')),
    "zero_arguments": [
        variant(Error("zero quaternion"), target="QUATERNION", target_quaternion=(0, 0, 0, 0)),
        variant(
            Error(r"The end frame \(5\) must come after"),
            frame_start=5,
            frame_end=5,
            **TO_QUATERNION,
        ),
        variant(Error("must be another object"), target="OBJECT", target_name="Mesh"),
    ],
    "negative_arguments": variant(Done(), frame_start=-20, frame_end=-10, **TO_QUATERNION),
    "nan_arguments": variant(
        Error(NOT_FINITE), target="QUATERNION", target_quaternion=(NAN, 0, 0, 1)
    ),
    "wrong_types": variant(
        Error("There is no object 'Nobody'"), target="OBJECT", target_name="Nobody"
    ),
}

CONVERT = {
    **in_object_mode(Done()),
    **in_edit_mode(OBJECT_MODE),
    "nothing_selected": Poll("Select at least one object"),
    "excluded_collection": Poll("Select at least one object"),
    "disabled_collection": Poll("Select at least one object"),
    "hidden_collection": Poll("Select at least one object"),
    "no_camera": Poll("Select at least one object"),
    "linked_library": Error(r"Select at least one \(editable\) object to convert"),
    "linked_active_collection": Error(r"Select at least one \(editable\) object to convert"),
    "library_override": Error(r"Select at least one \(editable\) object to convert"),
    "nan_rotation": Error("non-finite"),
    "nan_other_object": Error("non-finite"),
    "healthy_objects": [
        variant(Done()),
        variant(Skip("All selected objects already use XYZ"), rotation_mode="XYZ"),
        variant(Done(), rotation_mode="AXIS_ANGLE"),
    ],
}

NO_QUATERNION_KEYS = Skip("None of the selected objects has quaternion rotation keys")
CONTINUOUS = {
    **in_object_mode(NO_QUATERNION_KEYS),
    **in_edit_mode(OBJECT_MODE),
    **dict.fromkeys(NO_SELECTION_CASES, Poll("Select at least one object")),
    **dict.fromkeys(
        ("linked_library", "linked_active_collection", "library_override"),
        Error(r"Select at least one \(editable\) object with quaternion keys"),
    ),
}

NO_FACE = Error("No face is selected; select faces in Edit Mode first")
ZERO_AREA = Error(r"All 2 selected face\(s\) have zero area")
WEIGHTS = {
    **in_object_mode(EDIT_MESH),
    **dict.fromkeys(MESH_EDIT_CASES, Done()),
    "curve_edit_mode": EDIT_MESH,
    "nan_vertices": Error("positions contains 6 non-finite"),
    "degenerate_faces": ZERO_AREA,
    "coincident_vertices": ZERO_AREA,
    "empty_mesh_edit": NO_FACE,
    "nan_arguments_edit": [
        variant(Error(NOT_FINITE), source="POINT", point=(NAN, 0, 0)),
        variant(Error("Inside Tolerance must be a finite number"), tolerance=NAN),
        # Clamped to 3.4e38: the quad's corners coincide as seen from so far away, so its
        # mean value weights do not exist in float64 and it is skipped (the triangle is not).
        variant(Done("Skipped 1 selected face"), source="POINT", point=(0, INF, 0)),
    ],
}

COLORS = {
    **in_object_mode(EDIT_MESH),
    **dict.fromkeys(MESH_EDIT_CASES, Done()),
    "curve_edit_mode": EDIT_MESH,
    "empty_mesh_edit": NO_FACE,
}

INTERPOLATE = {
    **{name: variant(expect, attribute="weight") for name, expect in WEIGHTS.items()},
    "mesh_edit_mode": [
        variant(Done(), attribute="weight"),
        variant(Error("Choose the attribute to interpolate")),
        variant(Error("has no attribute named 'missing'"), attribute="missing"),
        variant(Error("holds INT values"), attribute=".corner_vert"),
    ],
    "nan_arguments_edit": variant(
        Error("Point must be a finite number"),
        attribute="weight",
        source="POINT",
        point=(0, NAN, 0),
    ),
}

SELECT_QUADRIC = Poll(r"Select a quadric Empty \(Add › CG Geometry › Quadric\)")
QUADRIC_TO_MESH = {
    **in_object_mode(Done()),
    **in_edit_mode(OBJECT_MODE),
    **dict.fromkeys(
        (
            "nothing_selected",
            "wrong_types",
            "nan_other_object",
            "empty_geometry",
            "nan_point_cloud",
            "nan_radii",
            "no_camera",
            "disabled_collection",
            "hidden_collection",
            "excluded_collection",
        ),
        SELECT_QUADRIC,
    ),
    "zero_scale_axis": Error(r'Quadric "Quadric": the quadric\'s transform is not invertible'),
    "zero_scale_parent": Error(r'Quadric "Quadric": the quadric\'s transform is not invertible'),
    "inf_scale": Error(r'Quadric "Quadric": the quadric\'s transform is not invertible'),
    "nan_location": Error(r'Quadric "Quadric": matrix contains 1 non-finite'),
    "nan_rotation": Error(r'Quadric "Quadric": matrix contains 9 non-finite'),
    "nan_quadric": Error(r'Quadric "Quadric": radius is not a finite number'),
    "zero_arguments": variant(Done(), segments=0, rings=0),  # clamped to 3 and 1
}

# Casting from a mesh needs an active mesh (in Object or Edit Mode) and surfaces to hit.
MESH_ACTIVE = Poll("Make a mesh object active")
LINKED_MESH = Error(r'The mesh of "Lib Mesh" is linked from a library, so no attribute')
MESH_ZERO_SCALE = Error(r'"Mesh" has a zero scale on some axis, so its normals have no direction')
MESH_NOT_FINITE = Error(r'"Mesh" has a non-finite transform')
NO_VERTICES = Error(r'The mesh "Empty Mesh" has no vertices to cast from')
MESH_RAYS = {
    **{name: Done() for name in CASES},
    **dict.fromkeys(
        (
            "nothing_selected",
            "curve_edit_mode",
            "wrong_types",
            "linked_active_collection",
            "zero_scale_axis",
            "nan_quadric",
            "nan_point_cloud",
            "nan_radii",
            "no_camera",
            "excluded_collection",
        ),
        MESH_ACTIVE,
    ),
    "linked_library": LINKED_MESH,
    "library_override": LINKED_MESH,
    "zero_scale_parent": [
        variant(MESH_ZERO_SCALE),
        variant(Error(r'Sphere Empty "Sphere" has a zero scale on some axis'), along="FIXED"),
    ],
    # RNA clamps an infinite scale to 3.4e38: a finite but numerically singular matrix.
    "inf_scale": MESH_ZERO_SCALE,
    "nan_location": MESH_NOT_FINITE,
    "nan_rotation": MESH_NOT_FINITE,
    "nan_other_object": Error(r'Sphere Empty "Sphere" has a non-finite transform'),
    "nan_vertices": Error(r'The mesh "Mesh" has a non-finite position .* at vertex 1'),
    "degenerate_faces": [
        variant(Error(r'Vertex 0 of "Mesh" has no normal \(2 in all\): a loose vertex at')),
        variant(NO_SURFACE, domain="FACE"),  # Blender gives a face without area the normal +Z
    ],
    "coincident_vertices": NO_SURFACE,
    "empty_mesh_edit": NO_VERTICES,
    "empty_geometry": NO_VERTICES,
    "disabled_collection": NO_SURFACE,
    "hidden_collection": NO_SURFACE,
    "zero_arguments": [
        variant(Error("direction has zero length"), along="FIXED", direction=(0, 0, 0)),
        variant(Done(), along="FIXED", direction=(0, 0, 1)),
    ],
    "nan_arguments": [
        variant(Error("Direction must be a finite number"), along="FIXED", direction=(NAN, 0, 0)),
        variant(Done(), along="FIXED", direction=(INF, 0, 0)),  # clamped to 3.4e38: valid
    ],
    "healthy_objects": [
        variant(Done()),
        variant(Done(), domain="FACE", along="FIXED", direction=(0, 0, -1)),
        variant(Done(), selected_only=False),
    ],
}

SELECT_MEASURED = Poll("Select a mesh or a point cloud")
# A cylinder scaled unevenly has no closest points here: it is left out, and named.
CYLINDER_LEFT_OUT = Done(r"Left out 1 quadric\(s\) that have no closest points .*: Quadric")
LINKED_DATA = Error(r'The data of "Lib Mesh" is linked from a library, so no attribute')
SPHERE_ZERO_SCALE = Error(r'Sphere Empty "Sphere" has a zero scale on some axis')
CLOSEST_POINTS = {
    **dict.fromkeys(CASES, Done()),
    "negative_scale": CYLINDER_LEFT_OUT,
    **dict.fromkeys(
        (
            "nothing_selected",
            "wrong_types",
            "nan_quadric",
            "no_camera",
            "disabled_collection",
            "hidden_collection",
            "excluded_collection",
        ),
        SELECT_MEASURED,
    ),
    **dict.fromkeys(
        (
            "mesh_edit_mode",
            "curve_edit_mode",
            "nan_arguments_edit",
            "nan_vertices",
            "degenerate_faces",
            "coincident_vertices",
            "empty_mesh_edit",
        ),
        OBJECT_MODE,
    ),
    **dict.fromkeys(
        ("linked_library", "linked_active_collection", "library_override", "linked_results"),
        LINKED_DATA,
    ),
    # a zero scale on the measured mesh is no error (its points are points); on the sphere it is
    "zero_scale_axis": SPHERE_ZERO_SCALE,
    "zero_scale_parent": SPHERE_ZERO_SCALE,
    "inf_scale": SPHERE_ZERO_SCALE,
    "nan_location": MESH_NOT_FINITE,
    "nan_rotation": MESH_NOT_FINITE,
    "nan_other_object": Error(r'Sphere Empty "Sphere" has a non-finite transform'),
    "empty_geometry": Error(r'The mesh "Empty Mesh" has no vertices to measure from'),
    "nan_point_cloud": Error(r'"Points" has a non-finite position .* at element 1'),
    "nan_radii": Error(r'Point cloud "Points" has a non-finite radius .* at point 1'),
}

MATRIX = {
    "add_analytic_sphere": ADD_SPHERE,
    "add_quadric": ADD_QUADRIC,
    "cast_ray": CAST_RAY,
    "pick_ray": PICK_RAY,
    "render_surfaces": RENDER,
    "fit_line": FIT_LINE,
    "fit_plane": FIT_PLANE,
    "fit_circle": FIT_CIRCLE,
    "fit_sphere": FIT_SPHERE,
    "rotate_quaternion": ROTATE,
    "slerp_keyframes": SLERP,
    "convert_rotation_mode": CONVERT,
    "make_quaternions_continuous": CONTINUOUS,
    "barycentric_weights": WEIGHTS,
    "barycentric_colors": COLORS,
    "interpolate_at_point": INTERPOLATE,
    "quadric_to_mesh": QUADRIC_TO_MESH,
    "cast_rays_from_mesh": MESH_RAYS,
    "closest_points_from_mesh": CLOSEST_POINTS,
}
# Operators that need a scene camera: every case but "no_camera" gets one.
NEEDS_CAMERA = {"render_surfaces"}
# Operators called as the user interface calls them (their invoke reads scene settings).
INVOKED = {"rotate_quaternion", "slerp_keyframes"}


def _variants(cell) -> list[Variant]:
    if isinstance(cell, Variant):
        return [cell]
    if isinstance(cell, list):
        return cell
    return [Variant(cell, {})]


CELLS = [
    pytest.param(operator, case, index, id=f"{operator}-{case}-{index}")
    for operator, row in MATRIX.items()
    for case in CASES
    for index, _ in enumerate(_variants(row.get(case)))
]


def test_every_operator_is_in_the_matrix():
    operators = {name for name in dir(bpy.ops.cg_geometry) if not name.startswith("_")}
    assert operators == set(MATRIX), "add the new operator to MATRIX (or remove a stale row)"


@pytest.mark.parametrize("operator", sorted(MATRIX))
def test_every_row_covers_every_case(operator):
    missing = sorted(set(CASES) - set(MATRIX[operator]))
    unknown = sorted(set(MATRIX[operator]) - set(CASES))
    assert not missing and not unknown, f"missing cases {missing}, unknown cases {unknown}"


def test_the_guarantees_page_gives_the_size_of_the_matrix():
    page = (pathlib.Path(__file__).parents[2] / "docs" / "guarantees.md").read_text("utf-8")
    stated = re.search(r"each of the\s+(\d+) operators in each of\s+(\d+) hostile scenes", page)
    cells = re.search(r"variants of\s+the options: ([\d,]+) cells", page)
    assert stated and cells, "docs/guarantees.md no longer states the matrix's size"
    size = (len(MATRIX), len(CASES), len(CELLS))
    assert (*map(int, stated.groups()), int(cells[1].replace(",", ""))) == size


# --- running one cell -----------------------------------------------------------------------


def _sync_edit_meshes():
    for obj in bpy.context.objects_in_mode:
        obj.update_from_editmode()
    bpy.context.view_layer.update()


def _orphans() -> set:
    """Data-blocks nobody uses (they vanish on save): what a half-done operator leaves."""
    collections = (bpy.data.objects, bpy.data.meshes, bpy.data.collections, bpy.data.actions)
    return {
        (type(block).__name__, block.name_full)
        for data in collections
        for block in data
        if block.users == 0 and not block.use_fake_user
    }


def _reports(output: str, level: str) -> list[str]:
    prefix = f"{level}: "
    return [line[len(prefix) :] for line in output.splitlines() if line.startswith(prefix)]


@pytest.mark.parametrize(("operator", "case", "index"), CELLS)
def test_cell(operator, case, index, capfd):
    expect, options = _variants(MATRIX[operator][case])[index]
    CASES[case][1]()
    if operator in NEEDS_CAMERA and case != "no_camera" and bpy.context.scene.camera is None:
        hostile_scenes.add_camera()
    _sync_edit_meshes()
    before, orphans = snapshot(), _orphans()
    function = getattr(bpy.ops.cg_geometry, operator)
    context = {} if case == "no_view3d" else view3d_override_args()
    capfd.readouterr()
    error, result = "", None
    with bpy.context.temp_override(**context):
        poll = function.poll()
        if not isinstance(expect, Starts):
            try:
                mode = "INVOKE_DEFAULT" if operator in INVOKED else "EXEC_DEFAULT"
                result = function(mode, **options)
            except RuntimeError as exc:
                error = str(exc)
    out, err = capfd.readouterr()
    _sync_edit_meshes()
    after = snapshot()

    assert "Traceback" not in out + err + error, out + err + error
    assert "Internal error" not in out + error, out + error
    assert _orphans() <= orphans, "the operator left data-blocks without users"
    assert set(before["objects"]) <= set(after["objects"]), "an object was lost"
    if isinstance(expect, Poll):
        assert not poll
        assert re.match(rf"Operator bpy\.ops\.cg_geometry\.{operator}\.poll\(\) ", error), error
        assert re.search(expect.message, error), error
    elif isinstance(expect, Starts):
        assert poll
    else:
        assert poll, f"poll failed: {error}"
    if isinstance(expect, Error):
        assert re.match(r"Error: ", error), f"expected an error, got {result} {error}"
        assert re.search(expect.message, error), error
    if isinstance(expect, Skip):
        assert result == {"CANCELLED"}, error
        assert any(re.search(expect.message, r) for r in _reports(out, "Info")), out
    if isinstance(expect, Done):
        assert result == {"FINISHED"}, error
        warnings = _reports(out, "Warning")
        if expect.warning is None:
            assert not warnings
        else:
            assert any(re.search(expect.warning, w) for w in warnings), warnings
    else:
        assert after == before, "the scene changed"


# --- regressions: where the matrix found a bug, what the fix must keep true -----------------


@pytest.mark.parametrize("operator", ["add_analytic_sphere", "add_quadric"])
def test_adding_with_a_linked_active_collection_adds_to_the_scene_collection(operator):
    hostile_scenes.linked_active_collection()
    assert getattr(bpy.ops.cg_geometry, operator)() == {"FINISHED"}
    added = bpy.context.active_object
    assert added.library is None
    assert list(added.users_collection) == [bpy.context.scene.collection]


def test_quadric_to_mesh_of_a_linked_quadric_goes_to_an_editable_collection():
    hostile_scenes.linked_library()
    assert bpy.ops.cg_geometry.quadric_to_mesh() == {"FINISHED"}
    mesh = bpy.context.active_object
    assert mesh.name == "Lib Quadric Mesh" and mesh.library is None
    assert list(mesh.users_collection) == [bpy.context.scene.collection]
    assert len(mesh.data.polygons) > 0


def test_results_linked_from_a_library_are_left_alone():
    hostile_scenes.linked_results()
    linked = {
        o.name_full: getattr(o.data, "name_full", None) for o in bpy.data.objects if o.library
    }
    assert bpy.ops.cg_geometry.cast_ray(origin=(0, 0, 0), direction=(0, 0, -1)) == {"FINISHED"}
    assert bpy.ops.cg_geometry.fit_line() == {"FINISHED"}
    assert {
        o.name_full: getattr(o.data, "name_full", None) for o in bpy.data.objects if o.library
    } == linked
    local = [c for c in bpy.context.scene.collection.children if c.library is None]
    assert [c.name for c in local] == ["CG Geometry Results"]
    assert sorted(obj.name for obj in local[0].objects) == ["Fitted Line", "Ray", "Ray Hit"]


def test_slerp_on_an_object_without_animation_replaces_no_keys(capfd):
    hostile_scenes.healthy_objects()
    capfd.readouterr()
    bpy.ops.cg_geometry.slerp_keyframes(target="QUATERNION", target_quaternion=(0, 1, 0, 0))
    assert "(24 keys, 0 old keys replaced)" in capfd.readouterr().out
    bpy.ops.cg_geometry.slerp_keyframes(target="QUATERNION", frame_start=10, frame_end=30)
    assert "(21 keys, 15 old keys replaced)" in capfd.readouterr().out
