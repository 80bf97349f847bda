"""The layout shows the data flow: small pieces, every package installed, one import root."""

import ast
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: the card's folders and the import names they install under
FOLDERS = {"cli": "robocheck.cli", "analyses": "robocheck.analyses", "reports": "robocheck.reports",
           "templates": "robocheck.templates", "examples": "robocheck.examples"}
MAX_FUNCTION_LINES = 80
MAX_CLASS_LINES = 250
#: printers dispatch on type through one method per class: their size is the table's
DISPATCH_TABLES = {"TypstPrinter", "NotationLatexPrinter"}


def _pyproject():
    return tomllib.loads((ROOT / "pyproject.toml").read_text())


def test_every_package_is_installed_under_the_one_root():
    tool = _pyproject()["tool"]["setuptools"]
    assert tool["package-dir"] == {name: folder for folder, name in FOLDERS.items()}
    found = set()
    for folder, name in FOLDERS.items():
        for init in (ROOT / folder).rglob("__init__.py"):
            rel = init.parent.relative_to(ROOT / folder).parts
            found.add(".".join((name, *rel)))
    assert found == set(tool["packages"]), "pyproject's packages list and the folders differ"


def _sources():
    for folder in ("cli", "analyses", "reports"):
        yield from sorted((ROOT / folder).rglob("*.py"))


def _oversized(path: Path):
    tree = ast.parse(path.read_text())
    out = []
    for node in ast.walk(tree):
        if not isinstance(node, (ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        size = node.end_lineno - node.lineno + 1
        if isinstance(node, ast.ClassDef) and node.name not in DISPATCH_TABLES and size > MAX_CLASS_LINES:
            out.append(f"class {node.name} ({size} lines)")
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and size > MAX_FUNCTION_LINES:
            out.append(f"function {node.name} ({size} lines)")
    return out


@pytest.mark.parametrize("path", list(_sources()), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_oversized_class_or_function(path):
    assert _oversized(path) == []


def test_the_size_rule_can_fail(tmp_path):
    body = "\n".join(f"    x{i} = {i}" for i in range(MAX_FUNCTION_LINES + 1))
    f = tmp_path / "big.py"
    f.write_text(f"def big():\n{body}\n")
    assert _oversized(f) == [f"function big ({MAX_FUNCTION_LINES + 2} lines)"]


def test_analyses_import_no_presentation_library():
    # the data flows one way: analyses never import click or jinja2 (nor the reports)
    bad = []
    for path in sorted((ROOT / "analyses").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            for n in names:
                if n.split(".")[0] in ("click", "jinja2") or n.startswith(("robocheck.reports", "robocheck.cli")):
                    bad.append(f"{path.relative_to(ROOT)} imports {n}")
    assert bad == []
