"""The command-line parser every lfbullet command and script uses: argparse's, with errors on
one line and exit code 2, like a bad world file (``tune.py: --seeds: invalid int value: 'x'
(tune.py --help for usage)``), instead of argparse's usage block."""

from __future__ import annotations

import argparse
import re
from typing import NoReturn

_ARGUMENT = re.compile(r"^argument (\S+?)(?:/\S+)?: ")


class ArgumentParser(argparse.ArgumentParser):
    """:class:`argparse.ArgumentParser` whose :meth:`error` prints one line and exits 2.

    Sub-command parsers made with ``add_subparsers`` are of this class too."""

    def error(self, message: str) -> NoReturn:
        text = _ARGUMENT.sub(r"\1: ", " ".join(message.split()))
        text = "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in text)
        self.exit(2, f"{self.prog}: {text} ({self.prog} --help for usage)\n")
