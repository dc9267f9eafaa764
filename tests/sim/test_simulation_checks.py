"""Simulation validates the world it is given, not only the loader (issue 25, class 7): a
WorldSpec built or changed in code with impossible values is a ValueError (WorldError) naming
the field, before any physics; and a closed Simulation refuses to step with a ValueError."""

from __future__ import annotations

import dataclasses
import math

import pytest

from lfbullet.core.types import Pose2D
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.outcome import SimulationClosed
from lfbullet.world import WorldError
from tests.helpers import world

SMALL = """
name: checks
sim: {duration_s: 0.5, stop: duration, engine: kinematic}
arena: {size: [1.0, 1.0]}
goal: {position: [0.3, 0.0]}
robots:
  - {name: leader, role: leader, pose: [-0.3, 0.0, 0.0]}
  - {name: f1, role: follower, pose: [-0.45, 0.0, 0.0]}
formation: {offsets: {f1: [-0.15, 0.0]}}
"""


def _robot(spec, i, **changes):
    robots = list(spec.robots)
    robots[i] = dataclasses.replace(robots[i], **changes)
    return dataclasses.replace(spec, robots=tuple(robots))


def _sim(spec, **changes):
    return dataclasses.replace(spec, sim=dataclasses.replace(spec.sim, **changes))


def _goal(spec, **changes):
    return dataclasses.replace(spec, goal=dataclasses.replace(spec.goal, **changes))


NAN, INF = math.nan, math.inf

HOSTILE = {
    "control_hz 0": (lambda w: _sim(w, control_hz=0), "control_hz"),
    "control_hz negative": (lambda w: _sim(w, control_hz=-10), "control_hz"),
    "physics_hz not a multiple": (lambda w: _sim(w, physics_hz=241, control_hz=10), "physics_hz"),
    "duration nan": (lambda w: _sim(w, duration_s=NAN), "duration_s"),
    "duration inf": (lambda w: _sim(w, duration_s=INF), "duration_s"),
    "duration zero": (lambda w: _sim(w, duration_s=0.0), "duration_s"),
    "nan pose x": (lambda w: _robot(w, 0, pose=Pose2D(NAN, 0.0, 0.0)), "robots[0].pose"),
    "inf pose y": (lambda w: _robot(w, 1, pose=Pose2D(-0.45, INF, 0.0)), "robots[1].pose"),
    "nan yaw": (lambda w: _robot(w, 1, pose=Pose2D(-0.45, 0.0, NAN)), "robots[1].pose"),
    "pose outside the arena": (lambda w: _robot(w, 0, pose=Pose2D(9.0, 0.0, 0.0)), "robots[0]"),
    "two robots on one spot": (lambda w: _robot(w, 1, pose=Pose2D(-0.3, 0.0, 0.0)), "robots[1]"),
    "duplicate names": (lambda w: _robot(w, 1, name="leader"), "robots[1].name"),
    "nan goal": (lambda w: _goal(w, position=(NAN, 0.0)), "goal"),
    "negative goal tolerance": (lambda w: _goal(w, tolerance=-1.0), "goal.tolerance"),
    "negative seed": (lambda w: dataclasses.replace(w, seed=-1), "seed"),
    "no robots": (lambda w: dataclasses.replace(w, robots=(), formation=None), "robots"),
}


@pytest.mark.parametrize("case", sorted(HOSTILE))
def test_a_world_built_in_code_is_checked_like_a_file(case):
    change, field = HOSTILE[case]
    spec = change(world(SMALL))
    with pytest.raises(ValueError) as caught:
        Simulation(spec).close()
    assert isinstance(caught.value, WorldError), repr(caught.value)
    assert field.split(".")[0].split("[")[0] in str(caught.value), str(caught.value)
    assert "\n" not in str(caught.value)


def test_a_world_error_is_a_value_error():
    assert issubclass(WorldError, ValueError)


def test_a_world_without_an_agents_block_gets_the_default_stacks():
    spec = dataclasses.replace(world(SMALL), agents={})
    with Simulation(spec) as sim:
        sim.step()
        assert set(sim.world.agents) == {"leader", "follower"}


def test_not_a_world_is_a_type_error():
    with pytest.raises(TypeError, match="WorldSpec"):
        Simulation("worlds/empty.yaml")  # type: ignore[arg-type]


@pytest.mark.parametrize("call", ["step", "observe", "decide", "act", "run"])
def test_every_call_after_close_is_a_clear_value_error(call):
    sim = Simulation(world(SMALL))
    outputs = sim.decide(sim.observe())
    sim.close()
    sim.close()  # idempotent
    args = {"decide": (outputs,), "act": (outputs,)}.get(call, ())
    if call == "decide":
        args = ([None, None],)
    with pytest.raises(SimulationClosed, match="closed Simulation") as caught:
        getattr(sim, call)(*args)
    assert isinstance(caught.value, ValueError)


def test_reset_after_close_rebuilds_the_simulation():
    sim = Simulation(world(SMALL))
    sim.close()
    sim.reset(3)
    try:
        sim.step()
        assert sim.tick == 1
    finally:
        sim.close()


def test_decide_refuses_outputs_for_robots_the_world_does_not_have():
    with Simulation(world(SMALL)) as sim:
        obs = sim.observe()
        out = sim.decide(obs)
        with pytest.raises(ValueError, match="ghost"):
            sim.decide(obs, external={"ghost": out[0]})
        with pytest.raises(ValueError, match="observations"):
            sim.decide(obs[:1])


def test_a_world_the_loader_checked_is_not_checked_again(monkeypatch):
    """Work done once: Simulation(load_world(...)) does not re-run the loader's checks, while a
    world changed in code (a new object) is checked."""
    import dataclasses

    from lfbullet.system.files import WORLDS_DIR
    from lfbullet.world import load, load_world

    world = load_world(WORLDS_DIR / "empty.yaml")
    calls = []
    monkeypatch.setattr(load, "check_world", lambda w, **kw: calls.append(w))
    assert load.checked_world(world) is world and calls == []
    changed = dataclasses.replace(world, seed=world.seed + 1)
    load.checked_world(changed)
    assert len(calls) == 1
