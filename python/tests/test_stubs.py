"""The type stubs and docstrings stay current: every public name of the extension module has a
stub (and every stub a name), with the same public methods and properties per class, and
everything public carries a docstring."""

import ast
import inspect
import pathlib

import sinew
from sinew import _sinew

STUBS = pathlib.Path(__file__).resolve().parents[1] / "sinew" / "_sinew.pyi"


def public(names):
    return {n for n in names if not n.startswith("_")}


def stub_tree():
    return ast.parse(STUBS.read_text(encoding="utf-8"))


def stub_members(node):
    """Public methods, properties and annotated attributes of a stub class."""
    names = set()
    for item in node.body:
        if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
            names.add(item.name)
        elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
            names.add(item.target.id)
        elif isinstance(item, ast.Assign):
            names.update(t.id for t in item.targets if isinstance(t, ast.Name))
    return public(names)


def stubbed_top_level():
    """Classes and functions the stubs declare (aliases such as ArrayLike are not module names)."""
    return {node.name: node for node in stub_tree().body if isinstance(node, (ast.ClassDef, ast.FunctionDef))}


def module_top_level():
    return {name: getattr(_sinew, name) for name in public(dir(_sinew))
            if inspect.isclass(getattr(_sinew, name)) or callable(getattr(_sinew, name))}


def test_every_module_name_has_a_stub_and_every_stub_a_name():
    stubbed = set(stubbed_top_level())
    actual = set(module_top_level())
    assert actual - stubbed == set(), "names without a stub in _sinew.pyi"
    assert stubbed - actual == set(), "stubs of names the module does not have"


def test_classes_have_the_stubbed_members():
    stubs = stubbed_top_level()
    for name, obj in module_top_level().items():
        if not inspect.isclass(obj) or issubclass(obj, BaseException):
            continue
        node = stubs[name]
        actual = public(vars(obj))
        if hasattr(obj, "__members__"):
            actual -= set(getattr(obj, "__members__", {}))  # enum values are stubbed as attributes
            actual -= {"name", "value"}
        missing = actual - stub_members(node)
        assert missing == set(), f"{name}: members without a stub"


def test_everything_public_has_a_docstring():
    undocumented = []
    for name, obj in module_top_level().items():
        if not (obj.__doc__ or "").strip():
            undocumented.append(name)
        if inspect.isclass(obj):
            is_enum = hasattr(obj, "__members__")  # pybind11's enums add their own name/value
            for member, value in vars(obj).items():
                if member.startswith("_") or not (callable(value) or isinstance(value, property)):
                    continue
                if is_enum and member in ("name", "value"):
                    continue
                if not (getattr(value, "__doc__", "") or "").strip():
                    undocumented.append(f"{name}.{member}")
    assert undocumented == []


def test_the_package_reexports_the_module():
    for name in module_top_level():
        assert getattr(sinew, name) is getattr(_sinew, name)
