"""The steppable control loop: sense everything, then act everything (docs/architecture.md).

One control tick is :meth:`Simulation.observe` (every robot's on-board Observation), the agents
(:meth:`Simulation.decide`) and :meth:`Simulation.act` (apply the commands, send the radio
messages, record, step physics); :meth:`Simulation.step` does all three and
:meth:`Simulation.run` loops it until the stop condition. A program can drive some robots
itself by calling observe / decide (with its own outputs for those robots) / act, as the
Gymnasium and PettingZoo environments in :mod:`lfbullet.envs` do. A Simulation holds a physics
client: use it as a context manager (``with Simulation(world) as sim: ...``) to release it.
"""

from __future__ import annotations

import gc
import time
from collections.abc import Callable, Mapping, Sequence
from functools import partial
from types import TracebackType

import numpy as np

from lfbullet.agents.base import Agent
from lfbullet.agents.batched import BatchObservation, ModeRows
from lfbullet.agents.budget import Budget
from lfbullet.core.rng import RngBank
from lfbullet.core.types import AgentOutput, Observation, RangeBearing, WheelCommand
from lfbullet.sim.factory import make_engine
from lfbullet.sim.faults import FaultLayer
from lfbullet.sim.interface import Engine, TruthState
from lfbullet.sim.radio import Radio
from lfbullet.sim.sensors import Sensors, ring_yaws
from lfbullet.simulation.agents_setup import build_agents
from lfbullet.simulation.batch_groups import build_batches, tick_batches
from lfbullet.simulation.outcome import (
    NON_FINITE,
    BatchTick,
    RunOptions,
    RunResult,
    SimulationClosed,
)
from lfbullet.simulation.recorder import ContactLog, Recorder
from lfbullet.system import interrupts
from lfbullet.world.load import checked_world
from lfbullet.world.spec import WorldSpec
from lfbullet.world.teams import leader_goals


class Simulation:
    """One world, one seed: physics, sensors, radio, agents and the recorder."""

    def __init__(self, world: WorldSpec, options: RunOptions | None = None) -> None:
        # Held to the world file's checks: a world built in code with control_hz 0 or a NaN
        # pose is a WorldError (a ValueError) naming the field, never a crash or a NaN run.
        world = checked_world(world)
        self.world = world
        self.options = options if options is not None else RunOptions()
        self.control_dt = world.sim.control_dt
        self.names = [r.name for r in world.robots]
        self.engine: Engine | None = None
        self.reset(world.seed)

    def reset(self, seed: int) -> None:
        """Rebuild the world from scratch with root seed ``seed``."""
        if self.engine is not None:
            self.engine.close()
        if hasattr(self, "recorder"):
            self.recorder.close()  # its spool files: one reset must not leak the last run's
        self.seed = seed
        rngs = RngBank(seed)
        self.engine = make_engine(self.world, gui=self.options.gui, rngs=rngs)
        self.sensors = Sensors(self.world, self.engine, rngs)
        self.radio = Radio(self.world.radio, self.names, self.control_dt, rngs.get("radio"))
        self.faults = FaultLayer(self.world)
        self.agents = build_agents(self.world, rngs)
        # Robots sharing a stack run as one batch (peak memory is measured per robot).
        batching = self.options.batch and not self.options.trace_memory
        self.batches = build_batches(self.world, self.agents) if batching else []
        self.budget = Budget(self.names, trace_memory=self.options.trace_memory)
        self.recorder: Recorder | ContactLog = (
            Recorder(len(self.names), self._ring_rays()) if self.options.record else ContactLog()
        )
        self.tick = 0
        self.t = 0.0
        self.status = {name: "ok" for name in self.names}
        self._failed = False  # an agent reported "failed" in the last tick acted
        self.warnings: dict[str, None] = {}  # an ordered set: each note once
        self._leader = next(
            (i for i, r in enumerate(self.world.robots) if r.role == "leader"), None
        )
        index = {name: i for i, name in enumerate(self.names)}
        self._team_goals = [
            (index[n], np.asarray(g), tol) for n, g, tol in leader_goals(self.world)
        ]
        self._truth = self.engine.truth()
        self._observed: list[Observation | None] | None = None
        self.arrays = self._arrays_possible()

    def _arrays_possible(self) -> bool:
        """Whether a tick can pass arrays over robots from the sensors through the batches to
        the engine and the recorder (:meth:`step_arrays`): every robot runs in a batch, the
        engine takes wheel speeds as arrays, no faults, sensors the array read covers."""
        batched = sum(len(b.rows) for b in self.batches)
        return (
            batched == len(self.names)
            and not self.world.faults
            and hasattr(self.engine, "set_wheel_speeds")
            and self.sensors.arrays_supported()
        )

    @property
    def truth(self) -> TruthState:
        """Ground truth at the start of the current tick (for rewards, metrics and rendering
        only: agents never see it)."""
        return self._truth

    def observe(self) -> list[Observation | None]:
        """Every robot's Observation for this tick (in world order): its sensors read at the
        tick's start state and the radio messages delivered to it, as the world's faults let
        its firmware see them (None for a removed robot). Calling it again in the same tick
        returns the same observations (sensors are read once per tick)."""
        engine = self._live("observe")
        if self._observed is not None:
            return self._observed
        self.faults.begin_tick(self.t)
        for index in self.faults.removals():
            engine.remove_robot(index)
        frame = self.sensors.read(self._truth, self.t)
        self.recorder.scans(frame.ring)  # logged with this tick's record in act()
        inboxes = self.radio.deliver(self.tick)
        goal = self.world.goal.position if self.world.goal else None
        pings = self._pings_heard(frame.range_bearing)
        self._observed = [
            self.faults.observation(
                i,
                Observation(
                    t=self.t,
                    dt=self.control_dt,
                    name=robot.name,
                    role=robot.role,
                    encoders=frame.encoders[i],
                    accel=frame.accel[i],
                    gps=frame.gps[i],
                    ir=frame.ir[i],
                    ring=frame.ring[i],
                    inbox=inboxes[i],
                    goal=goal,
                    range_bearing=pings[i],
                ),
            )
            for i, robot in enumerate(self.world.robots)
        ]
        return self._observed

    def decide(
        self,
        observations: Sequence[Observation | None],
        external: Mapping[str, AgentOutput] | None = None,
    ) -> list[AgentOutput]:
        """Every robot's output for these observations (world order): its agent's tick, timed
        by the budget, or for a robot named in ``external`` the output given there (its own
        agent does not tick); a removed robot (observation None) outputs nothing. Robots that
        run as one batch tick together (the same outputs as ticking one by one)."""
        self._live("decide")
        external = external or {}
        if len(observations) != len(self.names):
            raise ValueError(
                f"decide() needs {len(self.names)} observations, got {len(observations)}"
            )
        unknown = sorted(set(external) - set(self.names))
        if unknown:
            raise ValueError(f"decide(external=...) names no robot of the world: {unknown}")
        batched = tick_batches(self.batches, observations, external, self.budget)
        outputs = []
        for i, (name, agent, obs) in enumerate(
            zip(self.names, self.agents, observations, strict=True)
        ):
            if obs is None:  # removed: no firmware runs
                outputs.append(_REMOVED)
            elif name in external:
                outputs.append(external[name])
            elif i in batched:
                outputs.append(batched[i])
            else:
                outputs.append(self.budget.measure(name, _bind(agent, obs)))
        return outputs

    def act(self, outputs: Sequence[AgentOutput]) -> None:
        """Apply one output per robot (world order): wheel commands (through the world's
        faults), radio broadcasts, status; record the tick, then step physics one control
        period. Observes first if the program has not (sensors keep their once-per-tick
        rhythm)."""
        engine = self._live("act")
        if len(outputs) != len(self.names):
            raise ValueError(f"act() needs {len(self.names)} outputs, got {len(outputs)}")
        self.observe()
        truth = self._truth
        left, right = self.faults.wheels(
            np.array([o.command.left for o in outputs]),
            np.array([o.command.right for o in outputs]),
            truth.wheel_angles,
            self.t,
        )
        engine.apply_commands(
            [
                type(o.command)(float(lw), float(rw))
                for o, lw, rw in zip(outputs, left, right, strict=True)
            ]
        )
        for i, out in enumerate(outputs):
            self.status[self.names[i]] = out.status
            for warning in out.warnings:
                self.warnings.setdefault(f"{self.names[i]}: {warning}")
        self._failed = "failed" in self.status.values()
        senders = [
            i
            for i, out in enumerate(outputs)
            if out.broadcast is not None and self.faults.can_send(i)
        ]
        payloads = [outputs[i].broadcast for i in senders]
        self.radio.send_all(self.tick, self.t, senders, payloads, truth.xy)
        self.recorder.record(self.t, truth, list(outputs), engine.moving_obstacle_positions())
        engine.step_control_period()
        self.tick += 1
        self.t = self.tick * self.control_dt
        self._observed = None
        self._truth = engine.truth()  # read once per tick: this tick's end, the next's start
        self.recorder.contacts(self.t, engine.new_contacts(), self._truth)

    def step_arrays(self) -> BatchTick:
        """One control tick as :meth:`step` runs it, passing arrays over robots instead of one
        Observation and one AgentOutput per robot (the same readings, the same firmware, the
        same trajectory to the bit); only where :attr:`arrays` says it can stand for
        :meth:`step`. Returns the tick's commanded wheels, estimates and modes (world order).
        """
        engine = self.engine
        assert engine is not None and self.arrays and self._observed is None
        self.faults.begin_tick(self.t)
        frame = self.sensors.read_arrays(self._truth, self.t)
        self.recorder.scan_rows(frame.ring_due, frame.ring_ranges)
        if not self.radio.idle:  # nothing a batch sends; kept for its clock all the same
            self.radio.deliver(self.tick)
        n = len(self.names)
        wheels, estimates = np.zeros((n, 2)), np.full((n, 3), np.nan)
        parts: list[tuple[np.ndarray, ModeRows]] = []
        goal = self.world.goal.position if self.world.goal else None
        for batch in self.batches:
            rows = batch.rows_index
            # Rows are in world order: a batch of every robot takes the frame as it is.
            pick = _whole if len(rows) == n else partial(np.take, indices=rows, axis=0)
            obs = BatchObservation(
                t=self.t,
                dt=self.control_dt,
                ticks=pick(frame.ticks),
                ticks_per_rev=pick(frame.ticks_per_rev),
                gps=pick(frame.gps),
                ring_due=pick(frame.ring_due),
                ring_ranges=pick(frame.ring_ranges),
                ring_hits=pick(frame.ring_hits),
                ring_angles=frame.ring_angles,
                goal=goal,
                ir_due=pick(frame.ir_due),
                ir_ranges=pick(frame.ir_ranges),
                ir_hits=pick(frame.ir_hits),
            )
            out = self.budget.measure_batch(batch.rows_index, partial(batch.stack.tick, obs))
            parts.append((rows, ModeRows.of(out.modes)))
            if len(rows) == n:
                wheels, estimates = np.array(out.wheels, float), np.array(out.estimates, float)
            else:
                wheels[rows], estimates[rows] = out.wheels, out.estimates
        modes = ModeRows.join(parts, n)
        left, right = self.faults.wheels(wheels[:, 0], wheels[:, 1])
        engine.set_wheel_speeds(left, right)  # type: ignore[attr-defined]
        moving = engine.moving_obstacle_positions()
        self.recorder.record_arrays(self.t, self._truth, estimates, wheels, modes, moving)
        engine.step_control_period()
        self.tick += 1
        self.t = self.tick * self.control_dt
        self._truth = engine.truth()
        self.recorder.contacts(self.t, engine.new_contacts(), self._truth)
        return BatchTick(wheels, estimates, modes.names[modes.index])

    def step(self) -> list[AgentOutput]:
        """One control tick: observe all robots, let all agents think, act (step physics)."""
        outputs = self.decide(self.observe())
        self.act(outputs)
        return outputs

    def _ring_rays(self) -> list[int] | None:
        """Rays per robot for the recorder's ring log, or None when the world logs no rays."""
        if not self.world.render.records_rays(len(self.world.robots)):
            return None
        suites = [self.world.sensors_for(r.role) for r in self.world.robots]
        return [0 if s.ring is None else len(ring_yaws(s.ring)) for s in suites]

    def _pings_heard(self, heard: list[tuple[RangeBearing, ...]]) -> list[tuple[RangeBearing, ...]]:
        """Range-and-bearing pings less those of robots whose radio is off (blackout, removed),
        which also hear nothing."""
        silent = {self.names[i] for i in range(len(self.names)) if not self.faults.can_send(i)}
        if not silent:
            return heard
        return [
            () if self.names[i] in silent else tuple(p for p in pings if p.id not in silent)
            for i, pings in enumerate(heard)
        ]

    def stop_reason(self) -> str | None:
        """Why the run should end now, or None to go on."""
        if not (np.isfinite(self._truth.xy).all() and np.isfinite(self._truth.yaw).all()):
            return NON_FINITE  # the physics blew up: nothing after this tick means anything
        if self.t >= self.world.sim.duration_s - 1e-9:
            return "duration"
        if self._failed:
            return "agent_failed"
        xy = self._truth.xy
        if self.world.sim.stop == "leader_at_goal" and self._team_goals:
            there = [np.hypot(*(xy[i] - goal)) <= tol for i, goal, tol in self._team_goals]
            return "leader_at_goal" if all(there) else None
        goal = self.world.goal
        if goal is None or self.world.sim.stop == "duration":
            return None
        gx, gy = goal.position
        at_goal = np.hypot(xy[:, 0] - gx, xy[:, 1] - gy) <= goal.tolerance
        if self.world.sim.stop == "leader_at_goal" and self._leader is not None:
            return "leader_at_goal" if at_goal[self._leader] else None
        if self.world.sim.stop == "any_at_goal":
            return "any_at_goal" if bool(np.any(at_goal)) else None
        return "all_at_goal" if bool(np.all(at_goal)) else None

    def run(self, progress: Callable[[float, float], None] | None = None) -> RunResult:
        """Step until the stop condition; Ctrl-C ends the run early but keeps its results."""
        self._live("run")
        start = time.perf_counter()
        interrupted = False
        reason = None
        # The world, agents and engine live for the whole run: keep the garbage collector off
        # them (its full passes would otherwise walk every robot's objects again and again).
        gc.freeze()
        try:
            while reason is None:
                if self.arrays:
                    self.step_arrays()
                else:
                    self.step()
                reason = self.stop_reason()
                if progress is not None:
                    progress(self.t, time.perf_counter() - start)
        except KeyboardInterrupt:
            interrupted = True
            reason = "interrupted"
            interrupts.note_caught()  # a caller running many simulations stops after this one
        finally:
            gc.unfreeze()
        wall = time.perf_counter() - start
        self.budget.close()
        assert self.engine is not None
        # Log the state the run ended in, so metrics see the last tick's outcome too.
        final = [AgentOutput(WheelCommand(0.0, 0.0), mode="end")] * len(self.names)
        self.recorder.record(self.t, self._truth, final, self.engine.moving_obstacle_positions())
        return RunResult(
            world=self.world,
            seed=self.seed,
            trajectory=self.recorder.trajectory(),
            budgets={n: b.summary() for n, b in self.budget.per_agent.items()},
            completed=not interrupted and reason != NON_FINITE,
            interrupted=interrupted,
            stop_reason=reason,
            sim_time_s=self.t,
            wall_time_s=wall,
            agent_status=dict(self.status),
            radio={"sent": self.radio.sent, "dropped": self.radio.dropped},
            warnings=tuple(self.warnings),
        )

    def _live(self, call: str) -> Engine:
        """The engine, or :class:`SimulationClosed` when close() has released it."""
        if self.engine is None:
            raise SimulationClosed(
                f"{call}() on a closed Simulation of world '{self.world.name}': "
                "reset(seed) rebuilds it, or make a new Simulation"
            )
        return self.engine

    def close(self) -> None:
        """Release the physics client (idempotent)."""
        if self.engine is not None:
            self.engine.close()
            self.engine = None

    def __enter__(self) -> Simulation:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()


_REMOVED = AgentOutput(WheelCommand(0.0, 0.0), mode="removed", status="removed")


def _whole(values: np.ndarray) -> np.ndarray:
    return values


def _bind(agent: Agent, obs: Observation) -> Callable[[], AgentOutput]:
    return lambda: agent.tick(obs)
