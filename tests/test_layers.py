"""The layers of docs/design.md §1 where import-linter cannot look (.importlinter holds the rest).

Read from the source with ``ast``: no module of the package imports the root package
``auvtrack`` (its public face, which imports nearly everything), and an import placed inside a
function is only for a heavy or optional third-party module, with its reason in a
``# deferred: ...`` comment. Of auvtrack's own modules only the two faces nothing imports,
``auvtrack/__init__.py`` and ``cli.py``, may defer one (to keep ``import auvtrack`` and
``auvtrack --help`` light): anywhere else a deferred import of the package hides a cycle or an
upward edge from the layer contracts.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = "auvtrack"

HEAVY = frozenset(
    {
        "click",
        "dask",
        "distributed",
        "gymnasium",
        "matplotlib",
        "optuna",
        "pandas",
        "pyarrow",
        "pydantic",
        "rich",
        "scipy",
        "stable_baselines3",
        "typer",
    }
)
"""Third-party modules an import inside a function may defer: optional, or slow to import."""

FACES = frozenset({"auvtrack/__init__.py", "auvtrack/cli.py", "auvtrack/envs/__init__.py"})
"""The only modules that may defer one of the package's own: the two faces nothing imports,
and the face of ``envs``, whose ``TrackingEnv`` needs Gymnasium (an optional extra)."""

REASON = "# deferred:"

NOT_AT_IMPORT = (
    "matplotlib",
    "pydantic",
    "optuna",
    "pyarrow",
    "pandas",
    "gymnasium",
    "distributed",
)
"""Heavy modules that ``import auvtrack`` must not load (the config edge, figures, the apps)."""

KNOWN_FOREIGN = {
    # files of other engineers of this session, still to be fixed by them: the lead deletes a
    # line after merging its owner's branch (a line whose file no longer breaks a rule fails)
}


def _is_type_checking(node: ast.AST) -> bool:
    return isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)


def _imports(tree: ast.Module):
    """(import node, inside a function) for every import outside ``if TYPE_CHECKING:``."""
    out = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if _is_type_checking(child):
                continue
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                out.append((child, in_function))
            visit(child, in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)))

    visit(tree, False)
    return out


def _targets(node: ast.Import | ast.ImportFrom, module: str, is_package: bool, src: Path):
    """(absolute name imported, the name bound) per name of a statement: ``from X import a``
    imports X.a when that is a module, else X."""
    if isinstance(node, ast.Import):
        return [(a.name, a.name) for a in node.names]
    if node.level:
        here = module.split(".") if is_package else module.split(".")[:-1]
        parts = here[: len(here) - (node.level - 1)] + ([node.module] if node.module else [])
    else:
        parts = (node.module or "").split(".")
    out = []
    for alias in node.names:
        sub = src.joinpath(*parts, alias.name)
        is_module = sub.with_suffix(".py").exists() or (sub / "__init__.py").exists()
        out.append((".".join(parts + [alias.name]) if is_module else ".".join(parts), alias.name))
    return out


def check_file(path: Path, src: Path) -> list[str]:
    """The rules of this module that ``path`` (a file under ``src``) breaks, one line each."""
    rel = path.relative_to(src).as_posix()
    parts = list(path.relative_to(src).with_suffix("").parts)
    is_package = parts[-1] == "__init__"
    module = ".".join(parts[:-1] if is_package else parts)
    text = path.read_text(encoding="utf-8")
    lines = text.splitlines()
    problems = []
    for node, in_function in _imports(ast.parse(text, filename=rel)):
        where = f"{rel}:{node.lineno}"
        for target, name in _targets(node, module, is_package, src):
            own = target == PACKAGE or target.startswith(PACKAGE + ".")
            if module != PACKAGE and target == PACKAGE:
                problems.append(
                    f"{where}: imports the root package; import the module itself"
                    if isinstance(node, ast.Import)
                    else f"{where}: takes {name} from the root package; import it from the "
                    f"module that defines it"
                )
            if not in_function:
                continue
            # the comment on the statement's own lines or on the line just above
            said = lines[max(node.lineno - 2, 0) : node.end_lineno]
            reason = any(REASON in line for line in said)
            if own and rel not in FACES:
                problems.append(
                    f"{where}: imports {target} inside a function: at module level, or move "
                    f"the code that needs it to a layer that may import it"
                )
            elif not own and target.split(".")[0] not in HEAVY:
                problems.append(
                    f"{where}: imports {target} inside a function; it is neither heavy nor "
                    f"optional: at module level"
                )
            elif not reason:
                problems.append(
                    f"{where}: imports {target} inside a function without a "
                    f"'{REASON} <reason>' comment"
                )
    return problems


def check_tree(src: Path) -> dict[str, list[str]]:
    """Every file under ``src/auvtrack`` that breaks a rule, with its problems."""
    out = {}
    for path in sorted((src / PACKAGE).rglob("*.py")):
        found = check_file(path, src)
        if found:
            out[path.relative_to(src).as_posix()] = found
    return out


def test_src_keeps_the_rules():
    found = check_tree(SRC)
    ours = [p for rel, problems in found.items() if rel not in KNOWN_FOREIGN for p in problems]
    assert ours == [], "\n".join(ours)


def test_known_foreign_files_are_not_stale():
    found = check_tree(SRC)
    stale = [f"{rel} ({owner})" for rel, owner in KNOWN_FOREIGN.items() if rel not in found]
    assert stale == [], "keeps every rule now: delete from KNOWN_FOREIGN: " + ", ".join(stale)


def _tree(tmp_path: Path, name: str, code: str) -> Path:
    """A package auvtrack with submodules sim and config and ``name`` holding ``code``."""
    pkg = tmp_path / PACKAGE
    (pkg / "config").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sim.py").write_text("")
    (pkg / "config" / "__init__.py").write_text("")
    path = pkg / name
    path.write_text(code)
    return path


BAD = {
    "package import in a function": (
        "lower.py",
        "def f():\n    from .config import x\n    return x\n",
        "imports auvtrack.config inside a function",
    ),
    "a reason does not excuse a package import": (
        "lower.py",
        "def f():\n    from .config import x  # deferred: a cycle\n    return x\n",
        "imports auvtrack.config inside a function",
    ),
    "absolute package import in a method": (
        "config/part.py",
        "class A:\n    def f(self):\n        import auvtrack.sim\n",
        "imports auvtrack.sim inside a function",
    ),
    "standard library in a function": (
        "lower.py",
        "def f():\n    import json\n    return json\n",
        "imports json inside a function; it is neither heavy nor optional",
    ),
    "heavy module without its reason": (
        "lower.py",
        "def f():\n    import scipy.linalg\n    return scipy\n",
        "imports scipy.linalg inside a function without a '# deferred: <reason>' comment",
    ),
    "the face without its reason": (
        "cli.py",
        "def f():\n    from .config import x\n    return x\n",
        "imports auvtrack.config inside a function without a '# deferred: <reason>' comment",
    ),
    "version from the root package": (
        "config/writer.py",
        "from .. import __version__\n",
        "takes __version__ from the root package",
    ),
    "the root package itself": (
        "lower.py",
        "import auvtrack\n",
        "imports the root package",
    ),
    "a name from the root package": (
        "lower.py",
        "from auvtrack import Scenario\n",
        "takes Scenario from the root package",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_a_bad_file_fails(tmp_path, case):
    name, code, expected = BAD[case]
    path = _tree(tmp_path, name, code)
    found = check_tree(tmp_path)
    rel = path.relative_to(tmp_path).as_posix()
    assert list(found) == [rel]
    assert len(found[rel]) == 1 and expected in found[rel][0], found[rel]
    assert found[rel][0].startswith(f"{rel}:")


GOOD = {
    "heavy module with its reason": (
        "lower.py",
        "def f():\n    import scipy.linalg  # deferred: slow to import\n    return scipy\n",
    ),
    "the reason on the line above": (
        "lower.py",
        "def f():\n    # deferred: optional\n    import pyarrow\n    return pyarrow\n",
    ),
    "a multi-line import with its reason": (
        "lower.py",
        "def f():\n    from rich.progress import (  # deferred: a bar\n        Progress,\n"
        "    )\n    return Progress\n",
    ),
    "the face defers with its reason": (
        "cli.py",
        "def f():\n    from .config import x  # deferred: pydantic\n    return x\n",
    ),
    "a submodule through the root package": ("lower.py", "from . import sim\n"),
    "package imports at module level": (
        "config/part.py",
        "from ..sim import run\nfrom . import other\nimport json\n",
    ),
    "type-checking imports": (
        "lower.py",
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from auvtrack import Scenario\n",
    ),
}


@pytest.mark.parametrize("case", sorted(GOOD))
def test_a_good_file_passes(tmp_path, case):
    name, code = GOOD[case]
    _tree(tmp_path, name, code)
    assert check_tree(tmp_path) == {}


def test_import_auvtrack_stays_light():
    code = "import sys, auvtrack; print(' '.join(sorted(sys.modules)))"
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded = {name.split(".")[0] for name in run.stdout.split()}
    assert "auvtrack" in loaded
    assert sorted(loaded.intersection(NOT_AT_IMPORT)) == []
    assert "auvtrack.config" not in run.stdout.split()
    assert "auvtrack.run_folder" not in run.stdout.split()
