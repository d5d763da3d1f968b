"""The type stubs cover the public API: every name in __all__ is declared in the .pyi next to
the module, and every stubbed class exists at run time."""

import ast
from pathlib import Path

import pytest

import cfree
import cfree.kino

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


@pytest.mark.parametrize("module,stub", [(cfree, "__init__.pyi"), (cfree.kino, "kino.pyi")])
def test_every_public_name_has_a_stub(module, stub):
    names = declared(PKG / stub)
    missing = [n for n in module.__all__ if n not in names]
    assert not missing, f"{stub} lacks {missing}"
    classes = [n.name for n in ast.parse((PKG / stub).read_text()).body if isinstance(n, ast.ClassDef)]
    for n in classes:
        if not n.startswith("_") and n != "SimulatorProtocol":
            assert hasattr(module, n), f"{stub} declares class {n}, which the module lacks"
