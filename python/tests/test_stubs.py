"""The type stubs name exactly what the extension exports, method for method."""

import ast
import pathlib

import silrrt._silrrt as ext

STUB = pathlib.Path(__file__).resolve().parents[1] / "silrrt" / "_silrrt.pyi"


def stubbed():
    tree = ast.parse(STUB.read_text())
    names, members = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        if isinstance(node, ast.ClassDef):
            members[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
    return names, members


def test_the_stubs_cover_the_extension():
    names, members = stubbed()
    exported = {n for n in dir(ext) if not n.startswith("_")}
    assert exported == names, (exported ^ names)
    for cls, methods in members.items():
        public = {m for m in dir(getattr(ext, cls)) if not m.startswith("_")}
        if issubclass(getattr(ext, cls), Exception):
            continue
        assert public == {m for m in methods if not m.startswith("_")}, (cls, public ^ methods)
