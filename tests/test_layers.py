"""The package's layers import in one direction only:

physics (kernel, eos, viscosity, pairs, neighbours, layouts, particles,
boundaries) -> core (the right-hand side, backends, integrator, solver,
diagnostics, output, techniques, guards, checkpoint, interrupt, progress,
paraview) -> scenes -> study -> reproduce / cli; and
``analytic`` (the reference solutions) never imports
``sphref``. Each module's imports (also those inside functions) are read with
``ast``, relative imports resolved, and checked against the layer table.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "sphref"

#: top layers a module may not import, by its own layer
_ABOVE_PHYSICS = (
    "sphref.equations",
    "sphref.backends",
    "sphref.integrator",
    "sphref.solver",
    "sphref.diagnostics",
    "sphref.output",
    "sphref.techniques",
    "sphref.density_reinit",
    "sphref.guards",
    "sphref.checkpoint",
    "sphref.interrupt",
    "sphref.progress",
    "sphref.paraview",
)

#: the building blocks a student reads first: the equations' ingredients
PHYSICS = (
    "sphref",
    "sphref._checks",
    "sphref.kernel",
    "sphref.eos",
    "sphref.viscosity",
    "sphref.pairs",
    "sphref.neighbours",
    "sphref.layouts",
    "sphref.particles",
    "sphref.boundaries",
)

FORBIDDEN = {
    "physics": _ABOVE_PHYSICS + ("sphref.scenes", "sphref.study", "sphref.reproduce", "sphref.cli"),
    "core": ("sphref.scenes", "sphref.study", "sphref.reproduce", "sphref.cli"),
    "scenes": ("sphref.study", "sphref.reproduce", "sphref.cli"),
    "study": ("sphref.reproduce", "sphref.cli"),
    "top": (),
}


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _layer(module: str) -> str:
    parts = module.split(".")
    if len(parts) >= 2 and parts[1] in ("scenes", "study"):
        return parts[1]
    if module in ("sphref.reproduce", "sphref.cli"):
        return "top"
    return "physics" if module in PHYSICS else "core"


def imports(path: Path) -> set[str]:
    """Absolute names of every module ``path`` imports (``from X import y``
    counts as ``X`` and ``X.y``, since ``y`` may be a submodule)."""
    module = _module_name(path)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            found.add(target)
            found.update(f"{target}.{alias.name}" for alias in node.names)
    return found


def _violations(path: Path, forbidden: tuple[str, ...]) -> list[str]:
    return sorted(
        name for name in imports(path) if any(name == f or name.startswith(f + ".") for f in forbidden)
    )


SPHREF_MODULES = sorted(PACKAGE.rglob("*.py"))


@pytest.mark.parametrize("path", SPHREF_MODULES, ids=lambda p: _module_name(p))
def test_sphref_module_imports_only_lower_layers(path: Path) -> None:
    layer = _layer(_module_name(path))
    assert _violations(path, FORBIDDEN[layer]) == [], f"{_module_name(path)} ({layer} layer)"


@pytest.mark.parametrize("path", sorted((ROOT / "analytic").rglob("*.py")), ids=lambda p: _module_name(p))
def test_analytic_never_imports_sphref(path: Path) -> None:
    assert _violations(path, ("sphref",)) == []


def test_the_layer_table_covers_the_package() -> None:
    layers = {_layer(_module_name(path)) for path in SPHREF_MODULES}
    assert layers == {"physics", "core", "scenes", "study", "top"}
    # the checker sees relative imports: the study's scene imports resolve to sphref.scenes
    assert any(name.startswith("sphref.scenes") for name in imports(PACKAGE / "study" / "runs.py"))
    # and a violation would be caught (a scene importing the study)
    assert _violations(PACKAGE / "study" / "runs.py", ("sphref.scenes",))
