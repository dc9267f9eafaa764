"""WorldError: every problem with a world file, reported on one line as ``file: field: message``."""

from __future__ import annotations


class WorldError(ValueError):
    """A world file (or an override applied to it) is invalid.

    ``str()`` is one line, ``<source>: <field path>: <message>``, e.g.
    ``worlds/x.yaml: robots[1].pose: overlaps obstacles[0]``; the CLI prints it and exits 2.
    ``where`` is a field path (``robots[1].pose``) or a position (``line 3, column 5``), and may
    be empty for problems with the file as a whole.
    """

    def __init__(self, where: str, message: str, source: str = "") -> None:
        self.where = where
        self.message = " ".join(str(message).split())  # one line, whatever the cause said
        self.source = source
        super().__init__(str(self))

    def __str__(self) -> str:
        parts = [self.source, self.where, self.message]
        return one_line(": ".join(p for p in parts if p))

    def in_source(self, source: str) -> WorldError:
        """The same error attributed to ``source`` (the loader knows the file, checks do not)."""
        return WorldError(self.where, self.message, source)


def one_line(text: str) -> str:
    """``text`` safe to print on a terminal: line breaks, tabs and every other control character
    (an ANSI escape in a name, a newline in a file name) shown escaped, as ``\\n`` or ``\\x1b``."""
    if text.isprintable():
        return text
    return "".join(
        ch if ch.isprintable() else ch.encode("unicode_escape").decode("ascii") for ch in text
    )
