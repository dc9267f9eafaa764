"""The RL surface an RL user meets: registration on ``import lfbullet``, bundled world names,
normalised spaces without sentinels, the mission reward (a policy that reaches the goal scores
clearly more than one that stands still), refusals, the vector env and the generated docs."""

from __future__ import annotations

import dataclasses
import gc
import math
import subprocess
import sys
import warnings

import numpy as np
import pytest

import lfbullet
import lfbullet.envs
from lfbullet.envs import docs as env_docs
from lfbullet.envs.core import env_world
from lfbullet.envs.registration import ENTRY_POINT, ENV_ID
from tests.helpers import world

PAIR = """
name: rl_pair
seed: 2
sim: {duration_s: 2, stop: duration, engine: kinematic, physics_hz: 20}
arena: {size: [2.0, 2.0]}
goal: {position: [0.8, 0.6], tolerance: 0.05}
robots:
  - {name: leader, role: leader, pose: [-0.5, -0.3, 0.0]}
  - {name: f1, role: follower, pose: [-0.65, -0.3, 0.0]}
formation: {offsets: {f1: [-0.15, 0.0]}}
sensors:
  leader: {ring: {rays: 8}, range_bearing: {}}
  follower: {ring: {rays: 4}, range_bearing: {}}
"""


def _run(code: str) -> str:
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_import_lfbullet_registers_the_env_by_name_and_make_takes_a_bundled_world():
    out = _run(
        "import sys, gymnasium, lfbullet\n"
        "print('lfbullet.envs' in sys.modules)\n"
        "env = gymnasium.make('lfbullet/World-v0', world='static_simple')\n"
        "print(env.observation_space.shape, env.action_space.shape)\n"
        "env.close()\n"
    )
    assert out.split("\n")[0] == "False"  # registering imported no env code
    assert "(57,) (2,)" in out
    # The module:id form imports lfbullet itself.
    out = _run(
        "import gymnasium\n"
        "env = gymnasium.make('lfbullet:lfbullet/World-v0', world='rl_goal')\n"
        "print(env.reset(seed=0)[0].shape)\n"
    )
    assert "(19,)" in out
    assert (lfbullet.GYM_ENV_ID, lfbullet.GYM_ENTRY_POINT) == (ENV_ID, ENTRY_POINT)


def test_observations_stay_in_their_bounds_and_unheard_mates_are_masked_not_sentinels():
    env = lfbullet.envs.parallel_env(world(PAIR), range_bearing=True)
    try:
        observations, _ = env.reset(seed=0)
        names = env.driver.layouts["f1"].names
        first = dict(zip(names, observations["f1"], strict=True))
        # Nothing heard before the first tick's broadcast: a mask of 0 and an age of 1.
        assert first["leader_heard"] == 0.0 and first["leader_age"] == 1.0
        assert first["leader_x"] == 0.0
        assert first["leader_rb_seen"] == 1.0  # the ping is heard in the first tick
        for _ in range(10):
            observations, *_ = env.step({a: np.array([0.5, 0.1]) for a in env.agents})
            for agent, o in observations.items():
                space = env.observation_space(agent)
                assert space.contains(o), (agent, o)
        later = dict(zip(names, observations["f1"], strict=True))
        assert later["leader_heard"] == 1.0 and later["leader_age"] < 0.05
        assert env.state().shape == env.state_space.shape
        assert env.state_space.contains(env.state())
    finally:
        env.close()


def test_uniform_observations_give_every_role_one_size():
    env = lfbullet.envs.parallel_env(world(PAIR), uniform_observations=True)
    try:
        sizes = {env.observation_space(a).shape for a in env.possible_agents}
        observations, _ = env.reset(seed=0)
    finally:
        env.close()
    assert len(sizes) == 1
    assert {o.shape for o in observations.values()} == sizes


def test_range_bearing_without_the_sensor_is_refused():
    with pytest.raises(ValueError, match="no range_bearing sensor"):
        lfbullet.envs.WorldEnv("rl_goal", range_bearing=True)


def _toward_goal(observation: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    """A scripted policy from the robot's own observation (its pose estimate): pass below the
    post of rl_goal through a waypoint, then head for the goal."""
    o = dict(zip(names, observation, strict=True))
    x, y = o["est_x"] * 0.6, o["est_y"] * 0.5  # half the arena's size (docs/envs.md)
    yaw = math.atan2(o["est_sin_yaw"], o["est_cos_yaw"])
    tx, ty = (0.0, -0.14) if x < -0.02 else (0.4, 0.2)
    bearing = math.remainder(math.atan2(ty - y, tx - x) - yaw, math.tau)
    return np.array([1.0 if abs(bearing) < 0.5 else 0.2, np.clip(3.0 * bearing, -1, 1)], np.float32)


def _episode(env, policy) -> tuple[float, dict]:
    observation, _ = env.reset(seed=5)
    total, done, info = 0.0, False, {}
    while not done:
        observation, reward, terminated, truncated, info = env.step(policy(observation))
        total += reward
        done = terminated or truncated
    return total, info


def test_reaching_the_goal_scores_clearly_more_than_standing_still():
    env = lfbullet.envs.WorldEnv("rl_goal")
    names = env.driver.layouts["solo"].names
    try:
        reached, info = _episode(env, lambda o: _toward_goal(o, names))
        assert info["is_success"] and not info["collided"]
        still, info = _episode(env, lambda o: np.zeros(2, np.float32))
        assert not info["is_success"]
        crash, info = _episode(env, lambda o: np.array([1.0, 0.0], np.float32))
        assert info["collided"] and not info["is_success"]
    finally:
        env.close()
    # Progress (about 0.9 m x 10) and the goal bonus (10), less the time; standing still only
    # pays the time; driving into the wall keeps some progress but pays the collision (5).
    assert reached > 15.0 and still < 0.0 and crash < 0.0
    assert reached > still + 15.0 and reached > crash + 15.0


def test_reward_weights_come_from_the_world_and_make_overrides_them():
    base = env_world("rl_goal")
    rl = dataclasses.replace(base.rl, reward=dataclasses.replace(base.rl.reward, time=2.0))
    env = lfbullet.envs.WorldEnv(dataclasses.replace(base, rl=rl))
    env.reset(seed=0)
    _, reward, *_ = env.step(np.zeros(2, np.float32))
    env.close()
    assert reward == pytest.approx(-2.0 * base.sim.control_dt)
    env = lfbullet.envs.WorldEnv("rl_goal", reward_weights={"time": 0.0, "progress": 0.0})
    env.reset(seed=0)
    _, reward, *_ = env.step(np.array([1.0, 0.0], np.float32))
    env.close()
    assert reward == 0.0
    with pytest.raises(ValueError, match="unknown term"):
        lfbullet.envs.WorldEnv("rl_goal", reward_weights={"speed": 1.0})


def test_bad_actions_and_calls_are_refused_with_value_errors_that_say_why():
    env = lfbullet.envs.WorldEnv("rl_goal")
    env.reset(seed=0)
    for bad in ([math.nan, 0.0], [0.0, math.inf]):
        with pytest.raises(lfbullet.envs.NonFiniteActionError, match="not finite"):
            env.step(np.array(bad, np.float32))
    with pytest.raises(lfbullet.envs.ActionShapeError, match="two numbers"):
        env.step(np.zeros(3))
    env.close()
    with pytest.raises(lfbullet.envs.EnvClosedError, match="closed"):
        env.step(np.zeros(2, np.float32))
    par = lfbullet.envs.parallel_env(world(PAIR))
    par.reset(seed=0)
    missing = r"no action for live agent\(s\) \['f1'\]"
    with pytest.raises(lfbullet.envs.AgentNamesError, match=missing):
        par.step({"leader": np.zeros(2)})
    with pytest.raises(lfbullet.envs.AgentNamesError, match="'ghost'"):
        par.step({"leader": np.zeros(2), "f1": np.zeros(2), "ghost": np.zeros(2)})
    with pytest.raises(lfbullet.envs.NonFiniteActionError):
        par.step({"leader": np.zeros(2), "f1": np.array([np.nan, 0.0])})
    par.close()
    with pytest.raises(lfbullet.envs.EnvClosedError):
        par.step({"leader": np.zeros(2), "f1": np.zeros(2)})
    vec = lfbullet.envs.vector_env("rl_goal", 3)
    vec.reset(seed=0)
    with pytest.raises(lfbullet.envs.NonFiniteActionError, match=r"copies \[1\]"):
        vec.step(np.array([[0, 0], [np.nan, 0], [0, 0]]))
    vec.close()
    for cls in (lfbullet.envs.NonFiniteActionError, lfbullet.envs.AgentNamesError):
        assert issubclass(cls, ValueError)


def test_resets_leave_no_file_open():
    gc.collect()  # what earlier tests left unclosed is collected (and warned about) first
    env = lfbullet.envs.WorldEnv("rl_goal")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for seed in range(3):
            env.reset(seed=seed)
            env.step(np.zeros(2, np.float32))
        env.close()
        gc.collect()
    assert not [w for w in caught if issubclass(w.category, ResourceWarning)]


def _quiet_rings(spec):
    suite = spec.sensors["leader"]
    ring = dataclasses.replace(suite.ring, noise_std=0.0)
    return dataclasses.replace(spec, sensors={"leader": dataclasses.replace(suite, ring=ring)})


def test_a_vector_env_copy_sees_what_the_single_env_sees():
    spec = _quiet_rings(env_world("rl_goal"))  # ring noise is drawn per robot: turned off here
    single, vec = lfbullet.envs.WorldEnv(spec), lfbullet.envs.vector_env(spec, 4)
    try:
        assert vec.single_observation_space == single.observation_space
        a, _ = single.reset(seed=3)
        b, _ = vec.reset(seed=3)
        np.testing.assert_allclose(b, np.tile(a, (4, 1)), atol=1e-5)
        rng = np.random.default_rng(0)
        for _ in range(30):
            action = rng.uniform(-1, 1, 2).astype(np.float32)
            a, r1, *_ = single.step(action)
            b, r2, term, trunc, _ = vec.step(np.tile(action, (4, 1)))
            np.testing.assert_allclose(b, np.tile(a, (4, 1)), atol=1e-5)
            np.testing.assert_allclose(r2, r1, atol=1e-9)
    finally:
        single.close()
        vec.close()


def test_the_vector_env_resets_a_finished_copy_on_the_next_step():
    vec = lfbullet.envs.vector_env("rl_goal", 2)
    try:
        first, _ = vec.reset(seed=1)
        drive = np.array([[1.0, 0.0], [0.0, 0.0]])  # copy 0 drives into the wall, copy 1 waits
        for _ in range(400):
            obs, reward, terminated, truncated, info = vec.step(drive)
            if terminated[0]:
                break
        assert terminated[0] and not terminated[1] and reward[0] < -4.0
        obs, reward, terminated, truncated, _ = vec.step(drive)
        assert reward[0] == 0.0 and not terminated[0] and not truncated[0]
        np.testing.assert_allclose(obs[0, 8:], first[0, 8:], atol=1e-6)  # back at the start
    finally:
        vec.close()
    with pytest.raises(ValueError, match="one-robot world"):
        lfbullet.envs.vector_env("static_simple", 2)


def test_the_generated_reference_in_docs_envs_md_is_current():
    assert env_docs.replaced(env_docs.DOC_PATH.read_text(encoding="utf-8")) == (
        env_docs.DOC_PATH.read_text(encoding="utf-8")
    ), "run python -m lfbullet.envs.docs"


def _start_and_goal(env):
    spec = env.driver.sim.world
    return spec.robots[0].pose, spec.goal.position


def test_random_start_goal_draws_each_episode_from_its_seed_and_scores_toward_that_goal():
    from lfbullet.envs.episodes import CLEARANCE_M

    env = lfbullet.envs.WorldEnv("rl_goal", random_start_goal=True)
    try:
        base = env.driver.world
        first, _ = env.reset(seed=5)
        start, goal = _start_and_goal(env)
        again, _ = env.reset(seed=5)
        np.testing.assert_array_equal(again, first)
        assert _start_and_goal(env) == (start, goal)
        draws = set()
        for seed in range(6, 16):
            env.reset(seed=seed)
            s, g = _start_and_goal(env)
            draws.add((round(s.x, 6), round(g[0], 6)))
            assert math.dist((s.x, s.y), g) >= base.rl.min_goal_distance_m
            for x, y in ((s.x, s.y), g):  # inside the arena and clear of the post
                assert abs(x) <= 0.6 - CLEARANCE_M and abs(y) <= 0.5 - CLEARANCE_M
                post = base.obstacles[0]
                assert math.dist((x, y), post.center) >= post.radius + CLEARANCE_M
        assert len(draws) == 10  # a new start and goal every episode
        env.reset(seed=5)
        half = np.array([0.6, 0.5])
        np.testing.assert_allclose(first[14:16], np.array(goal) / half, atol=1e-6)  # goal_x, y
        before = env.driver.sim.truth.xy[0].copy()
        _, _, _, _, info = env.step(np.array([1.0, 0.0], np.float32))
        after = env.driver.sim.truth.xy[0]
        progress = 10.0 * (math.dist(before, goal) - math.dist(after, goal))
        assert info["reward_terms"]["progress"] == pytest.approx(progress, abs=1e-9)
    finally:
        env.close()
    # The world's own poses unless asked (a run of rl_goal is unchanged).
    plain = lfbullet.envs.WorldEnv("rl_goal")
    try:
        plain.reset(seed=5)
        assert _start_and_goal(plain) == (base.robots[0].pose, base.goal.position)
    finally:
        plain.close()


def test_the_vector_env_draws_the_single_envs_start_and_goal_and_a_new_one_per_episode():
    spec = _quiet_rings(env_world("rl_goal"))
    single = lfbullet.envs.WorldEnv(spec, random_start_goal=True)
    vec = lfbullet.envs.vector_env(spec, 2, random_start_goal=True)
    try:
        a, _ = single.reset(seed=3)
        b, _ = vec.reset(seed=3)
        np.testing.assert_allclose(b[0], a, atol=1e-5)  # copy 0's first draw is the env's
        assert not np.allclose(b[1, 14:16], b[0, 14:16])  # copy 1 has its own goal
        drive = np.array([[1.0, 0.0], [0.0, 0.0]])  # copy 0 drives straight till it stops
        for _ in range(400):
            obs, _, terminated, truncated, _ = vec.step(drive)
            if terminated[0]:
                break
        obs, *_ = vec.step(drive)  # copy 0's reset observation: a new goal
        assert not np.allclose(obs[0, 14:16], b[0, 14:16])
        np.testing.assert_allclose(obs[1, 14:16], b[1, 14:16])  # copy 1 still on its episode
    finally:
        single.close()
        vec.close()


def test_pettingzoo_render_test_passes_with_rgb_frames_and_a_windowless_human_mode():
    from pettingzoo.test import render_test
    from pettingzoo.utils.conversions import parallel_to_aec

    from lfbullet.render.window import can_show

    def make(render_mode=None):
        return parallel_to_aec(lfbullet.envs.parallel_env(world(PAIR), render_mode=render_mode))

    render_test(make)
    env = lfbullet.envs.WorldEnv(world(PAIR), render_mode="human")
    try:
        env.reset(seed=0)
        assert env.render() is None  # a window, where there is a screen; None either way
        if not can_show():  # here nothing was rendered at all
            assert env._frames._scene is None
    finally:
        env.close()


def test_a_batch_whose_robots_are_all_driven_by_the_program_does_not_tick():
    from lfbullet.control.wheels import twist_to_wheels
    from lfbullet.core.types import AgentOutput, Twist
    from lfbullet.envs.vector import tiled_world
    from lfbullet.simulation.loop import Simulation

    tiled, _ = tiled_world(env_world("rl_goal"), 4)
    sim = Simulation(tiled)
    try:
        assert sim.batches, "the tiled copies share one go_to_goal batch"
        calls = []
        for batch in sim.batches:
            tick = batch.stack.tick
            batch.stack.tick = lambda obs, tick=tick: calls.append(1) or tick(obs)
        stop = AgentOutput(twist_to_wheels(Twist(0.0, 0.0)), mode="program")
        observations = sim.observe()
        sim.decide(observations, {name: stop for name in sim.names})
        assert calls == []  # all four driven from outside: the stack's work would be wasted
        sim.decide(observations, {name: stop for name in sim.names[1:]})
        assert calls == [1]  # one robot left to its stack: the batch ticks
    finally:
        sim.close()


def test_the_documented_64_copies_build_and_a_vector_env_runs_past_its_episode_length():
    # 64 copies of rl_goal (docs/envs.md's benchmark) were refused at load ("about 25.6 GB").
    vec = lfbullet.envs.vector_env("rl_goal", 64)
    vec.reset(seed=0)
    vec.step(np.zeros((64, 2)))
    vec.close()
    spec = lfbullet.load_world("rl_goal")
    spec = dataclasses.replace(spec, sim=dataclasses.replace(spec.sim, duration_s=0.5))
    vec = lfbullet.envs.vector_env(spec, 2)
    vec.reset(seed=0)
    truncated = np.zeros(2, bool)
    for _ in range(round(0.5 * spec.sim.control_hz) + 5):  # past the episode's 10 ticks
        _, _, _, trunc, _ = vec.step(np.zeros((2, 2)))
        truncated |= trunc
    assert truncated.all()
    vec.close()
