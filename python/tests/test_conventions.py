"""Python conventions: a docstring on every function, class, method and property; the
type stubs (`clamp.pyi`) name exactly what the module holds; the package ships its stubs
and the `py.typed` marker, so type checkers read them."""

import ast
import inspect
from pathlib import Path

import clamp

STUBS = Path(__file__).resolve().parents[1] / "clamp.pyi"


def _public(names):
    return {n for n in names if not n.startswith("_")}


def _stub_tree():
    tree = ast.parse(STUBS.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            top.add(node.target.id)
        elif isinstance(node, ast.Assign):
            top.update(t.id for t in node.targets if isinstance(t, ast.Name))
        if isinstance(node, ast.ClassDef):
            members[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
    return top, members


def _classes():
    return {n: v for n, v in vars(clamp).items() if inspect.isclass(v) and not n.startswith("_")}


def test_every_public_thing_has_a_docstring():
    missing = []
    for name in _public(dir(clamp)):
        obj = getattr(clamp, name)
        if callable(obj) and not (obj.__doc__ or "").strip():
            missing.append(name)
    for cname, cls in _classes().items():
        if issubclass(cls, Exception):
            continue
        for name, member in vars(cls).items():
            if name.startswith("_") and name != "__init__":
                continue
            if not (getattr(member, "__doc__", None) or "").strip():
                missing.append(f"{cname}.{name}")
    assert not missing, f"no docstring: {missing}"


def test_stubs_name_what_the_module_holds():
    top, members = _stub_tree()
    aliases = {"ArrayLike", "PathLike", "Plugin", "Demo", "SceneLike"}
    assert _public(dir(clamp)) - {"clamp"} == _public(top) - aliases
    for cname, cls in _classes().items():
        if issubclass(cls, Exception):
            continue
        runtime = _public(vars(cls))
        stubbed = _public(members.get(cname, set()))
        assert runtime == stubbed, (cname, runtime ^ stubbed)


def test_package_ships_stubs_and_marker():
    package = Path(clamp.__file__).parent
    assert (package / "py.typed").is_file(), sorted(p.name for p in package.iterdir())
    stub = package / "__init__.pyi"
    assert stub.is_file() and stub.read_text() == STUBS.read_text()
