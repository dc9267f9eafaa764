"""pybullet, imported once with its stderr banner silenced; the dynamic engine's modules use it.

pybullet writes a "pybullet build time" banner to stderr when it is first imported, so a
command's error output would no longer be the one line it meant. Only the modules that really
need pybullet (the dynamic engine, its bodies and robot, the off-screen camera) import this one.
"""

import os
import sys


def _import_pybullet_quietly():
    sys.stderr.flush()
    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        import pybullet

        return pybullet
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


pb = _import_pybullet_quietly()
