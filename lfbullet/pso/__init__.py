"""Particle swarm optimisation: the ask/tell swarm and its variants (OPSO, GPSO, DPSO,
constriction, ring topology), shared by the on-board route planner, the polynomial path planner,
the hybrid stack's online tuner and the off-board tuning of lfbullet.tuning."""
