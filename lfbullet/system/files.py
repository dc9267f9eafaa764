"""Reading user-named files safely, and where the package's bundled data lives.

A world file, or a file it references, is read only if it is a regular file, and at most
``limit`` bytes of it: a FIFO, a device such as ``/dev/zero`` or a directory is refused before
anything blocks or fills memory (the FIFO is opened non-blocking, so even opening cannot hang).

The bundled data (``urdf/`` and ``worlds/``) sits at the top level of a checkout; an installed
wheel carries the same folders inside the package (``pyproject.toml`` maps them there), so
:data:`DATA_ROOT` is whichever of the two holds them.

Outputs are written atomically (a uniquely named temp file beside the target, then a rename, so
two writers never share a temp file) with the permissions the umask gives (0644 under the usual
022), not the 0600 of a bare ``mkstemp``.
"""

from __future__ import annotations

import os
import re
import stat
import tempfile
from collections.abc import Iterable
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parents[1]  # lfbullet/
DATA_ROOT = _PACKAGE if (_PACKAGE / "worlds").is_dir() else _PACKAGE.parent
WORLDS_DIR = DATA_ROOT / "worlds"
URDF_DIR = DATA_ROOT / "urdf"
DEFAULT_WORLD = WORLDS_DIR / "default.yaml"  # the world the command line runs when none is named

_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


class UnreadableFile(ValueError):
    """A file that cannot or must not be read; ``str()`` is one line saying why."""


def read_limited_text(path: str | os.PathLike[str], limit: int) -> str:
    """The UTF-8 text of the regular file ``path``; anything else, or over ``limit`` bytes, is
    refused with :class:`UnreadableFile`."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as exc:
        raise UnreadableFile(f"cannot read file: {exc.strerror or exc}") from None
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            what = next((name for test, name in _KINDS if test(mode)), "not a regular file")
            raise UnreadableFile(f"cannot read file: it is {what}, not a regular file")
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, min(1 << 20, limit + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise UnreadableFile(f"cannot read file: {exc.strerror or exc}") from None
    finally:
        os.close(fd)
    if size > limit:
        raise UnreadableFile(f"file is larger than {limit} bytes")
    try:
        return b"".join(chunks).decode("utf-8")
    except UnicodeDecodeError as exc:
        raise UnreadableFile(f"cannot read file: not UTF-8 text ({exc.reason})") from None


def resolve_data_path(path: str | os.PathLike[str]) -> Path:
    """The file ``path`` names: absolute, else from the current directory, else from the bundled
    data (so ``worlds/tuned/fuzzy_follower.yaml`` works from any directory, installed or not)."""
    p = Path(path)
    if p.is_absolute() or p.exists():
        return p
    return DATA_ROOT / p


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` via a unique temp file in the same folder and a rename."""
    write_chunks_atomic(path, (text,))


def write_chunks_atomic(path: str | os.PathLike[str], chunks: Iterable[str]) -> None:
    """Write the text ``chunks`` one after another to ``path`` (as :func:`write_text_atomic`
    does, so the whole text never has to be in memory at once)."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as handle:
            for chunk in chunks:
                handle.write(chunk)
        os.chmod(tmp, 0o666 & ~current_umask())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def current_umask() -> int:
    """The process's umask (read by setting it and setting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


# Folders of worlds/ that hold tuned controller files and tuning set-ups, not runnable worlds.
_NOT_WORLDS = ("tuned", "tuning")


def bundled_worlds() -> dict[str, Path]:
    """The bundled world files by name: ``u_trap`` -> ``worlds/u_trap.yaml``, and for a world
    in a subfolder its folder too, ``swarm/mataric_n5`` -> ``worlds/swarm/mataric_n5.yaml``."""
    found = {}
    for path in sorted(WORLDS_DIR.rglob("*.yaml")):
        relative = path.relative_to(WORLDS_DIR)
        if relative.parts[0] not in _NOT_WORLDS:
            found[relative.with_suffix("").as_posix()] = path
    return dict(sorted(found.items(), key=lambda item: ("/" in item[0], item[0])))


class AmbiguousWorld(ValueError):
    """A bare world name that several bundled folders hold; ``str()`` is one line."""


def find_bundled_world(name: str) -> Path | None:
    """The bundled world ``name`` means, or None: its listed name (``swarm/mataric_n5``), that
    with ``.yaml`` or a leading ``worlds/``, or a subfolder world's bare name (``mataric_n5``)
    when only one folder holds it (else :class:`AmbiguousWorld`)."""
    worlds = bundled_worlds()
    key = name.replace("\\", "/").removeprefix("./").removeprefix("worlds/").removesuffix(".yaml")
    if key in worlds:
        return worlds[key]
    matches = [listed for listed in worlds if listed.rsplit("/", 1)[-1] == key]
    if len(matches) > 1:
        raise AmbiguousWorld(f"{name}: several bundled worlds have that name: {', '.join(matches)}")
    return worlds[matches[0]] if matches else None


def resolve_world_file(name: str | os.PathLike[str]) -> Path:
    """The world file ``name`` means: a file at that path (any kind but a folder, so that the
    reader refuses a FIFO or device itself), else a bundled world (:func:`find_bundled_world`),
    else ``name`` from the bundled data (:func:`resolve_data_path`), else ``name`` unchanged (the
    reader then says it does not exist). A folder in the current directory named like a bundled
    world never hides it."""
    path = Path(name)
    if os.path.islink(path) or (path.exists() and not path.is_dir()):
        return path
    bundled = find_bundled_world(os.fspath(name)) if not path.is_absolute() else None
    if bundled is not None:
        return bundled
    data = resolve_data_path(path)
    return data if data.exists() else path


# A sentence ends at . ! or ? before a capital, not after an abbreviation (Fig. 2, et al. 2019).
_SENTENCE_END = re.compile(
    r"(?<!\bFig)(?<!\bal)(?<!\bEq)(?<!\bSec)(?<!\be\.g)(?<!\bi\.e)[.!?](?= [A-Z]| $)"
)


def world_header(path: Path) -> str:
    """A world file's comment header (what the world shows) as one line of text, its leading
    ``name:`` dropped ("" for an unreadable file)."""
    try:
        lines = read_limited_text(path, 1 << 20).splitlines()
    except UnreadableFile:
        return ""
    header = []
    for line in lines:
        if not line.startswith("#"):
            break
        header.append(line.lstrip("#").strip())
    text = ""
    for part in header:  # a word hyphenated across two comment lines joins without a space
        joiner = "" if text.endswith("-") and text[-2:-1].isalpha() else " "
        text = f"{text}{joiner}{part}" if text else part
    return " ".join(text.split()).removeprefix(f"{path.stem}:").strip()


def world_first_sentence(path: Path) -> str:
    """The header's first sentence, whole (the whole header when it has one sentence):
    what ``lfbullet --list-worlds`` shows, wrapped, for each bundled world."""
    text = world_header(path)
    end = _SENTENCE_END.search(text + " ")
    return text[: end.end()] if end else text
