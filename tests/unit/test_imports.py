"""Imports of ``turnout_wear`` modules sit at module level, outside the command line.

An import inside a function hides a dependency from the reader and from the import-time checks (a
missing or broken module fails at the first call, not when the module is imported). Every module of the
package is parsed with :mod:`ast` (not imported) and every ``import`` / ``from ... import`` of a
``turnout_wear`` module inside a function body is listed; each must be in :data:`ALLOWED` with its reason.

The command modules (``turnout_wear.cli``) are not checked: they import their stage inside the commands
so that ``turnout-wear --help`` does not pay the stages' import time (numba, scipy, matplotlib, xarray);
each says so in a comment.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import turnout_wear

PKG = Path(turnout_wear.__file__).resolve().parent

#: Function-level imports that stay, as ``(importing module, imported module)`` with the reason.
ALLOWED: dict[tuple[str, str], str] = {
    ("turnout_wear.simulation.report", "turnout_wear.simulation.study"): (
        "import cycle: study -> api -> report (study runs scenarios with api.run_scenario, which writes "
        "the report; report needs only study.PAPER_VALUES)"),
}


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PKG.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _target(module: str, is_package: bool, node: ast.Import | ast.ImportFrom) -> list[str]:
    """The ``turnout_wear`` modules an import statement names (the ``from`` module of a ``from`` import)."""
    if isinstance(node, ast.Import):
        names = [a.name for a in node.names]
    elif node.level:  # relative: resolve against the importing module's package
        base = module.split(".") if is_package else module.split(".")[:-1]
        base = base[: len(base) - (node.level - 1)]
        names = [".".join(base + ([node.module] if node.module else []))]
    else:
        names = [node.module or ""]
    return [n for n in names if n == "turnout_wear" or n.startswith("turnout_wear.")]


def function_imports(path: Path, source: str | None = None) -> list[tuple[str, int]]:
    """``(imported turnout_wear module, line)`` of every import inside a function body of ``path`` (or of
    ``source``, read as if it were the text of ``path``)."""
    module = _module_name(path)
    tree = ast.parse(path.read_text() if source is None else source, filename=str(path))
    found = set()
    for fn in ast.walk(tree):
        if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for node in ast.walk(fn):
                if isinstance(node, (ast.Import, ast.ImportFrom)):
                    found |= {(t, node.lineno) for t in _target(module, path.name == "__init__.py", node)}
    return sorted(found, key=lambda tl: (tl[1], tl[0]))


def _checked_modules() -> list[Path]:
    return [p for p in sorted(PKG.rglob("*.py"))
            if not _module_name(p).startswith(("turnout_wear.cli", "turnout_wear.__main__"))]


def test_no_function_level_imports_of_the_package_outside_the_cli():
    found = []
    for path in _checked_modules():
        module = _module_name(path)
        found += [f"{path.relative_to(PKG.parent)}:{line}: {module} imports {target} inside a function"
                  for target, line in function_imports(path) if (module, target) not in ALLOWED]
    assert not found, ("move these imports to module level, or add them to ALLOWED in "
                       "tests/unit/test_imports.py with the reason (an import cycle, an optional extra):\n"
                       + "\n".join(found))


def test_the_allow_list_is_used():
    """Every allowed import still exists (a stale entry would hide a future one)."""
    used = {(_module_name(p), t) for p in _checked_modules() for t, _ in function_imports(p)}
    assert not set(ALLOWED) - used, f"stale ALLOWED entries: {sorted(set(ALLOWED) - used)}"


@pytest.mark.parametrize("source, expected", [
    ("import turnout_wear.errors\n\ndef f():\n    pass", []),
    ("def f():\n    from turnout_wear.wear import base", [("turnout_wear.wear", 2)]),
    ("class A:\n    def m(self):\n        import turnout_wear.profiles", [("turnout_wear.profiles", 3)]),
    ("def f():\n    def g():\n        from ..profiles import Profile", [("turnout_wear.profiles", 3)]),
    ("def f():\n    if x:\n        from . import base", [("turnout_wear.wear", 3)]),
    ("def f():\n    import numpy as np\n    from pathlib import Path", []),
    ("try:\n    from turnout_wear import tables\nexcept ImportError:\n    pass", []),
])
def test_function_level_imports_are_found(source, expected):
    """Methods, nested functions and relative imports are seen; module-level ones and other packages'
    are not (a source read as a module of the wear stage)."""
    assert function_imports(PKG / "wear" / "_imports_probe.py", source) == expected
