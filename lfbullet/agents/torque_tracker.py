"""``path_follower_nn`` / ``path_follower_pd``: the Li & Chen 2005 leader on torque-driven wheels.

Li & Chen (2005) track their PSO path with an adaptive neural-network controller acting on the
robot's dynamics. These stacks plan exactly as ``path_follower`` does (the Li–Chen quintic by
PSO, at the first tick, in the paper's units), then lead the robot with a reference point moving
along the path (:mod:`lfbullet.control.reference`) and send wheel torques
(:class:`~lfbullet.core.types.TorqueCommand`, so the robot needs ``drive: torque``):

- ``path_follower_nn``: the adaptive two-layer NN controller of Li & Chen's eqs. (1)–(2)
  (:mod:`lfbullet.control.nn_tracking`, after Lewis, Yesildirek & Liu 1996);
- ``path_follower_pd``: the same filtered-error feedback with no network and no robust term,
  the no-learning baseline.

The pose comes from the role's estimator; the speeds v and ω from this tick's encoder
increments (on-board data only). Every tick broadcasts a ``StateMessage`` for a
``formation_follower`` and reports the tracking error and the weight norms in ``stats``.
The tracked point is ``lookahead_m`` ahead of the axle, so the path is extended by that much
past the goal along its final tangent: the robot's centre then comes to rest on the goal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.agents.base import AgentContext
from lfbullet.agents.messages import StateMessage
from lfbullet.agents.path_follower import PathFollower, PathPlanParams
from lfbullet.control.nn_tracking import NNParams, TorqueGains, TorqueTracker
from lfbullet.control.reference import MovingReference
from lfbullet.control.tracking import Polyline
from lfbullet.core.registry import register_stack
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AgentOutput, Observation, TorqueCommand, Twist
from lfbullet.estimation.base import WheelArcs


@dataclass(frozen=True)
class TorquePDParams(PathPlanParams):
    accel_mps2: float = spec_field(
        0.1, doc="the reference point's acceleration and braking", unit="m/s^2", gt=0.0
    )
    torque: TorqueGains = spec_field(factory=TorqueGains, doc="Λ, K and the look-ahead d")


@dataclass(frozen=True)
class TorqueNNParams(TorquePDParams):
    nn: NNParams = spec_field(factory=NNParams, doc="network, tuning laws and robust term")


class TorquePathFollower(PathFollower):
    """Plans like ``path_follower``, then tracks the path with a :class:`TorqueTracker`."""

    law = "nn"

    def __init__(self, context: AgentContext, params: TorquePDParams) -> None:
        super().__init__(context, params)
        self.arcs = WheelArcs(context.geometry.wheel_radius_m)
        nn = getattr(params, "nn", NNParams())
        self.torque = TorqueTracker(self.law, context.geometry, params.torque, nn, context.rng)
        self.reference: MovingReference | None = None

    def _start(self) -> None:
        points = self._plan()
        end = points[-1] - points[-2]
        beyond = points[-1] + self.params.torque.lookahead_m * end / np.linalg.norm(end)
        path = Polyline(np.vstack([points, beyond]))
        self.reference = MovingReference(
            path, self.params.speed_mps, self.params.accel_mps2, self.params.torque.lookahead_m
        )

    def tick(self, obs: Observation) -> AgentOutput:
        pose = self.estimator.update(obs)
        ds_r, ds_l = self.arcs.step(obs.encoders)
        v = 0.5 * (ds_r + ds_l) / obs.dt
        omega = (ds_r - ds_l) / (self.context.geometry.axle_m * obs.dt)
        stats: dict[str, float] = {}
        if self.reference is None:
            self._start()
            stats = self.plan_stats()
        assert self.reference is not None
        ref = self.reference.advance(obs.dt)
        step = self.torque.step(np.array([pose.x, pose.y, pose.yaw]), v, omega, ref, obs.dt)
        goal = self.context.goal
        assert goal is not None  # the tracker drives its planned path to the goal
        near = np.hypot(goal[0] - pose.x, goal[1] - pose.y) <= 0.5 * self.context.goal_tolerance
        mode = "at_goal" if self.reference.finished and near else "track"
        w_norm, v_norm = step.weight_norms
        stats |= {"ref_x": float(ref.p[0]), "ref_y": float(ref.p[1]),
                  "error_m": float(np.linalg.norm(step.error.e)),
                  "w_norm": w_norm, "v_norm": v_norm}  # fmt: skip
        broadcast = StateMessage(pose, Twist(v, omega))
        command = TorqueCommand(left=float(step.torques[0]), right=float(step.torques[1]))
        return AgentOutput(command, broadcast=broadcast, mode=mode, estimate=pose, stats=stats)


@register_stack(
    "path_follower_nn",
    TorqueNNParams,
    doc="plan a Li-Chen PSO path, track it with the adaptive NN torque controller (drive: torque)",
    drive="torque",
    broadcasts=True,
)
class NNPathFollower(TorquePathFollower):
    law = "nn"


@register_stack(
    "path_follower_pd",
    TorquePDParams,
    doc="plan a Li-Chen PSO path, track it with PD torque control, no learning (drive: torque)",
    drive="torque",
    broadcasts=True,
)
class PDPathFollower(TorquePathFollower):
    law = "pd"
