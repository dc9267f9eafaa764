"""lfbullet.sim: the pybullet backend — the only package that imports pybullet (DESIGN §2).

pybullet writes a "pybullet build time" banner to stderr when it is first imported; it is loaded
here once with stderr silenced, so that a command's error output stays the one line it meant.
"""

import os
import sys


def _import_pybullet_quietly() -> None:
    sys.stderr.flush()
    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        import pybullet  # noqa: F401  (cached in sys.modules for the modules of this package)
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


_import_pybullet_quietly()
