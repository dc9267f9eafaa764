"""A tuning run's checkpoint (checkpoint.json): what it holds, writing it atomically each round, and
reading it back only after every array, count and history has been checked, so a resumed run
continues to the very result an uninterrupted one reaches (docs/tuning.md)."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lfbullet.pso.swarm import Swarm
from lfbullet.results.document import atomic_write
from lfbullet.system.files import UnreadableFile, read_limited_text
from lfbullet.tuning.spec import Tuning
from lfbullet.world import WorldError

CHECKPOINT = "checkpoint.json"
CHECKPOINT_VERSION = 2


@dataclass
class TuningState:
    """Everything a checkpoint holds besides the swarm itself."""

    round: int = 0
    """Rounds done: 0 before the initial swarm is evaluated, 1 + iterations after."""
    history: list[float] = field(default_factory=list)
    """Best (mean) fitness after each round: the initial swarm, then each iteration."""
    round_best: list[float] = field(default_factory=list)
    """Best fitness among each round's new positions."""
    pbest_spread: list[float] = field(default_factory=list)
    """Spread of the personal bests after each round (:func:`pbest_spread`; converged: 0)."""
    evaluations: int = 0
    simulations: int = 0
    failures: int = 0
    final: dict | None = None
    """Set when the run is finished: the chosen vector and its final mean fitness."""


def total_rounds(tuning: Tuning) -> int:
    """1 (the initial swarm) + iterations (noise-resistant) or 2·iterations (plain)."""
    spec = tuning.spec
    return 1 + spec.iterations * (1 if spec.noise_resistant else 2)


def fingerprint(tuning: Tuning) -> str:
    """A digest of the tuning's settings and world: a checkpoint resumes only the same run."""
    world = dataclasses.replace(tuning.world, source="")  # the file it came from does not matter
    return hashlib.sha256(repr((tuning.spec, world)).encode()).hexdigest()[:16]


def save_checkpoint(out: Path, tuning: Tuning, swarm: Swarm, state: TuningState) -> None:
    """Write ``checkpoint.json`` atomically (temporary file, then rename)."""
    data = {
        "version": CHECKPOINT_VERSION,
        "tuning": fingerprint(tuning),
        "swarm": swarm.state(),
        "state": state.__dict__,
    }
    atomic_write(out / CHECKPOINT, json.dumps(data))


MAX_CHECKPOINT_BYTES = 200_000_000  # 1000 particles x 10^4 numbers, as JSON, with room


def load_checkpoint(out: Path, tuning: Tuning, swarm: Swarm) -> TuningState:
    """The state saved in ``out``, checked before anything is resumed from it: WorldError (one
    line naming the file) for a checkpoint that cannot be read, is truncated or not a JSON
    object, belongs to another tuning or version, or holds arrays of the wrong shape, NaN or
    values no run writes."""
    path = out / CHECKPOINT
    try:
        text = read_limited_text(path, MAX_CHECKPOINT_BYTES)
    except UnreadableFile as exc:
        raise WorldError("", str(exc), str(path)) from None
    try:
        data = json.loads(text, parse_constant=_no_nan)
    except (json.JSONDecodeError, ValueError) as exc:
        why = f"{exc.msg} at line {exc.lineno}" if isinstance(exc, json.JSONDecodeError) else exc
        raise _bad(path, f"truncated or not JSON ({why})") from None
    if not isinstance(data, dict):
        raise _bad(path, f"the top level is {type(data).__name__}, not an object")
    if data.get("version") != CHECKPOINT_VERSION or data.get("tuning") != fingerprint(tuning):
        raise WorldError(
            "",
            "was written by a different tuning (settings or world changed): start anew",
            str(path),
        )
    swarm_state, state = data.get("swarm"), data.get("state")
    if not isinstance(swarm_state, dict) or not isinstance(state, dict):
        raise _bad(path, "'swarm' and 'state' must be objects")
    _check_swarm_state(path, swarm, swarm_state)
    checked = _check_state(path, tuning, state)
    try:
        swarm.restore(swarm_state)
    except (KeyError, TypeError, ValueError) as exc:
        raise _bad(path, f"swarm: {type(exc).__name__}: {exc}") from None
    return checked


def _no_nan(constant: str) -> float:
    if constant == "NaN":
        raise ValueError("it holds NaN")
    return float(constant)  # Infinity: an unevaluated or failed personal best


def _bad(path: Path, why: str) -> WorldError:
    return WorldError(
        "", f"is not a usable checkpoint: {why}; start anew (or restore a good copy)", str(path)
    )


def _check_swarm_state(path: Path, swarm: Swarm, state: dict) -> None:
    for key in swarm._ARRAYS:
        expected = getattr(swarm, key)
        try:
            value = np.asarray(state[key], dtype=float)
        except KeyError:
            raise _bad(path, f"swarm.{key} is missing") from None
        except (TypeError, ValueError):
            raise _bad(path, f"swarm.{key} is not an array of numbers") from None
        if value.shape != expected.shape:
            raise _bad(path, f"swarm.{key} has shape {value.shape}, expected {expected.shape}")
        finite_only = key in ("x", "v", "pbest", "gbest", "_pbest_count")
        if (finite_only and not np.isfinite(value).all()) or np.isnan(value).any():
            raise _bad(path, f"swarm.{key} holds NaN or infinite values")
        if key == "_pbest_count" and ((value < 0).any() or (value != np.round(value)).any()):
            raise _bad(path, "swarm._pbest_count must hold whole numbers >= 0")
    for key in swarm._SCALARS:
        scalar = state.get(key)
        kind = type(getattr(swarm, key))
        if kind in (int, float) and (
            isinstance(scalar, bool) or not isinstance(scalar, int | float) or math.isnan(scalar)
        ):
            raise _bad(path, f"swarm.{key} must be a number, got {scalar!r:.40}")
        if kind is int and (not isinstance(scalar, int) or scalar < -1):
            raise _bad(path, f"swarm.{key} must be a whole number, got {scalar!r:.40}")
    if not isinstance(state.get("rng"), dict):
        raise _bad(path, "swarm.rng must be the generator's state (an object)")


def _check_state(path: Path, tuning: Tuning, state: dict) -> TuningState:
    names = {f.name for f in dataclasses.fields(TuningState)}
    if set(state) != names:
        odd = sorted(set(state) ^ names)
        raise _bad(path, f"state has unknown or missing keys {odd}")
    rounds = total_rounds(tuning)
    for key in ("round", "evaluations", "simulations", "failures"):
        value = state[key]
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise _bad(path, f"state.{key} must be a whole number >= 0, got {value!r:.40}")
    if state["round"] > rounds:
        raise _bad(path, f"state.round is {state['round']}, but the tuning has {rounds} rounds")
    for key in ("history", "round_best", "pbest_spread"):
        values = state[key]
        if not isinstance(values, list) or len(values) != state["round"]:
            raise _bad(path, f"state.{key} must list one number per round done")
        if any(isinstance(v, bool) or not isinstance(v, int | float) for v in values):
            raise _bad(path, f"state.{key} must hold numbers only")
    final = state["final"]
    if final is not None:
        vector = final.get("vector") if isinstance(final, dict) else None
        fitness = final.get("fitness") if isinstance(final, dict) else None
        try:
            array = np.asarray(vector, dtype=float)
        except (TypeError, ValueError):
            array = np.zeros(0)
        if (
            array.shape != (tuning.size,)
            or not np.isfinite(array).all()
            or isinstance(fitness, bool)
            or not isinstance(fitness, int | float)
            or not math.isfinite(fitness)
            or state["round"] != rounds
        ):
            raise _bad(path, "state.final must hold the finished run's vector and its fitness")
    return TuningState(**state)
