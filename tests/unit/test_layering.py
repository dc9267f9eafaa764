"""House rules checked on the AST of every module: the layer table, pybullet only in sim/, cv2
only in render/, no unseeded or global random state, no cycle workarounds, and library code
returns data: only the command line (lfbullet.cli; scripts/ are outside the package) prints.

:func:`violations` reads every ``*.py`` under a package root without importing it, resolves every
import — plain, ``from``, relative, ``from lfbullet import sim`` (a submodule), and
``importlib.import_module`` / ``__import__`` calls — to the module it names, and checks it against
:data:`LAYERS` (docs/architecture.md, "Layers"). The tests at the bottom plant each known bypass in
a temporary copy of the package and show that it is caught.
"""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from lfbullet.core import layers

PACKAGE = Path(__file__).resolve().parents[2] / "lfbullet"

# The layer table lives in the package (docs/architecture.md shows it); entries are units.
LAYERS: dict[int, tuple[str, ...]] = {
    layer: tuple(name for name, _ in entries) for layer, entries in layers.LAYERS.items()
}
# Modules that must not import the pybullet engine (the recorder takes its types from the engine
# interface, so metrics and results load without pybullet).
ENGINE_FREE = (
    "lfbullet.simulation.recorder",
    "lfbullet.metrics.mission",
    "lfbullet.results.document",
)
ON_BOARD = (
    "lfbullet.agents",
    "lfbullet.control",
    "lfbullet.estimation",
    "lfbullet.perception",
    "lfbullet.planning",
)
ONLY_IN = {"pybullet": "lfbullet.sim", "pybullet_data": "lfbullet.sim", "cv2": "lfbullet.render"}
# The one unit that may print (or hand ``print`` on as a callback); studies return their text.
PRINTS_IN = "lfbullet.cli"
# Modules that may write to the standard streams: the command line, and progress lines (stderr).
WRITES_STREAMS = ("lfbullet.cli", "lfbullet.system.progress")
MAX_ROOT_MODULES = 6
# numpy.random names that hold no global state (a Generator must still be given a seed).
SEEDED_NP_RANDOM = {"Generator", "SeedSequence", "BitGenerator", "PCG64", "default_rng"}
# The one legacy numpy generator allowed, and never numpy's global state: pyswarms (the PSO bench's
# peer) draws through ``np.random``, so the bench hands its modules a seeded local RandomState
# (lfbullet/bench/pso.py).
LEGACY_NP_RANDOM_IN = {"lfbullet.bench.pso": {"RandomState"}}


@dataclass(frozen=True)
class Import:
    module: str  # the importing module, e.g. lfbullet.control.wheels
    target: str  # the module it names, e.g. lfbullet.core.robot_model or pybullet
    line: int


def unit(module: str) -> str:
    """The layer-table entry a module belongs to (its longest matching prefix)."""
    entries = [e for layer in LAYERS.values() for e in layer]
    matches = [
        e for e in entries if module == e or (e != "lfbullet" and module.startswith(e + "."))
    ]
    return max(matches, key=len) if matches else ""


def layer_of(module: str) -> int | None:
    entry = unit(module)
    return next((n for n, entries in LAYERS.items() if entry in entries), None)


def _module_name(root: Path, path: Path) -> tuple[str, bool]:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    is_package = parts[-1] == "__init__"
    if is_package:
        parts.pop()
    return ".".join(parts), is_package


def _is_module(root: Path, dotted: str) -> bool:
    rel = Path(*dotted.split(".")[1:]) if "." in dotted else Path()
    base = root / rel
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def _aliases(tree: ast.AST, module: str) -> set[str]:
    """The local names under which ``tree`` imports ``module`` (``import a.b as x``: x)."""
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name == module:
                    found.add(a.asname or a.name.split(".")[0])
                elif a.name.startswith(module + ".") and a.asname is None:
                    found.add(module.split(".")[0])
    return found


def _parsed(root: Path):  # noqa: ANN202 - yields (path, module, is_package, tree)
    for path in sorted(root.rglob("*.py")):
        module, is_package = _module_name(root, path)
        yield path, module, is_package, ast.parse(path.read_text(encoding="utf-8"), str(path))


def _is_sys_modules(node: ast.AST, sys_names: set[str]) -> bool:
    return (
        isinstance(node, ast.Attribute)
        and node.attr == "modules"
        and isinstance(node.value, ast.Name)
        and node.value.id in sys_names
    )


def imports(root: Path) -> tuple[list[Import], list[str]]:
    """Every import in the package at ``root`` (resolved), and the problems found on the way:
    imports the table cannot see (a computed or handed-on ``import_module``, ``exec``/``eval``,
    ``sys.modules``) and TYPE_CHECKING blocks."""
    found: list[Import] = []
    problems: list[str] = []
    for _path, module, is_package, tree in _parsed(root):
        package = module if is_package else module.rpartition(".")[0]
        dynamic = {"__import__", "import_module"} | {
            a.asname or a.name
            for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) and node.module == "importlib"
            for a in node.names
        }
        sys_names = _aliases(tree, "sys")
        called = set()
        for node in ast.walk(tree):
            where = f"{module}:{getattr(node, 'lineno', 0)}"
            if isinstance(node, ast.Import):
                found += [Import(module, a.name, node.lineno) for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    anchor = package.split(".")
                    anchor = anchor[: len(anchor) - (node.level - 1)]
                    base = ".".join(anchor + ([base] if base else []))
                if base == "sys" and any(a.name == "modules" for a in node.names):
                    problems.append(f"{where}: sys.modules (an import the table cannot see)")
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    is_sub = base.startswith("lfbullet") and _is_module(root, sub)
                    found.append(Import(module, sub if is_sub else base, node.lineno))
            elif isinstance(node, ast.Call) and _is_dynamic_import(node.func, dynamic):
                called.add(id(node.func))
                arg = node.args[0] if node.args else None
                if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                    found.append(Import(module, arg.value, node.lineno))
                else:
                    problems.append(f"{where}: dynamic import of a computed name")
            elif isinstance(node, ast.Call) and _hidden_import(node):
                problems.append(f"{where}: {_hidden_import(node)} (an import the table cannot see)")
            elif isinstance(node, ast.Name) and node.id == "TYPE_CHECKING":
                problems.append(f"{where}: TYPE_CHECKING import (a cycle workaround)")
            elif _is_sys_modules(node, sys_names):
                problems.append(f"{where}: sys.modules (an import the table cannot see)")
        for node in ast.walk(tree):
            handed_on = _is_dynamic_import(node, dynamic) and id(node) not in called
            if handed_on and not isinstance(getattr(node, "ctx", None), ast.Store):
                where = f"{module}:{getattr(node, 'lineno', 0)}"
                problems.append(f"{where}: import_module handed on (a dynamic import of a name)")
    return found, list(dict.fromkeys(problems))


def _is_dynamic_import(func: ast.AST, names: set[str]) -> bool:
    if isinstance(func, ast.Name):
        return func.id in names
    return isinstance(func, ast.Attribute) and func.attr in ("import_module", "__import__")


def _hidden_import(call: ast.Call) -> str:
    """What hides an import in ``call`` ("" if nothing): ``exec``/``eval``/``compile`` of source,
    or ``getattr(x, "import_module")``."""
    func = call.func
    if isinstance(func, ast.Name) and func.id in ("exec", "eval", "compile"):
        return f"{func.id} of source"
    if isinstance(func, ast.Name) and func.id == "getattr" and len(call.args) >= 2:
        name = call.args[1]
        if isinstance(name, ast.Constant) and name.value in ("import_module", "__import__"):
            return f"getattr(..., {name.value!r})"
    return ""


def _cycles(edges: set[tuple[str, str]]) -> list[str]:
    """Nodes that import each other (directly or round a loop)."""
    graph: dict[str, set[str]] = {}
    for a, b in edges:
        graph.setdefault(a, set()).add(b)
    reach: dict[str, set[str]] = {}
    for start in graph:
        seen, todo = set(), [start]
        while todo:
            for nxt in graph.get(todo.pop(), ()):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        reach[start] = seen
    return sorted(
        f"{a} <-> {b}" for a in reach for b in reach[a] if a < b and a in reach.get(b, ())
    )


def random_state(root: Path) -> list[str]:
    """Uses of the ``random`` module, of numpy's global random state (under any alias) and of
    unseeded generators (``default_rng()`` / ``default_rng(None)``) anywhere in the package."""
    bad = []
    for _path, module, _, tree in _parsed(root):
        numpy_names = _aliases(tree, "numpy") | {"np", "numpy"}
        np_random = _aliases(tree, "numpy.random") - numpy_names
        np_random |= {
            a.asname or a.name
            for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) and node.module == "numpy"
            for a in node.names
            if a.name == "random"
        }
        for node in ast.walk(tree):
            where = f"{module}:{getattr(node, 'lineno', 0)}"
            if isinstance(node, ast.Import | ast.ImportFrom):
                names = [node.module or ""] if isinstance(node, ast.ImportFrom) else []
                names += [a.name for a in node.names] if isinstance(node, ast.Import) else []
                if any(n == "random" or n.startswith("random.") for n in names):
                    bad.append(f"{where}: the random module")
                if isinstance(node, ast.ImportFrom) and node.module == "numpy.random":
                    bad += [
                        f"{where}: numpy.random.{a.name}"
                        for a in node.names
                        if a.name not in SEEDED_NP_RANDOM
                    ]
            elif isinstance(node, ast.Attribute) and _is_np_random(
                node.value, numpy_names, np_random
            ):
                allowed = SEEDED_NP_RANDOM | LEGACY_NP_RANDOM_IN.get(module, set())
                if node.attr not in allowed:
                    bad.append(f"{where}: global numpy.random.{node.attr}")
            elif isinstance(node, ast.Call) and _names_default_rng(node.func):
                seed = node.args[0] if node.args else None
                if seed is None or (isinstance(seed, ast.Constant) and seed.value is None):
                    bad.append(f"{where}: unseeded default_rng()")
    return bad


def prints(root: Path) -> list[str]:
    """Output from library code: ``print`` (called, handed on, or as ``builtins.print``) outside
    :data:`PRINTS_IN`, and writes to ``sys.stdout`` / ``sys.stderr`` outside
    :data:`WRITES_STREAMS`."""
    bad = []
    for _path, module, _, tree in _parsed(root):
        sys_names = _aliases(tree, "sys")
        builtins = _aliases(tree, "builtins")
        for node in ast.walk(tree):
            where = f"{module}:{getattr(node, 'lineno', 0)}"
            if unit(module) != PRINTS_IN and (
                (isinstance(node, ast.Name) and node.id == "print")
                or (
                    isinstance(node, ast.Attribute)
                    and node.attr == "print"
                    and isinstance(node.value, ast.Name)
                    and node.value.id in builtins
                )
                or (
                    isinstance(node, ast.ImportFrom)
                    and node.module == "builtins"
                    and any(a.name == "print" for a in node.names)
                )
            ):
                bad.append(f"{where}: print in library code (return the text)")
            if (
                module not in WRITES_STREAMS
                and isinstance(node, ast.Attribute)
                and node.attr in ("write", "writelines")
                and isinstance(node.value, ast.Attribute)
                and node.value.attr in ("stdout", "stderr", "__stdout__", "__stderr__")
                and isinstance(node.value.value, ast.Name)
                and node.value.value.id in sys_names
            ):
                bad.append(f"{where}: writes to sys.{node.value.attr} (return the text)")
    return bad


def _is_np_random(node: ast.expr, numpy_names: set[str], np_random: set[str]) -> bool:
    if isinstance(node, ast.Name):
        return node.id in np_random
    return (
        isinstance(node, ast.Attribute)
        and node.attr == "random"
        and isinstance(node.value, ast.Name)
        and node.value.id in numpy_names
    )


def _names_default_rng(func: ast.expr) -> bool:
    if isinstance(func, ast.Name):
        return func.id == "default_rng"
    return isinstance(func, ast.Attribute) and func.attr == "default_rng"


def violations(root: Path) -> list[str]:
    """Every breach of the house rules in the package at ``root`` (one line each)."""
    found, bad = imports(root)
    edges, module_edges = set(), set()
    for imp in found:
        where = f"{imp.module}:{imp.line}"
        top = imp.target.split(".")[0]
        if top in ONLY_IN and unit(imp.module) != ONLY_IN[top]:
            bad.append(f"{where}: imports {top} (only {ONLY_IN[top]} may)")
        if top != "lfbullet":
            continue
        own, theirs = layer_of(imp.module), layer_of(imp.target)
        if own is None:
            bad.append(f"{imp.module} is not in the layer table")
            continue
        if theirs is None:
            continue  # reported for the module itself
        if imp.module.startswith(ON_BOARD) and unit(imp.target) in (
            "lfbullet.sim",
            "lfbullet.simulation",
        ):
            bad.append(f"{where}: on-board code imports the simulator ({imp.target})")
        if imp.module in ENGINE_FREE and imp.target.startswith("lfbullet.sim.dynamic"):
            bad.append(f"{where}: imports the pybullet engine ({imp.target})")
        if theirs > own:
            bad.append(f"{where}: imports {imp.target} from a higher layer ({theirs} > {own})")
        if unit(imp.module) != unit(imp.target):
            edges.add((unit(imp.module), unit(imp.target)))
        elif imp.target != imp.module and not imp.module.startswith(imp.target + "."):
            module_edges.add((imp.module, imp.target))  # a package may use its own __init__
    bad += [f"import cycle between {c}" for c in _cycles(edges)]
    bad += [f"import cycle between modules {c}" for c in _cycles(module_edges)]
    return list(dict.fromkeys(bad + random_state(root) + prints(root)))


def test_the_package_keeps_the_house_rules():
    assert violations(PACKAGE) == []


def test_every_module_is_in_the_layer_table():
    modules = [_module_name(PACKAGE, p)[0] for p in PACKAGE.rglob("*.py")]
    assert [m for m in modules if layer_of(m) is None] == []


def test_the_tree_shows_the_layers():
    """Every folder under lfbullet/ is a unit of the table and every unit a folder (or one of the
    few root modules), and at most MAX_ROOT_MODULES modules sit directly under lfbullet/."""
    folders = {f"lfbullet.{d.name}" for d in PACKAGE.iterdir() if (d / "__init__.py").is_file()}
    roots = {f"lfbullet.{p.stem}" for p in PACKAGE.glob("*.py") if p.stem != "__init__"}
    table = set(layers.units()) - {"lfbullet"}
    assert folders | roots == table
    assert roots == set(layers.ROOT_MODULES)
    assert len(list(PACKAGE.glob("*.py"))) <= MAX_ROOT_MODULES


def test_architecture_doc_shows_the_layer_table():
    doc = (PACKAGE.parent / "docs" / "architecture.md").read_text(encoding="utf-8")
    assert layers.layer_table() in doc, "regenerate: python -m lfbullet.core.layers"


def test_no_two_modules_differ_only_by_a_plural_s():
    stems = {p.with_suffix("").relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*.py")}
    stems |= {d.relative_to(PACKAGE).as_posix() for d in PACKAGE.rglob("*") if d.is_dir()}
    names = {s.rsplit("/", 1)[-1] for s in stems}
    assert sorted(n for n in names if n.endswith("s") and n[:-1] in names) == []


def test_no_public_class_name_is_defined_twice():
    defined: dict[str, list[str]] = {}
    for _path, module, _, tree in _parsed(PACKAGE):
        for node in tree.body:
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                defined.setdefault(node.name, []).append(module)
    assert {name: where for name, where in defined.items() if len(where) > 1} == {}


def test_recorder_and_metrics_load_without_the_engine():
    """The recorder takes its truth and contact types from the engine interface, so metrics,
    results and their unit tests never load pybullet."""
    found, _ = imports(PACKAGE)
    recorder = {i.target for i in found if i.module == "lfbullet.simulation.recorder"}
    assert "lfbullet.sim.dynamic" not in recorder
    code = (
        "import sys, lfbullet.metrics.mission, lfbullet.simulation.recorder; "
        "print('pybullet' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_import_lfbullet_does_not_load_pybullet():
    code = "import sys, lfbullet; print('pybullet' in sys.modules, 'cv2' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False False"


def test_observation_holds_no_ground_truth():
    from dataclasses import fields

    from lfbullet.core.types import Observation

    names = {f.name for f in fields(Observation)}
    assert not names & {"pose", "truth", "xy", "yaw", "position", "velocity"}


# Each bypass: (file to edit, code appended to it, words the violation must contain, further
# (file, code) edits). The first five are the ones the old regex test let through.
BYPASSES = {
    "from-import of the simulator package": (
        "control/wheels.py",
        "from lfbullet import sim\n",
        "lfbullet.sim",
    ),
    "importlib pybullet": (
        "planning/route.py",
        "import importlib\n\n_pb = importlib.import_module('pybullet')\n",
        "pybullet",
    ),
    "a new cv2 importer": ("control/vision.py", "import cv2\n", "cv2"),
    "from random import random": (
        "estimation/odometry.py",
        "from random import random\n",
        "random",
    ),
    "unseeded default_rng": (
        "agents/go_to_goal.py",
        "_RNG = np.random.default_rng()\n",
        "unseeded",
    ),
    "relative import of the simulator": (
        "agents/braitenberg.py",
        "from ..sim import dynamic\n",
        "lfbullet.sim",
    ),
    "upward import from planning into world": (
        "planning/grid.py",
        "from lfbullet.world.spec import WorldSpec\n",
        "higher layer",
    ),
    "TYPE_CHECKING dodge": (
        "world/spec.py",
        "from typing import TYPE_CHECKING\n\n"
        "if TYPE_CHECKING:\n    from lfbullet.agents import base\n",
        "TYPE_CHECKING",
    ),
    "computed importlib name": (
        "world/load.py",
        "import importlib\n\n_M = importlib.import_module('lfbullet.' + 'agents')\n",
        "computed",
    ),
    "the recorder importing the engine": (
        "simulation/recorder.py",
        "from lfbullet.sim.dynamic import PhysicsEngine\n",
        "pybullet engine",
    ),
    "global numpy random": ("control/fuzzy.py", "_X = np.random.normal()\n", "numpy.random"),
    "a study that prints": ("studies/swarm.py", "def _show(text):\n    print(text)\n", "print"),
    "print handed on as a callback": (
        "studies/fuzzy.py",
        "def _sweep(report=print):\n    report('done')\n",
        "print",
    ),
    "a cycle inside one layer": (
        "control/wheels.py",
        "from lfbullet.planning import potential\n",
        "cycle",
        ("planning/potential.py", "from lfbullet.control import wheels\n"),
    ),
    # The seven kinds the table could not see before the layer packages (issue 24).
    "exec of an import": ("control/wheels.py", "exec('import lfbullet.sim')\n", "exec of source"),
    "sys.modules lookup": (
        "agents/go_to_goal.py",
        "import sys\n\n_SIM = sys.modules['lfbullet.sim']\n",
        "sys.modules",
    ),
    "getattr of import_module": (
        "planning/route.py",
        "import importlib\n\n_PB = getattr(importlib, 'import_module')('pybullet')\n",
        "getattr",
    ),
    "aliased import_module": (
        "agents/braitenberg.py",
        "from importlib import import_module as load\n\n_SIM = load('lfbullet.sim')\n",
        "on-board code imports the simulator",
    ),
    "import_module handed on": (
        "agents/braitenberg.py",
        "import importlib\n\n_load = importlib.import_module\n_SIM = _load('lfbullet.sim')\n",
        "handed on",
    ),
    "numpy.random under an alias": (
        "control/fuzzy.py",
        "import numpy.random as npr\n\n_X = npr.normal()\n",
        "numpy.random.normal",
    ),
    "sys.stdout.write": (
        "studies/swarm.py",
        "import sys\n\nsys.stdout.write('done')\n",
        "sys.stdout",
    ),
    "builtins.print": ("studies/hybrid.py", "import builtins\n\nbuiltins.print('x')\n", "print"),
    "a cycle inside one package": (
        "studies/summary.py",
        "from lfbullet.studies import swarm\n",
        "cycle between modules",
    ),
}


@pytest.mark.parametrize("name", sorted(BYPASSES))
def test_a_planted_bypass_is_caught(tmp_path, name):
    target, code, words, *more = BYPASSES[name]
    copy = tmp_path / "lfbullet"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    for file, text in [(target, code), *more]:
        path = copy / file
        path.write_text((path.read_text() if path.exists() else "") + "\n" + text)
    found = violations(copy)
    assert found, f"{name} was not caught"
    assert any(words in v for v in found), found
