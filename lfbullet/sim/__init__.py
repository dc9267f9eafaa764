"""lfbullet.sim: the physics engines behind one interface (:mod:`lfbullet.sim.interface`).

``dynamic`` runs pybullet (wheels, contacts, friction); ``kinematic`` integrates every robot in
numpy with exact plan-view collisions. Only the dynamic engine's modules import pybullet (through
:mod:`lfbullet.sim.pybullet_quiet`), so importing this package or the kinematic engine does not.
"""
