"""The package's layering (DESIGN.md): a module imports only modules of its own step or below, and
no imports go round in a circle, between modules or between packages; the toolkit knows nothing of
the dissertation: only ``aseismic.dissertation`` (and the CLI's list of names) names a chapter, a
seed table, a figure, a section or a printed seed value."""

import ast
import re
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[1] / "src" / "aseismic"

# From the bottom up; ``aseismic`` itself is the package root (its version).
LAYERS = [
    ["aseismic"],
    ["errors"],
    ["units", "signals", "measured", "_validate", "_blas", "_kernels", "provenance", "atomic", "linear_systems",
     "results", "presets"],
    ["io", "excitation", "structures", "devices"],
    ["actuators", "semiactive"],
    ["measure"],
    ["identify", "design"],
    ["digital"],
    ["simulation"],
    ["lab"],
    ["dissertation", "report"],
    ["workflows"],
    ["cli"],
]
STEP = {name: step for step, names in enumerate(LAYERS) for name in names}


def _module_name(path: Path) -> str:
    parts = path.relative_to(SOURCE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    """Every aseismic module ``path`` imports, at module level or inside a function."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names if alias.name.split(".")[0] == "aseismic"}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "aseismic":
            found.add(node.module)
            found |= {f"{node.module}.{alias.name}" for alias in node.names
                      if (SOURCE.parent / node.module.replace(".", "/") / alias.name).exists()
                      or (SOURCE.parent / f"{node.module.replace('.', '/')}/{alias.name}.py").exists()}
    return found


GRAPH = {_module_name(path): _imports(path) for path in sorted(SOURCE.rglob("*.py"))}


def _unit(module: str) -> str:
    """The layering unit of a module: its top-level package or module under aseismic."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else parts[0]


def test_every_unit_has_a_step():
    assert {_unit(module) for module in GRAPH} <= set(STEP)


@pytest.mark.parametrize("module", sorted(GRAPH))
def test_imports_go_down(module):
    upward = sorted(target for target in GRAPH[module] if STEP[_unit(target)] > STEP[_unit(module)])
    assert not upward, f"{module} imports a higher layer: {upward}"


def test_measure_knows_only_signals():
    forbidden = {"actuators", "devices", "structures", "excitation", "lab"}
    offending = {module: sorted(t for t in targets if _unit(t) in forbidden)
                 for module, targets in GRAPH.items() if _unit(module) == "measure"}
    assert not {m: t for m, t in offending.items() if t}


def test_the_laboratory_knows_no_dissertation():
    offending = {module: sorted(t for t in targets if _unit(t) == "dissertation")
                 for module, targets in GRAPH.items() if _unit(module) == "lab"}
    assert not {m: t for m, t in offending.items() if t}


def test_io_only_reads_and_writes():
    offending = {module: sorted(t for t in targets if _unit(t) == "measure")
                 for module, targets in GRAPH.items() if _unit(module) == "io"}
    assert not {m: t for m, t in offending.items() if t}


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One circle of ``graph`` (as a path that ends where it starts), or None."""
    state: dict[str, str] = {}
    stack: list[str] = []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for target in sorted(graph.get(node, ())):
            if state.get(target) == "open":
                return stack[stack.index(target):] + [target]
            if target not in state and (found := visit(target)):
                return found
        state[node] = "done"
        stack.pop()
        return None

    for node in sorted(graph):
        if node not in state and (found := visit(node)):
            return found
    return None


def _without_packages(graph):
    """Module → module edges, a package's ``__init__`` standing for what it re-exports only."""
    modules = set(graph)
    return {m: {t for t in targets if t in modules and t != m and not m.startswith(t + ".")}
            for m, targets in graph.items()}


def test_no_circle_between_modules():
    graph = _without_packages(GRAPH)
    # A package's __init__ imports its own modules; a module importing its package's __init__ is the
    # same circle seen from inside, so edges into one's own package are left out above.
    assert _cycle(graph) is None


def test_no_circle_between_packages():
    units: dict[str, set[str]] = {}
    for module, targets in GRAPH.items():
        units.setdefault(_unit(module), set()).update(_unit(t) for t in targets if _unit(t) != _unit(module))
    units.pop("aseismic", None)
    assert _cycle({u: {t for t in ts if t != "aseismic"} for u, ts in units.items()}) is None


# A chapter, a seed table, figure or section, the seed itself (``seed_…``, ``…_seed``, ``SEED_…``), or
# one of its rigs (``nceer…``, ``notre_dame…``): names that belong in ``aseismic.dissertation``.
NUMBERED = re.compile(r"chapter_\d|table_\d|figure_\d|section_\d|(^|_)seed(_|$)|nceer|notre_dame", re.IGNORECASE)
DISSERTATION = ("aseismic.dissertation", "aseismic.cli")


def _bound(target: ast.expr) -> set[str]:
    if isinstance(target, ast.Name):
        return {target.id}
    if isinstance(target, (ast.Tuple, ast.List)):
        return set().union(*(_bound(element) for element in target.elts))
    return set()


def _public_names(path: Path) -> set[str]:
    """The names a module binds at its top level (definitions, assignments, imports), less the private."""
    names = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Assign):
            names |= set().union(*(_bound(target) for target in node.targets))
        elif isinstance(node, ast.AnnAssign):
            names |= _bound(node.target)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names |= {(alias.asname or alias.name).split(".")[0] for alias in node.names}
    return {name for name in names if not name.startswith("_")}


TOOLKIT = {_module_name(path): _public_names(path) for path in sorted(SOURCE.rglob("*.py"))
           if not _module_name(path).startswith(DISSERTATION)}


def test_no_toolkit_module_is_named_for_the_dissertation():
    assert not sorted(module for module in TOOLKIT if NUMBERED.search(module))


def test_no_toolkit_name_is_named_for_the_dissertation():
    offending = {module: sorted(n for n in names if NUMBERED.search(n)) for module, names in TOOLKIT.items()}
    assert not {m: n for m, n in offending.items() if n}


def test_the_pattern_catches_what_it_names():
    caught = ("chapter_5", "table_9_1", "figure_7_3", "section_7_4_tests", "seed_latency", "SEED_TOTAL_DELAY_S",
              "has_seed", "nceer_tendon", "notre_dame_bracing")
    assert all(NUMBERED.search(name) for name in caught)
    assert not any(NUMBERED.search(name) for name in ("seeded", "PresetRegistry", "table", "DspBoard"))


def _public_classes(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return {node.name for node in tree.body if isinstance(node, ast.ClassDef) and not node.name.startswith("_")}


def test_no_two_public_classes_of_the_toolkit_share_a_name():
    defined: dict[str, list[str]] = {}
    for path in sorted(SOURCE.rglob("*.py")):
        if not _module_name(path).startswith(DISSERTATION):
            for name in _public_classes(path):
                defined.setdefault(name, []).append(_module_name(path))
    assert {name: modules for name, modules in defined.items() if len(modules) > 1} == {}
