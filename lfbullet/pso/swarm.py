"""The swarm core every optimisation in lfbullet uses (docs/algorithms.md §1–3.1).

One :class:`Swarm` holds positions, velocities, personal bests and neighbourhood bests as
preallocated (particles × dims) arrays and updates them with in-place numpy ufuncs only, so its
memory is fixed over any number of iterations and one iteration of 30 particles in 2-D costs a
few microseconds (it runs inside a 20 Hz control tick). Minimisation; a fitness takes an (n, d)
array and returns (n,). The variants (:mod:`lfbullet.pso.variants`) only supply the
coefficients of the shared update.

Expensive fitness goes through ``ask()`` / ``tell()``; ``step(k)`` is k ask/tell rounds, so both
give identical results for the same seed. Round 0 evaluates the initial swarm; every later round
first moves the swarm (one *iteration*, schedules at s = t/T with T = ``budget``) and then
evaluates it. Extra rows may follow the n particle rows of ``ask()``: the personal bests (when
noise-resistant, §3.1, or after a landscape change) and the current best (change detection).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from lfbullet.pso.variants import Variant

Fitness = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True, slots=True)
class SwarmStats:
    """State of a swarm after a step: best value and position, spread, cost so far."""

    best_value: float
    best_position: np.ndarray
    diversity: float
    """Mean distance of the particles to their centroid over the box diagonal (§1.3)."""
    iterations: int
    evaluations: int
    reinits: int
    """Re-initialisation events (each moves a fraction of the swarm, never the best particle)."""
    changes: int
    """Landscape changes detected by re-evaluating the best position."""


class Swarm:
    """A particle swarm over a box; see the module docstring for the ask/tell protocol."""

    def __init__(
        self,
        variant: Variant,
        lower: np.ndarray,
        upper: np.ndarray,
        n_particles: int,
        rng: np.random.Generator,
        *,
        budget: int = 1000,
        topology: Literal["global", "ring"] = "global",
        neighbours: int = 1,
        bounds: Literal["clip", "reflect"] = "clip",
        noise_resistant: bool = False,
        fitness: Fitness | None = None,
    ) -> None:
        lo = np.array(lower, dtype=float).ravel()
        if lo.shape != np.shape(np.ravel(upper)) or n_particles < 2 or budget < 1:
            raise ValueError("need matching bounds, n_particles >= 2 and budget >= 1")
        if topology not in ("global", "ring") or bounds not in ("clip", "reflect"):
            raise ValueError(f"unknown topology {topology!r} or bounds policy {bounds!r}")
        n, d = n_particles, lo.size
        self.variant, self.rng, self.fitness = variant, rng, fitness
        self.n, self.d, self.budget = n, d, int(budget)
        self.topology, self.bounds_policy, self.noise_resistant = topology, bounds, noise_resistant
        self._detect = variant.reinit is not None and variant.reinit.on_change
        # Box and clamp, re-set in place by set_bounds().
        self.lower, self.upper = lo, np.empty(d)
        self._width, self._width2 = np.empty(d), np.empty(d)
        self._vmax = np.empty(d)
        # Full (n, d) copies: same-shape ufuncs are ~3x faster than row broadcasts at this size.
        self._lo_full, self._hi_full = np.empty((n, d)), np.empty((n, d))
        self._vmax_full, self._nvmax_full = np.empty((n, d)), np.empty((n, d))
        # Evaluation rows: particles, then optional pbest rows, then an optional best row.
        self._eval = np.empty((2 * n + 1, d))
        self.x = self._eval[:n]
        self.v = np.zeros((n, d))
        self.pbest, self.pbest_f = np.empty((n, d)), np.full(n, np.inf)
        self._pbest_count = np.zeros(n)
        self.gbest, self.gbest_f, self.gbest_index = np.empty(d), np.inf, 0
        self._r, self._t = np.empty((2, n, d)), np.empty((2, n, d))
        self._t0, self._t1 = self._t[0], self._t[1]
        self._coef = np.ones((2, n, d))
        self._coef_set = (np.nan, np.nan)
        self._mask = np.empty(n, dtype=bool)
        self._mask_col = self._mask[:, None]
        self._mask2, self._mask2b = np.empty((n, d), dtype=bool), np.empty((n, d), dtype=bool)
        self._rbuf = np.empty((n, d))
        if topology == "ring":
            offsets = np.arange(-neighbours, neighbours + 1)
            self._nbr = (np.arange(n)[:, None] + offsets[None, :]) % n
            self._nbr_flat = self._nbr.ravel()
            self._nbr_f = np.empty(self._nbr.shape)
            self._nbr_k = np.empty(n, dtype=np.intp)
            self._nbr_row = np.arange(n, dtype=np.intp) * self._nbr.shape[1]
            self._nbr_idx = np.empty(n, dtype=np.intp)
            self.nbest = np.empty((n, d))
            self._attractor = self.nbest
        else:
            self._attractor = np.empty((n, d))
        self._views: dict[int, np.ndarray] = {}
        self.iteration = self.rounds = self.evaluations = self.reinits = self.changes = 0
        self._started = self._reeval = self._reinit_pending = False
        self._asked = (0, False, False)
        self._stag, self._stag_ref = 0, np.inf
        self._coeffs = variant.coefficients(0.0)
        self.set_bounds(lo, upper)
        self._randomise(np.arange(n))

    # -- box -------------------------------------------------------------------------------
    def set_bounds(self, lower: np.ndarray, upper: np.ndarray) -> None:
        """Re-set the search box in place (cheap; called every tick by on-board planners).

        Particles, personal bests and the best position are clipped into the new box; if any
        personal best moved, the next ask() re-evaluates them (their values are stale).
        """
        np.copyto(self.lower, lower)
        np.copyto(self.upper, upper)
        np.subtract(self.upper, self.lower, out=self._width)
        if np.any(self._width <= 0.0):
            raise ValueError("upper must exceed lower in every dimension")
        np.multiply(self._width, 2.0, out=self._width2)
        frac = self.variant.vmax_frac
        if frac is None:
            self._vmax.fill(np.inf)
        else:
            np.multiply(self._width, frac, out=self._vmax)
        np.copyto(self._lo_full, self.lower)
        np.copyto(self._hi_full, self.upper)
        np.copyto(self._vmax_full, self._vmax)
        np.negative(self._vmax_full, out=self._nvmax_full)
        if not self._started:
            return
        self._clip(self.x)
        before = self.pbest.copy()
        self._clip(self.pbest)
        self._clip(self.gbest)
        if self.topology == "global":
            np.copyto(self._attractor, self.gbest)
        if not np.array_equal(before, self.pbest):
            self._reeval = True

    def notify_change(self, *, restart_schedule: bool = False) -> None:
        """The fitness landscape changed: re-evaluate personal bests next round and apply the
        variant's change response (re-initialise part of the swarm, never its best particle)."""
        if not self._started:
            return
        self._reeval = True
        if self.variant.reinit is not None and self.variant.reinit.on_change:
            self._reinit_pending = True
        if restart_schedule:
            self.iteration = 0

    def _clip(self, a: np.ndarray) -> None:
        full = a.shape == self._lo_full.shape
        np.minimum(a, self._hi_full if full else self.upper, out=a)
        np.maximum(a, self._lo_full if full else self.lower, out=a)

    def _randomise(self, idx: np.ndarray) -> None:
        """Uniform positions in the box and velocities in [−vmax, vmax] (0 without a clamp)."""
        k = idx.size
        buf = self._rbuf[:k]
        self.rng.random(out=buf)
        self.x[idx] = self.lower + buf * self._width
        if self.variant.vmax_frac is None:
            self.v[idx] = 0.0
        else:
            self.rng.random(out=buf)
            self.v[idx] = (2.0 * buf - 1.0) * self._vmax

    # -- one iteration ---------------------------------------------------------------------
    def _move(self) -> None:
        """v ← a·v + b1 r1 (p − x) + b2 r2 (g − x), clamp, x ← x + v, bounds policy."""
        x, v, r, t = self.x, self.v, self._r, self._t
        if self.variant.time_varying:
            self._coeffs = self.variant.coefficients(min(self.iteration / self.budget, 1.0))
        a, b1, b2 = self._coeffs
        if self.variant.gaussian:
            self.rng.standard_normal(out=r)
            np.abs(r, out=r)
        else:
            self.rng.random(out=r)
        if b1 != 1.0 or b2 != 1.0:
            if self._coef_set != (b1, b2):
                self._coef[0].fill(b1)
                self._coef[1].fill(b2)
                self._coef_set = (b1, b2)
            np.multiply(r, self._coef, out=r)
        np.subtract(self.pbest, x, out=self._t0)
        np.subtract(self._attractor, x, out=self._t1)
        np.multiply(t, r, out=t)
        if a == 0.0:
            np.add(self._t0, self._t1, out=v)
        else:
            if a != 1.0:
                np.multiply(v, a, out=v)
            np.add(v, self._t0, out=v)
            np.add(v, self._t1, out=v)
        if self.variant.vmax_frac is not None:
            np.minimum(v, self._vmax_full, out=v)
            np.maximum(v, self._nvmax_full, out=v)
        np.add(x, v, out=x)
        if self.bounds_policy == "clip":
            self._clip(x)
        else:
            self._reflect()
        self.iteration += 1

    def _reflect(self) -> None:
        """Mirror positions back into the box (any overshoot) and reverse those velocities."""
        x, m2 = self.x, self._mask2
        np.less(x, self._lo_full, out=m2)
        np.logical_or(m2, np.greater(x, self._hi_full, out=self._mask2b), out=m2)
        # Triangle wave of period 2W: lo + W − |((x − lo) mod 2W) − W|.
        np.subtract(x, self._lo_full, out=x)
        np.mod(x, self._width2, out=x)
        np.subtract(x, self._width, out=x)
        np.abs(x, out=x)
        np.subtract(self._hi_full, x, out=x)
        np.negative(self.v, out=self.v, where=m2)

    def _apply_reinit(self) -> None:
        """Re-initialise a fraction of the particles, never the best (docs/algorithms.md §1.3)."""
        spec = self.variant.reinit
        assert spec is not None  # only variants with a re-initialisation rule get here
        k = max(1, round(spec.fraction * (self.n - 1)))
        idx = self.rng.choice(self.n - 1, size=k, replace=False)
        idx[idx >= self.gbest_index] += 1
        self._randomise(idx)
        self.pbest[idx] = self.x[idx]
        self.pbest_f[idx] = np.inf
        self._pbest_count[idx] = 0.0
        self.reinits += 1
        self._reinit_pending = False

    # -- ask / tell ------------------------------------------------------------------------
    @property
    def max_rows(self) -> int:
        """The most rows ask() returns: the particles, their personal bests and the best."""
        return len(self._eval)

    def ask(self) -> np.ndarray:
        """Positions to evaluate (read-only view): n particle rows, then any extra rows."""
        n = self.n
        m, with_pbest, with_best = n, False, False
        if self._started:
            self._move()
            if self._reinit_pending:
                self._apply_reinit()
            if self.noise_resistant or self._reeval:
                self._eval[n : 2 * n] = self.pbest
                m, with_pbest = 2 * n, True
            if self._detect:
                self._eval[m] = self.gbest
                m, with_best = m + 1, True
        self._asked = (m, with_pbest, with_best)
        view = self._views.get(m)
        if view is None:
            view = self._eval[:m].view()
            view.flags.writeable = False
            self._views[m] = view
        return view

    def tell(self, fitness: np.ndarray) -> None:
        """Fitness of the rows last returned by ask(), shape (len(ask()),)."""
        f = np.asarray(fitness, dtype=float)
        m, with_pbest, with_best = self._asked
        if f.shape != (m,) or m == 0:
            raise ValueError(f"tell() expects shape ({m},) after ask(), got {f.shape}")
        n = self.n
        fx = f[:n]
        changed = False
        if not self._started:
            self.pbest[:] = self.x
            self.pbest_f[:] = fx
            self._pbest_count.fill(1.0)
            self._started = True
        else:
            if with_best:  # asked only when the variant detects changes (it has a reinit rule)
                ref, spec = self.gbest_f, self.variant.reinit
                assert spec is not None
                changed = bool(abs(f[m - 1] - ref) > spec.change_tol * max(1, abs(ref)))
            if with_pbest:
                self._update_pbest_values(f[n : 2 * n])
            mask = np.less(fx, self.pbest_f, out=self._mask)
            np.copyto(self.pbest_f, fx, where=mask)
            np.copyto(self.pbest, self.x, where=self._mask_col)
            if self.noise_resistant:
                np.copyto(self._pbest_count, 1.0, where=mask)
        i = int(self.pbest_f.argmin())
        best = float(self.pbest_f[i])
        if i != self.gbest_index or best != self.gbest_f or with_pbest or changed:
            self.gbest_index, self.gbest_f = i, best
            self.gbest[:] = self.pbest[i]
            if self.topology == "global":
                np.copyto(self._attractor, self.gbest)
        if self.topology == "ring":
            self._update_ring()
        self._asked = (0, False, False)
        self.rounds += 1
        self.evaluations += m
        if self.variant.reinit is not None:
            self._track_stagnation(changed)

    def _update_pbest_values(self, fp: np.ndarray) -> None:
        """Replace stale pbest values, or average re-evaluations in (noise-resistant, §3.1)."""
        if self._reeval or not self.noise_resistant:
            self.pbest_f[:] = fp
            self._pbest_count.fill(1.0)
            self._reeval = False
            return
        c = self._pbest_count
        fresh = c == 0.0
        with np.errstate(invalid="ignore"):
            self.pbest_f[:] = (c * self.pbest_f + fp) / (c + 1.0)
        np.copyto(self.pbest_f, fp, where=fresh)
        c += 1.0

    def _update_ring(self) -> None:
        """nbest_i = pbest of argmin over {i−nb, …, i+nb} (Li & Chen 2005 eq 7)."""
        np.take(self.pbest_f, self._nbr, out=self._nbr_f)
        np.argmin(self._nbr_f, axis=1, out=self._nbr_k)
        np.add(self._nbr_k, self._nbr_row, out=self._nbr_k)
        np.take(self._nbr_flat, self._nbr_k, out=self._nbr_idx)
        np.take(self.pbest, self._nbr_idx, axis=0, out=self.nbest)

    def _track_stagnation(self, changed: bool) -> None:
        spec = self.variant.reinit
        assert spec is not None  # called only for variants with a re-initialisation rule
        if changed:
            self.changes += 1
            self._reeval = True
            self._reinit_pending = True
            self._stag, self._stag_ref = 0, np.inf
            return
        ref = self._stag_ref
        if not np.isfinite(ref) or self.gbest_f < ref - spec.tol * max(1.0, abs(ref)):
            self._stag, self._stag_ref = 0, self.gbest_f
            return
        self._stag += 1
        if self._stag >= spec.stagnation_iters:
            self._reinit_pending = True
            self._stag = 0

    # -- driving ---------------------------------------------------------------------------
    def step(self, k: int = 1, fitness: Fitness | None = None) -> SwarmStats:
        """Run k ask/tell rounds with ``fitness`` (default: the one given at construction)."""
        f = fitness if fitness is not None else self.fitness
        if f is None:
            raise ValueError("step() needs a fitness function")
        for _ in range(k):
            self.tell(f(self.ask()))
        return self.stats()

    # -- checkpoints ------------------------------------------------------------------------
    _ARRAYS = ("x", "v", "pbest", "pbest_f", "_pbest_count", "gbest")
    _SCALARS = (
        "gbest_f",
        "gbest_index",
        "iteration",
        "rounds",
        "evaluations",
        "reinits",
        "changes",
        "_started",
        "_reeval",
        "_reinit_pending",
        "_stag",
        "_stag_ref",
    )

    def state(self) -> dict[str, Any]:
        """The whole swarm between a tell() and the next ask(), as plain data (lists, numbers,
        the RNG state): :meth:`restore` on a swarm built with the same arguments continues
        exactly as this one would."""
        if self._asked[0]:
            raise RuntimeError("state() between ask() and tell(): finish the round first")
        out: dict[str, Any] = {k: getattr(self, k).tolist() for k in self._ARRAYS}
        out.update({k: getattr(self, k) for k in self._SCALARS})
        out["rng"] = self.rng.bit_generator.state
        return out

    def restore(self, state: dict[str, Any]) -> None:
        """Load a :meth:`state` (in place: the arrays keep their shared buffers)."""
        for k in self._ARRAYS:
            np.copyto(getattr(self, k), np.asarray(state[k], dtype=float))
        for k in self._SCALARS:
            setattr(self, k, type(getattr(self, k))(state[k]))
        self.rng.bit_generator.state = state["rng"]
        if self.topology == "global":
            np.copyto(self._attractor, self.gbest)
        elif self._started:
            self._update_ring()

    def stats(self) -> SwarmStats:
        centred = self.x - self.x.mean(axis=0)
        spread = float(np.sqrt((centred * centred).sum(axis=1)).mean())
        return SwarmStats(
            best_value=self.gbest_f,
            best_position=self.gbest.copy(),
            diversity=spread / float(np.sqrt((self._width * self._width).sum())),
            iterations=self.iteration,
            evaluations=self.evaluations,
            reinits=self.reinits,
            changes=self.changes,
        )
