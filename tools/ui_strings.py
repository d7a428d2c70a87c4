# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Collect every user-facing string of the add-on, as ``(context, msgid)`` translation keys.

Two sources, as Blender's own message extraction (``bl_i18n_utils``) has them:

- **RNA** (:func:`rna_messages`, needs ``bpy`` with the add-on enabled): the registered
  operators (label in their translation context, "Operator"; description; properties),
  panels and menus (label, tooltip: ``bl_description`` or the docstring, the sidebar
  tab), and property groups (each
  property's name and description, enum items' names and descriptions). Names equal to
  their identifier are skipped, as Blender's extraction does. Properties that come from
  Blender's own mixins (``AddObjectHelper``) are Blender's strings, not ours.
- **Source** (:func:`source_messages`, plain Python, an AST scan of ``addon/``): the
  templates passed to ``report(...)``, ``operator.report(...)``, ``poll_require(...)``,
  ``poll_message_set(...)``, the constructors of the add-on's message errors
  (``SceneInputError``, ``GeometryError`` and subclasses), ``pgettext*(...)``, and the
  ``text=``/``heading=`` of layout calls (``label``, ``operator``, ``prop``, ``menu``,
  ...) unless ``translate=False``, in the context Blender looks them up in: an
  operator button's text in the operator's ("Operator"), others in the default one,
  a ``text_ctxt=`` (a literal or ``contexts.NAME`` of ``addon/translations/contexts.py``)
  where given, also on a drawing helper's call. A message may be a literal, a conditional between
  literals, a local variable assigned literals, or a parameter of a helper that draws
  it (``value_row(box, "Faces", ...)``, in any module): its call sites are followed.

A message argument that is none of these (an f-string, a computed value) is
*unresolved*: :func:`source_messages` returns it with its place, so a test can insist
that each one is either made translatable or explained.

    python tools/ui_strings.py            # the source messages, one per line
"""

import ast
import dataclasses
import importlib.util
import inspect
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
ADDON = ROOT / "addon"
DEFAULT_CONTEXT = "*"
OPERATOR_CONTEXT = "Operator"

# Layout methods whose keyword arguments are drawn (and translated) as interface text.
LAYOUT_METHODS = frozenset(
    {
        "label", "operator", "prop", "props_enum", "prop_enum", "prop_menu_enum",
        "prop_search", "prop_tabs_enum", "prop_with_popover", "menu", "menu_contents",
        "operator_menu_enum", "popover", "row", "column", "box", "panel", "panel_prop",
        "template_list",
    }
)  # fmt: skip
TEXT_KEYWORDS = ("text", "heading")
OPERATOR_METHODS = frozenset({"operator", "operator_menu_enum"})
# Translation functions: their first argument is a msgid, their second the context.
PGETTEXT = frozenset({"pgettext", "pgettext_iface", "pgettext_tip", "pgettext_rpt"})
# (function name, index of the message argument) of the add-on's message sinks.
MESSAGE_CALLS = {"report": 2, "poll_require": 2, "poll_message_set": 0}
ERROR_ROOT = "MessageTemplateError"


@dataclasses.dataclass(frozen=True)
class Place:
    """Where a message is used: file (relative to the repository) and line."""

    path: str
    line: int

    def __str__(self) -> str:
        return f"{self.path}:{self.line}"


@dataclasses.dataclass(frozen=True)
class Unresolved:
    """A message argument that is not made of literals: its place and source text."""

    place: Place
    expression: str


def _python_files(root: pathlib.Path) -> list[pathlib.Path]:
    return sorted(path for path in root.rglob("*.py") if "__pycache__" not in path.parts)


def _name_of(function: ast.expr) -> str | None:
    if isinstance(function, ast.Name):
        return function.id
    if isinstance(function, ast.Attribute):
        return function.attr
    return None


def error_classes(trees) -> set[str]:
    """Names of the add-on's classes deriving (transitively) from MessageTemplateError."""
    bases = {}
    for tree in trees:
        for node in ast.walk(tree):
            if isinstance(node, ast.ClassDef):
                bases[node.name] = {_name_of(base) for base in node.bases}
    found, changed = {ERROR_ROOT}, True
    while changed:
        changed = False
        for name, parents in bases.items():
            if name not in found and parents & found:
                found.add(name)
                changed = True
    return found


class _Scope:
    """What local names in one function (or a module's top level) are assigned.

    ``assigned`` maps a name to the expressions assigned to it; a name unpacked from a
    call of a function of the same module (``template, values = summary(result)``)
    maps to ``(function name, position)``, resolved through that function's returns.
    Names not assigned here are looked up in the module's scope.
    """

    def __init__(self, node, module: "_Scope | None" = None):
        self.module = module
        self.functions = {} if module is None else module.functions
        self.assigned: dict[str, list] = {}
        for child in ast.walk(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef) and module is None:
                self.functions.setdefault(child.name, child)
            if not isinstance(child, ast.Assign):
                continue
            for target in child.targets:
                if isinstance(target, ast.Name):
                    self.assigned.setdefault(target.id, []).append(child.value)
                elif isinstance(target, ast.Tuple) and isinstance(child.value, ast.Call):
                    function = _name_of(child.value.func)
                    for index, element in enumerate(target.elts):
                        if isinstance(element, ast.Name):
                            self.assigned.setdefault(element.id, []).append((function, index))
        self.params = {}
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            self.params = {arg.arg: index for index, arg in enumerate(node.args.args)}

    def values(self, name: str) -> list:
        found = self.assigned.get(name)
        if not found and self.module is not None:
            found = self.module.assigned.get(name)
        return found or []

    def returned(self, function: str, index: int) -> list[tuple[ast.expr, "_Scope"]]:
        """Element ``index`` of each tuple ``function`` (of this module) returns."""
        node = self.functions.get(function)
        if node is None:
            return []
        scope = _Scope(node, self.module or self)
        return [
            (child.value.elts[index], scope)
            for child in ast.walk(node)
            if isinstance(child, ast.Return)
            and isinstance(child.value, ast.Tuple)
            and len(child.value.elts) > index
        ]


def _literals(expression, scope: _Scope, seen=()) -> tuple[set[str], list[ast.expr], set[str]]:
    """Literal strings ``expression`` can be; the parts that are not literals; and the
    parameters of the enclosing function it can be (followed at the call sites)."""
    if isinstance(expression, ast.Constant) and isinstance(expression.value, str):
        return {expression.value}, [], set()
    parts = ()
    if isinstance(expression, ast.IfExp):
        parts = ((expression.body, scope), (expression.orelse, scope))
    elif isinstance(expression, ast.BoolOp):
        parts = tuple((value, scope) for value in expression.values)
    elif isinstance(expression, ast.Call) and _name_of(expression.func) in PGETTEXT:
        parts = tuple((argument, scope) for argument in expression.args[:1])
    elif isinstance(expression, ast.Subscript) and isinstance(expression.value, ast.Name):
        # A lookup in a table of literals: ROOT_LABELS[props.kind].
        for table in scope.values(expression.value.id):
            if isinstance(table, ast.Dict):
                parts += tuple((value, scope) for value in table.values)
            elif isinstance(table, ast.Tuple | ast.List):
                parts += tuple((value, scope) for value in table.elts)
    elif isinstance(expression, ast.Name) and expression.id not in seen:
        if expression.id in scope.params:
            return set(), [], {expression.id}
        seen = (*seen, expression.id)
        for value in scope.values(expression.id):
            if isinstance(value, tuple):
                parts += tuple(scope.returned(*value))
            else:
                parts += ((value, scope),)
    if not parts:
        return set(), [expression], set()
    strings, unresolved, params = set(), [], set()
    for part, part_scope in parts:
        more, rest, names = _literals(part, part_scope, seen)
        strings |= more
        unresolved += rest
        params |= names if part_scope is scope else set()
    return strings, unresolved, params


def _sink_arguments(call: ast.Call, errors: set[str], helpers: dict[str, int]):
    """``(context, message expression)`` pairs a call draws or reports."""
    name = _name_of(call.func)
    keywords = {keyword.arg: keyword.value for keyword in call.keywords}
    if name in PGETTEXT and call.args:
        context = call.args[1] if len(call.args) > 1 else keywords.get("msgctxt")
        yield _context_value(context, DEFAULT_CONTEXT), call.args[0]
        return
    if name in LAYOUT_METHODS and isinstance(call.func, ast.Attribute):
        translate = keywords.get("translate")
        if isinstance(translate, ast.Constant) and translate.value is False:
            return
        # Blender looks an operator button's text up in the operator's context.
        default = OPERATOR_CONTEXT if name in OPERATOR_METHODS else DEFAULT_CONTEXT
        for keyword in TEXT_KEYWORDS:
            if keyword in keywords:  # heading= has its own heading_ctxt=
                context = keywords.get("heading_ctxt" if keyword == "heading" else "text_ctxt")
                yield _context_value(context, default), keywords[keyword]
        return
    index = None
    if name == "report" and isinstance(call.func, ast.Attribute):
        index = 1  # operator.report({'INFO'}, message)
    elif name in MESSAGE_CALLS:
        index = MESSAGE_CALLS[name]
    elif name in errors:
        index = 0
        if "template" in keywords:
            yield DEFAULT_CONTEXT, keywords["template"]
            return
    elif name in helpers:
        index = helpers[name]
    if index is not None and len(call.args) > index:
        argument = call.args[index]
        if not isinstance(argument, ast.Starred):
            yield _context_keyword(keywords, DEFAULT_CONTEXT), argument


def _context_keyword(keywords: dict, default: str) -> str:
    """The ``text_ctxt=`` of a call (a literal or a ``contexts.NAME``), else ``default``."""
    return _context_value(keywords.get("text_ctxt"), default)


def _context_value(context: ast.expr | None, default: str) -> str:
    """A translation context given as a literal or as ``contexts.NAME``, else ``default``."""
    if isinstance(context, ast.Constant):
        return context.value or default
    is_named = isinstance(context, ast.Attribute) and isinstance(context.value, ast.Name)
    if is_named and context.value.id == "contexts":
        return getattr(translation_contexts(), context.attr)
    return default


def translation_contexts():
    """The add-on's own translation contexts (``addon/translations/contexts.py``)."""
    path = ADDON / "translations" / "contexts.py"
    spec = importlib.util.spec_from_file_location("cg_geometry_contexts", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _functions(tree):
    """Each function of the module with its scope (top level: the module's scope)."""
    module = _Scope(tree)
    yield tree, module
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            yield node, _Scope(node, module)


def _direct_calls(function):
    """The calls in ``function``'s own body (not in functions nested inside it)."""
    stack = list(ast.iter_child_nodes(function))
    while stack:
        node = stack.pop()
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
            continue
        if isinstance(node, ast.Call):
            yield node
        stack.extend(ast.iter_child_nodes(node))


def _drawing_helpers(trees, errors: set[str]) -> dict[str, int]:
    """Functions (in any module) that draw one of their parameters, with its index.

    Found to a fixed point, so helpers of helpers count; helpers shared between modules
    (``ui.common.value_row``) are followed at every call site.
    """
    functions = [pair for tree in trees for pair in list(_functions(tree))[1:]]
    helpers: dict[str, int] = {}
    while True:
        found = dict(helpers)
        for node, scope in functions:
            for call in _direct_calls(node):
                for _, argument in _sink_arguments(call, errors, helpers):
                    for param in _literals(argument, scope)[2]:
                        index = scope.params[param]
                        # A method's call sites omit ``self``.
                        is_method = node.args.args and node.args.args[0].arg in {"self", "cls"}
                        found[node.name] = index - 1 if is_method else index
        if found == helpers:
            return helpers
        helpers = found


def _scan_module(tree, errors: set[str], helpers: dict[str, int]):
    """Messages of one module: ``(context, msgid, line)`` and unresolved expressions."""
    messages, unresolved = [], []
    for node, scope in _functions(tree):
        for call in _direct_calls(node):
            for context, argument in _sink_arguments(call, errors, helpers):
                strings, rest, _ = _literals(argument, scope)
                messages += [(context, text, call.lineno) for text in strings if text]
                unresolved += [(part, call.lineno) for part in rest]
    return messages, unresolved


def source_messages(root: pathlib.Path = ADDON):
    """``({(context, msgid): [Place, ...]}, [Unresolved, ...])`` from the add-on's source."""
    files = _python_files(root)
    trees = {path: ast.parse(path.read_text(encoding="utf-8"), str(path)) for path in files}
    errors = error_classes(trees.values())
    helpers = _drawing_helpers(trees.values(), errors)
    messages: dict[tuple[str, str], list[Place]] = {}
    unresolved: list[Unresolved] = []
    for path, tree in trees.items():
        relative = path.relative_to(root.parent).as_posix()
        found, rest = _scan_module(tree, errors, helpers)
        for context, text, line in found:
            messages.setdefault((context, text), []).append(Place(relative, line))
        for expression, line in rest:
            unresolved.append(Unresolved(Place(relative, line), ast.unparse(expression)))
    return messages, unresolved


def _own_properties(cls) -> set[str]:
    """Identifiers of the properties ``cls`` (or a base in the same package) defines."""
    package = cls.__module__.split(".addon.")[0]
    names = set()
    for base in cls.__mro__:
        if base.__module__.startswith(package):
            names |= set(inspect.get_annotations(base))
    return names


def _struct_messages(struct, owned, source, add) -> None:
    """Names, descriptions and enum items of ``struct``'s properties in ``owned``."""
    for prop in struct.properties:
        if prop.identifier not in owned:
            continue
        context = prop.translation_context or DEFAULT_CONTEXT
        if prop.name and prop.name != prop.identifier:
            add(context, prop.name, f"{source}.{prop.identifier}")
        if prop.description:
            add(DEFAULT_CONTEXT, prop.description, f"{source}.{prop.identifier}")
        if prop.type == "ENUM":
            for item in prop.enum_items:
                where = f"{source}.{prop.identifier}:{item.identifier}"
                if item.name and item.name != item.identifier:
                    add(context, item.name, where)
                if item.description:
                    add(DEFAULT_CONTEXT, item.description, where)


def _subclasses(base):
    for cls in base.__subclasses__():
        yield cls
        yield from _subclasses(cls)


def rna_messages(package: str) -> dict[tuple[str, str], list[str]]:
    """``{(context, msgid): [source, ...]}`` of the registered classes of ``package``."""
    import bpy

    messages: dict[tuple[str, str], list[str]] = {}

    def add(context, text, source):
        messages.setdefault((context, text), []).append(source)

    def ours(base):
        return sorted(
            {
                cls
                for cls in _subclasses(base)
                if cls.__module__.startswith(package + ".") and getattr(cls, "is_registered", False)
            },
            key=lambda cls: cls.__name__,
        )

    for cls in ours(bpy.types.Operator):
        category, name = cls.bl_idname.split(".")
        struct = getattr(getattr(bpy.ops, category), name).get_rna_type()
        source = f"bpy.ops.{cls.bl_idname}"
        add(struct.translation_context or OPERATOR_CONTEXT, struct.name, source)
        if struct.description:
            add(DEFAULT_CONTEXT, struct.description, source)
        _struct_messages(struct, _own_properties(cls), source, add)
    for base in (bpy.types.Panel, bpy.types.Menu):
        for cls in ours(base):
            source = f"bpy.types.{cls.__name__}"
            context = getattr(cls, "bl_translation_context", "") or DEFAULT_CONTEXT
            add(context, cls.bl_label, source)
            # Blender takes a panel's or menu's tooltip from bl_description, else from
            # the class docstring as it stands (bpy_rna.cc, bpy_class_validate).
            description = cls.__dict__.get("bl_description") or cls.__doc__
            if description:
                add(DEFAULT_CONTEXT, description, source)
            if getattr(cls, "bl_category", ""):
                add(DEFAULT_CONTEXT, cls.bl_category, source)
    for cls in ours(bpy.types.PropertyGroup):
        _struct_messages(cls.bl_rna, _own_properties(cls), f"bpy.types.{cls.__name__}", add)
    return messages


def main() -> int:
    messages, unresolved = source_messages()
    for (context, text), places in sorted(messages.items()):
        print(f"{context!r:12} {text!r}  # {places[0]}")
    for item in unresolved:
        print(f"UNRESOLVED {item.place}: {item.expression}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
