"""Rules of the codebase that a linter does not check, read from the source with ``ast``.

* No private name crosses a module boundary: ``from thermovib.x import _name`` is refused.
* No function-local import of thermovib (it would only hide the dependency graph that the import
  contracts of pyproject.toml check); function-local imports are kept for heavy optional
  packages only (matplotlib, the sweep extras), so that ``import thermovib`` stays light.
* Every public module, class and function has a docstring.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "src" / "thermovib"
MODULES = sorted(PACKAGE.rglob("*.py"))
LAZY_PACKAGES = ("matplotlib", "pyarrow", "pandas", "dask", "distributed", "tqdm", "importlib.metadata", "pyvips")
"""External packages a function may import when it first needs them (optional or slow to import;
pyvips only in the renderer process: libvips must stay out of a process that forks)."""


def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def _name(path: Path) -> str:
    return ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts)


@pytest.mark.parametrize("path", MODULES, ids=_name)
def test_no_private_name_is_imported_from_another_module(path):
    for node in ast.walk(_tree(path)):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("thermovib"):
            private = [alias.name for alias in node.names if alias.name.startswith("_")]
            assert not private, f"{_name(path)} imports {private} from {node.module}"


@pytest.mark.parametrize("path", MODULES, ids=_name)
def test_function_local_imports_are_only_lazy_external_packages(path):
    for function in ast.walk(_tree(path)):
        if not isinstance(function, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        for node in ast.walk(function):
            if isinstance(node, ast.Import):
                modules = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                modules = [node.module or ""]
            else:
                continue
            for module in modules:
                assert module.startswith(LAZY_PACKAGES), f"{_name(path)}.{function.name} imports {module} inside"


@pytest.mark.parametrize("path", MODULES, ids=_name)
def test_public_modules_classes_and_functions_have_docstrings(path):
    tree = _tree(path)
    assert ast.get_docstring(tree), f"{_name(path)} has no module docstring"
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and not node.name.startswith("_"):
            assert ast.get_docstring(node), f"{_name(path)}.{node.name} has no docstring"
