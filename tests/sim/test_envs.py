"""The Gymnasium and PettingZoo environments: the libraries' own API checks, seeding, and a
program driving the leader through a whole episode while its follower keeps formation."""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test, parallel_seed_test

import lfbullet.envs
from lfbullet.core.robot_model import EPUCK
from tests.helpers import world

MAX_V, MAX_W = EPUCK.max_speed_mps, EPUCK.max_turn_rate

PAIR = """
name: env_pair
seed: 4
sim: {{duration_s: {duration}, stop: duration}}
arena: {{size: [2.0, 2.0]}}
goal: {{position: [0.8, 0.6], tolerance: 0.05}}
robots:
  - {{name: leader, role: leader, pose: [-0.5, -0.3, 0.0]}}
  - {{name: f1, role: follower, pose: [-0.65, -0.3, 0.0]}}
formation: {{offsets: {{f1: [-0.15, 0.0]}}}}
sensors: {{leader: {{ring: {{rays: 8}}}}, follower: {{ring: {{rays: 8}}}}}}
"""


def pair(duration: float):
    return world(PAIR.format(duration=duration))


def test_parallel_env_passes_the_pettingzoo_api_and_seed_tests():
    env = lfbullet.envs.parallel_env(pair(1.0))
    try:
        parallel_api_test(env, num_cycles=25)
    finally:
        env.close()
    parallel_seed_test(lambda: lfbullet.envs.parallel_env(pair(0.5)), num_cycles=10)


def test_gymnasium_env_passes_check_env_without_warnings_and_renders_rgb_frames():
    env = gymnasium.make("lfbullet/World-v0", world=pair(0.5), render_mode="rgb_array")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            check_env(env.unwrapped)
        env.reset(seed=1)
        frame = env.render()
        assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
        assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 10  # a scene, not a blank
    finally:
        env.close()


def _episode(env, seed: int, ticks: int) -> np.ndarray:
    observation, _ = env.reset(seed=seed)
    seen = [observation]
    for _ in range(ticks):
        observation, *_ = env.step(np.array([0.4, 0.06], np.float32))
        seen.append(observation)
    return np.array(seen)


def test_reset_with_a_seed_repeats_the_episode_and_another_seed_does_not():
    env = lfbullet.envs.WorldEnv(pair(1.0))
    try:
        a, b, c = _episode(env, 7, 15), _episode(env, 7, 15), _episode(env, 8, 15)
    finally:
        env.close()
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)  # sensor noise follows the seed


def test_a_program_drives_the_leader_for_an_episode_while_the_follower_keeps_formation():
    env = lfbullet.envs.WorldEnv(pair(10.0), reward=lfbullet.envs.formation_reward)
    try:
        env.reset()
        rewards, truncated, terminated, t = [], False, False, 0.0
        while not (terminated or truncated):
            t += 0.05
            turn = 0.35 if t < 5.0 else -0.35  # an S-bend, open loop
            action = np.array([0.06 / MAX_V, turn / MAX_W], np.float32)  # normalised
            _, reward, terminated, truncated, info = env.step(action)
            rewards.append(reward)
        sim = env.driver.sim
        traj = sim.recorder.trajectory()
    finally:
        env.close()
    assert truncated and not terminated and info["stop_reason"] == "duration"
    assert len(rewards) == 200
    # The leader went where the program sent it (a program-driven robot, not its stack) ...
    assert {modes[0] for modes in traj.modes[:-1]} == {"program"}
    assert np.hypot(*(traj.pose[-1, 0, :2] - traj.pose[0, 0, :2])) > 0.4
    # ... and the follower's own stack kept it on its slot: the reward is minus its error.
    errors = -np.array(rewards)
    assert errors.max() < 0.06  # never loses its slot, even where the bend reverses (t = 5 s)
    assert errors[-40:].max() < 0.015  # and is back on it for the last 2 s


def test_unknown_robot_and_render_mode_are_refused():
    with pytest.raises(ValueError, match="no robot 'nobody'"):
        lfbullet.envs.parallel_env(pair(1.0), agents=["nobody"])
    with pytest.raises(ValueError, match="render_mode"):
        lfbullet.envs.WorldEnv(pair(1.0), render_mode="ansi")
