"""Standard PSO benchmark functions, vectorised over particles: (n, d) -> (n,), minimum 0."""

from __future__ import annotations

import numpy as np


def sphere(x: np.ndarray) -> np.ndarray:
    return (x * x).sum(axis=1)


def rastrigin(x: np.ndarray) -> np.ndarray:
    return 10.0 * x.shape[1] + (x * x - 10.0 * np.cos(2.0 * np.pi * x)).sum(axis=1)


def rosenbrock(x: np.ndarray) -> np.ndarray:
    a, b = x[:, :-1], x[:, 1:]
    return (100.0 * (b - a * a) ** 2 + (1.0 - a) ** 2).sum(axis=1)


def ackley(x: np.ndarray) -> np.ndarray:
    d = x.shape[1]
    r = np.sqrt((x * x).sum(axis=1) / d)
    c = np.cos(2.0 * np.pi * x).sum(axis=1) / d
    return -20.0 * np.exp(-0.2 * r) - np.exp(c) + 20.0 + np.e


FUNCTIONS = {
    "sphere": (sphere, 5.12),
    "rastrigin": (rastrigin, 5.12),
    "rosenbrock": (rosenbrock, 5.0),
    "ackley": (ackley, 32.768),
}
"""Name -> (function, half-width of the symmetric search box)."""
