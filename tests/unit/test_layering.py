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

PACKAGE = Path(__file__).resolve().parents[2] / "lfbullet"

# Lowest first; a module may import from its own layer or below, never from above. The units
# of one layer import each other one way only (checked: no cycle between units).
LAYERS: dict[int, tuple[str, ...]] = {
    1: (
        "lfbullet.types",
        "lfbullet.rng",
        "lfbullet.schema",
        "lfbullet.registry",
        "lfbullet.layout",
        "lfbullet.robot_model",
        "lfbullet.version",
        "lfbullet.parallel",
        "lfbullet.progress",
        "lfbullet.quiet",
        "lfbullet.files",
    ),
    2: ("lfbullet.estimation", "lfbullet.control", "lfbullet.planning"),
    3: ("lfbullet.world",),
    4: ("lfbullet.sim", "lfbullet.comms", "lfbullet.faults"),
    5: ("lfbullet.agents",),
    6: ("lfbullet.simulation", "lfbullet.recorder", "lfbullet.batches"),
    7: (
        "lfbullet.metrics",
        "lfbullet.swarm_metrics",
        "lfbullet.step_response",
        "lfbullet.results",
        "lfbullet.render",
        "lfbullet.envs",
        "lfbullet.runner",
    ),
    8: (
        "lfbullet.tuning",
        "lfbullet.tuner",
        "lfbullet.studies",
        "lfbullet.bench",
        "lfbullet.cli",
        "lfbullet.run_lock",
    ),
    9: ("lfbullet",),  # the public API (lfbullet/__init__.py) sits on top of everything
}
# Modules that must not import the pybullet engine (the recorder takes its types from the engine
# interface, so metrics and results load without pybullet).
ENGINE_FREE = ("lfbullet.recorder", "lfbullet.metrics", "lfbullet.results")
ON_BOARD = ("lfbullet.agents", "lfbullet.control", "lfbullet.estimation", "lfbullet.planning")
ONLY_IN = {"pybullet": "lfbullet.sim", "pybullet_data": "lfbullet.sim", "cv2": "lfbullet.render"}
# The one module that may print (or hand ``print`` on as a callback); studies return their text.
PRINTS_IN = "lfbullet.cli"
# numpy.random names that hold no global state (a Generator must still be given a seed).
SEEDED_NP_RANDOM = {"Generator", "SeedSequence", "BitGenerator", "PCG64", "default_rng"}


@dataclass(frozen=True)
class Import:
    module: str  # the importing module, e.g. lfbullet.control.wheels
    target: str  # the module it names, e.g. lfbullet.robot_model or pybullet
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


def imports(root: Path) -> tuple[list[Import], list[str]]:
    """Every import in the package at ``root`` (resolved), and the problems found on the way
    (dynamic imports that name no literal module, TYPE_CHECKING blocks)."""
    found: list[Import] = []
    problems: list[str] = []
    for path in sorted(root.rglob("*.py")):
        module, is_package = _module_name(root, path)
        package = module if is_package else module.rpartition(".")[0]
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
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
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    is_sub = base.startswith("lfbullet") and _is_module(root, sub)
                    found.append(Import(module, sub if is_sub else base, node.lineno))
            elif isinstance(node, ast.Call) and _is_dynamic_import(node.func):
                arg = node.args[0] if node.args else None
                if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                    found.append(Import(module, arg.value, node.lineno))
                else:
                    problems.append(f"{where}: dynamic import of a computed name")
            elif isinstance(node, ast.Name) and node.id == "TYPE_CHECKING":
                problems.append(f"{where}: TYPE_CHECKING import (a cycle workaround)")
    return found, problems


def _is_dynamic_import(func: ast.expr) -> bool:
    if isinstance(func, ast.Name):
        return func.id in ("__import__", "import_module")
    return isinstance(func, ast.Attribute) and func.attr in ("import_module", "__import__")


def _cycles(edges: set[tuple[str, str]]) -> list[str]:
    """Units that import each other (directly or round a loop)."""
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
    """Uses of the ``random`` module, of numpy's global random state and of unseeded
    generators (``default_rng()`` / ``default_rng(None)``) anywhere in the package."""
    bad = []
    for path in sorted(root.rglob("*.py")):
        module, _ = _module_name(root, path)
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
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
            elif isinstance(node, ast.Attribute) and _is_np_random(node.value):
                if node.attr not in SEEDED_NP_RANDOM:
                    bad.append(f"{where}: global numpy.random.{node.attr}")
            elif isinstance(node, ast.Call) and _names_default_rng(node.func):
                seed = node.args[0] if node.args else None
                if seed is None or (isinstance(seed, ast.Constant) and seed.value is None):
                    bad.append(f"{where}: unseeded default_rng()")
    return bad


def prints(root: Path) -> list[str]:
    """Every use of the builtin ``print`` (a call, or ``print`` passed on or set as a default)
    outside :data:`PRINTS_IN`."""
    bad = []
    for path in sorted(root.rglob("*.py")):
        module, _ = _module_name(root, path)
        if unit(module) == PRINTS_IN:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Name) and node.id == "print":
                bad.append(f"{module}:{node.lineno}: print in library code (return the text)")
    return bad


def _is_np_random(node: ast.expr) -> bool:
    return (
        isinstance(node, ast.Attribute)
        and node.attr == "random"
        and isinstance(node.value, ast.Name)
        and node.value.id in ("np", "numpy")
    )


def _names_default_rng(func: ast.expr) -> bool:
    if isinstance(func, ast.Name):
        return func.id == "default_rng"
    return isinstance(func, ast.Attribute) and func.attr == "default_rng"


def violations(root: Path) -> list[str]:
    """Every breach of the house rules in the package at ``root`` (one line each)."""
    found, bad = imports(root)
    edges = set()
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
        if imp.module in ENGINE_FREE and imp.target.startswith("lfbullet.sim.engine"):
            bad.append(f"{where}: imports the pybullet engine ({imp.target})")
        if theirs > own:
            bad.append(f"{where}: imports {imp.target} from a higher layer ({theirs} > {own})")
        if unit(imp.module) != unit(imp.target):
            edges.add((unit(imp.module), unit(imp.target)))
    bad += [f"import cycle between {c}" for c in _cycles(edges)]
    return list(dict.fromkeys(bad + random_state(root) + prints(root)))


def test_the_package_keeps_the_house_rules():
    assert violations(PACKAGE) == []


def test_every_module_is_in_the_layer_table():
    modules = [_module_name(PACKAGE, p)[0] for p in PACKAGE.rglob("*.py")]
    assert [m for m in modules if layer_of(m) is None] == []


def test_recorder_and_metrics_load_without_the_engine():
    """The recorder takes its truth and contact types from the engine interface, so metrics,
    results and their unit tests never load pybullet."""
    found, _ = imports(PACKAGE)
    recorder = {i.target for i in found if i.module == "lfbullet.recorder"}
    assert "lfbullet.sim.engine" not in recorder
    code = "import sys, lfbullet.metrics, lfbullet.recorder; print('pybullet' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_import_lfbullet_does_not_load_pybullet():
    code = "import sys, lfbullet; print('pybullet' in sys.modules, 'cv2' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False False"


def test_observation_holds_no_ground_truth():
    from dataclasses import fields

    from lfbullet.types import Observation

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
        "from ..sim import engine\n",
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
        "recorder.py",
        "from lfbullet.sim.engine import PhysicsEngine\n",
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
