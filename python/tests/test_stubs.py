"""The type stubs cover the public API: every name in __all__ is declared in the .pyi next to
the module, and every stubbed class exists at run time."""

import ast
from pathlib import Path

import pytest

import cfree
import cfree.kino
import cfree.mbm

PKG = Path(cfree.__file__).resolve().parent


def declared(pyi: Path) -> set[str]:
    names = set()
    for node in ast.parse(pyi.read_text()).body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return names


@pytest.mark.parametrize("module,stub", [(cfree, "__init__.pyi"), (cfree.kino, "kino.pyi"), (cfree.mbm, "mbm.pyi")])
def test_every_public_name_has_a_stub(module, stub):
    names = declared(PKG / stub)
    missing = [n for n in module.__all__ if n not in names]
    assert not missing, f"{stub} lacks {missing}"
    classes = [n.name for n in ast.parse((PKG / stub).read_text()).body if isinstance(n, ast.ClassDef)]
    for n in classes:
        if not n.startswith("_") and n != "SimulatorProtocol":
            assert hasattr(module, n), f"{stub} declares class {n}, which the module lacks"


@pytest.mark.parametrize("module,stub", [(cfree, "__init__.pyi"), (cfree.kino, "kino.pyi"), (cfree.mbm, "mbm.pyi")])
def test_every_stubbed_method_exists(module, stub):
    # Methods and properties a stubbed class declares, its stubbed bases' included (Linear,
    # KDTree and GNAT inherit _NearestNeighbors's, their base class at run time too).
    classes = {n.name: n for n in ast.parse((PKG / stub).read_text()).body if isinstance(n, ast.ClassDef)}

    def members(name):
        node = classes[name]
        out = {f.name for f in node.body if isinstance(f, ast.FunctionDef)}
        for b in node.bases:
            if isinstance(b, ast.Name) and b.id in classes and b.id != "SimulatorProtocol":
                out |= members(b.id)
        return out

    for name, node in classes.items():
        if name.startswith("_") or name == "SimulatorProtocol":
            continue
        cls = getattr(module, name)
        for b in node.bases:
            if isinstance(b, ast.Name) and b.id in classes and b.id != "SimulatorProtocol":
                assert b.id in [c.__name__ for c in cls.__mro__], f"{name} does not derive from {b.id}"
        missing = sorted(m for m in members(name) if not hasattr(cls, m))
        assert not missing, f"{stub}: {name} lacks {missing}"
