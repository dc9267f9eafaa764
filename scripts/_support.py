"""What every script under scripts/ shares: its argument parser and argument types, and how it
ends on Ctrl-C or SIGTERM.

The promise of README "Exit codes", for scripts: a bad option is one line and exit 2 (the
parser's error, no usage block); NaN, infinite, zero or absurd durations and counts are bad
options (``--duration nan`` would run forever, ``--seeds 10**9`` would allocate before any
work); Ctrl-C or SIGTERM ends the script with exit 130 and one line, no traceback, keeping what
it wrote — also in the first seconds, while numpy, pybullet and lfbullet import.

This module uses the standard library only, because a script imports it before lfbullet::

    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from scripts._support import count, exit_on_interrupt, run, script_parser, seconds

    exit_on_interrupt(__name__)  # before the slow imports

    from lfbullet.studies import swarm  # noqa: E402
    ...
    if __name__ == "__main__":
        run(main)
"""

from __future__ import annotations

import os
import signal
import sys

EXIT_USAGE = 2
EXIT_INTERRUPTED = 130  # the shell's convention for a process ended by SIGINT (128 + 2)


def _program() -> str:
    return os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else "script"


def say(line: str) -> None:
    """One line on stderr, ``<script>: <line>``, as every script reports what went wrong."""
    try:
        sys.stderr.write(f"{_program()}: {line}\n")
        sys.stderr.flush()
    except (OSError, ValueError):  # stderr closed: the exit code still says it
        pass


_interrupted = False  # a Ctrl-C / SIGTERM arrived (a simulation may have caught it: see run())


def _raise_interrupt(signum, frame) -> None:  # type: ignore[no-untyped-def]
    """Ctrl-C and SIGTERM: a KeyboardInterrupt, so ``finally`` blocks run and what the script
    wrote is kept (or completed, as a tuner's checkpoint is); a second one ends it at once."""
    global _interrupted
    if _interrupted:
        _exit_now(signum, frame)
    _interrupted = True
    raise KeyboardInterrupt


def _exit_now(signum, frame) -> None:  # type: ignore[no-untyped-def]
    """A second Ctrl-C / SIGTERM while the script is already stopping: out at once."""
    os._exit(EXIT_INTERRUPTED)


def _from_interrupt(error: BaseException) -> bool:
    """Whether ``error`` is a Ctrl-C / SIGTERM: a KeyboardInterrupt, or whatever it became on
    its way out (a C extension that is importing turns it into ``ImportError: initialization
    failed`` with the KeyboardInterrupt as its cause), or any error once one arrived."""
    seen: BaseException | None = error
    while seen is not None:
        if isinstance(seen, KeyboardInterrupt):
            return True
        seen = seen.__cause__ or seen.__context__
    return _interrupted


def _unraisablehook(unraisable) -> None:  # type: ignore[no-untyped-def]
    """An interrupt raised where Python cannot pass it on (an import lock's weakref callback,
    a ``__del__``): nothing printed, since ``_interrupted`` is set and the script stops on it
    as soon as it can; anything else as Python reports it."""
    if isinstance(unraisable.exc_value, KeyboardInterrupt):
        return
    sys.__unraisablehook__(unraisable)


def _excepthook(kind, value, tb) -> None:  # type: ignore[no-untyped-def]
    """An interrupt nothing caught (Ctrl-C while modules import, before ``run``): one line and
    exit 130 (nothing was written yet); anything else as Python reports it."""
    if _from_interrupt(value):
        say("interrupted")
        os._exit(EXIT_INTERRUPTED)
    sys.__excepthook__(kind, value, tb)


def exit_on_interrupt(module_name: str) -> None:
    """Make Ctrl-C and SIGTERM end this script with exit 130 and one line, from now on —
    call it first thing, before the slow imports. Does nothing unless ``module_name`` is
    ``"__main__"`` (a test that loads a script to call its main keeps its own handlers)."""
    if module_name != "__main__":
        return
    signal.signal(signal.SIGTERM, _raise_interrupt)
    if signal.getsignal(signal.SIGINT) is not signal.SIG_IGN:  # a background job keeps ignoring
        signal.signal(signal.SIGINT, _raise_interrupt)
    sys.excepthook = _excepthook
    sys.unraisablehook = _unraisablehook


def _started_as_a_script() -> bool:
    """Whether the running program is a script of this folder (not a test importing one)."""
    main_file = getattr(sys.modules.get("__main__"), "__file__", None) or ""
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.dirname(os.path.abspath(main_file)) == here


# At once, before this module's own imports: the window a Ctrl-C lands in unhandled is only
# the interpreter's start and the script's first lines.
if _started_as_a_script():
    exit_on_interrupt("__main__")

import argparse  # noqa: E402
import math  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import NoReturn  # noqa: E402

MAX_COUNT = 100_000  # seeds, runs, particles, iterations: far above any study, far below a hang
MAX_SECONDS = 1e6  # about 11.6 days of simulated time


def _usage_errors() -> tuple[type[BaseException], ...]:
    """lfbullet's one-line bad-input errors, once lfbullet is imported (never imports it)."""
    errors: list[type[BaseException]] = []
    for module, name in (
        ("lfbullet.world.errors", "WorldError"),
        ("lfbullet.system.ray_cluster", "RayClusterError"),
        ("lfbullet.system.run_lock", "RunDirBusy"),
    ):
        loaded = sys.modules.get(module)
        if loaded is not None and hasattr(loaded, name):
            errors.append(getattr(loaded, name))
    return tuple(errors)


def run(main: Callable[[], int | None]) -> NoReturn:
    """``sys.exit(main())``, ending as the README promises: Ctrl-C or SIGTERM → ``interrupted``
    and exit 130; a bad world file, an unreachable Ray cluster or a busy output folder that
    ``main`` did not report itself → one line and exit 2; stdout closed early (``| head``) →
    exit 0."""
    try:
        if _interrupted:  # arrived where it could not be raised (see _unraisablehook)
            raise KeyboardInterrupt
        code = main()
        if _interrupted:  # a simulation ended early on it and the study went on to its end
            raise KeyboardInterrupt
    except BrokenPipeError:
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - keep interpreter shutdown quiet
        code = 0
    except BaseException as error:  # noqa: BLE001 - sorted into interrupt, bad input, the rest
        if _from_interrupt(error):
            signal.signal(signal.SIGINT, _exit_now)
            signal.signal(signal.SIGTERM, _exit_now)
            say("interrupted (what was written is kept)")
            code = EXIT_INTERRUPTED
        elif isinstance(error, _usage_errors()):
            say(" ".join(str(error).split()))
            code = EXIT_USAGE
        else:
            raise
    sys.exit(code)


def script_parser(description: str, prog: str | None = None) -> argparse.ArgumentParser:
    """The parser of a script: lfbullet's own (:class:`lfbullet.system.arguments.ArgumentParser`,
    one-line errors and exit 2, as the ``lfbullet`` command), its ``--help`` from
    ``description``. Imported here, when main() runs: by then the interrupt handling is set."""
    from lfbullet.system.arguments import ArgumentParser

    return ArgumentParser(description=description, prog=prog)


def count(least: int = 1, most: int = MAX_COUNT) -> Callable[[str], int]:
    """An argparse type: a whole number in [least, most] (seeds, runs, particles, iterations).
    ``nan``, ``inf``, ``1.5``, ``0`` (for least 1) and ``10**9`` are usage errors."""

    def parse(text: str) -> int:
        try:
            value = int(text.strip())
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        if value < least:
            raise argparse.ArgumentTypeError(f"must be at least {least}, got {value}")
        if value > most:
            raise argparse.ArgumentTypeError(f"must be at most {most}, got {value}")
        return value

    parse.__name__ = "count"  # argparse names the type in "invalid count value"
    return parse


def output_dir(text: str) -> Path:
    """An argparse type: a folder to write into (made if missing); an existing file there is a
    usage error before any work, not a FileExistsError traceback after the runs."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} exists and is not a folder")
    return path


def output_file(text: str) -> Path:
    """An argparse type: a file to write (its folder made if missing); an existing folder of
    that name is a usage error before any work."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a folder; give the file to write")
    return path


def seconds(most: float = MAX_SECONDS) -> Callable[[str], float]:
    """An argparse type: a finite duration in seconds, > 0 and at most ``most``. ``nan`` (which
    compares false with every bound and so ran forever), ``inf``, ``0`` and ``-1`` are usage
    errors."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected seconds, got {text!r}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"expected a finite number of seconds, got {text!r}")
        if value <= 0:
            raise argparse.ArgumentTypeError(f"must be more than 0 s, got {value:g}")
        if value > most:
            raise argparse.ArgumentTypeError(f"must be at most {most:g} s, got {value:g}")
        return value

    parse.__name__ = "seconds"
    return parse
