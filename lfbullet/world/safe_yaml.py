"""Reading a world file's YAML safely: plain data only, bounded size, no surprises.

``yaml.SafeLoader`` already refuses Python object tags; on top of it this loader refuses
duplicate keys (PyYAML silently keeps the last one), bounds what aliases add: a document may
expand (each alias counted as a copy of what it names) by at most MAX_ALIAS_NODES nodes or by as
many nodes as it writes, whichever is more — so a "billion laughs" file is refused before
anything walks it, while a large plain file (10,000 robots written out) is not, its size being
bounded by the byte limit — refuses recursive aliases, and reads ``1e-3`` as a number (YAML 1.1
would make it a string).
"""

from __future__ import annotations

import re
from typing import Any

import yaml

from lfbullet.system.files import UnreadableFile, read_limited_text
from lfbullet.world.errors import WorldError

MAX_FILE_BYTES = 5_000_000
MAX_ALIAS_NODES = 100_000  # nodes aliases may add beyond those written (or as many as written)
_MERGE_TAG = "tag:yaml.org,2002:merge"


class _Mapping:
    """Refuses duplicate mapping keys (mixed into both loaders below)."""

    def construct_mapping(self, node: yaml.Node, deep: bool = False) -> dict[Any, Any]:
        if isinstance(node, yaml.MappingNode):
            seen: set[tuple[str, str]] = set()
            for key_node, _ in node.value:
                if key_node.tag == _MERGE_TAG or not isinstance(key_node, yaml.ScalarNode):
                    continue
                key = (key_node.tag, key_node.value)
                if key in seen:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"duplicate key '{key_node.value}'", key_node.start_mark
                    )
                seen.add(key)
        return super().construct_mapping(node, deep=deep)  # type: ignore[misc]


class _WorldLoader(_Mapping, yaml.SafeLoader):
    """SafeLoader that refuses duplicate mapping keys."""


# Large files go through libyaml's parser (PyYAML's C extension) when it is there: a
# 10,000-robot world composes in a fraction of a second instead of several. Small files keep the
# pure parser, whose error positions the messages were written for.
_FAST_FROM_BYTES = 200_000
_FastLoader: type = (
    type("_FastLoader", (_Mapping, yaml.CSafeLoader), {})
    if getattr(yaml, "__with_libyaml__", False)
    else _WorldLoader
)

for _loader in {_WorldLoader, _FastLoader}:
    _loader.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$"),
        list("-+0123456789."),
    )


def _where(mark: Any) -> str:
    return f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""


def _short_tag(tag: str) -> str:
    return "!!" + tag.removeprefix("tag:yaml.org,2002:") if tag.startswith("tag:yaml.org") else tag


def _check_graph(root: yaml.Node) -> None:
    """Refuse unknown tags, recursive aliases and documents whose aliases expand them past
    the written size by more than the larger of MAX_ALIAS_NODES and that size."""
    sizes: dict[int, int] = {}
    open_nodes: set[int] = set()

    def size(node: yaml.Node) -> int:
        key = id(node)
        if key in sizes:
            return sizes[key]  # an alias: counted again in the expanded size, not the written
        if key in open_nodes:
            raise WorldError(_where(node.start_mark), "recursive alias (a node contains itself)")
        if node.tag not in _WorldLoader.yaml_constructors and node.tag != _MERGE_TAG:
            raise WorldError(
                _where(node.start_mark),
                f"tag {_short_tag(node.tag)} is not allowed: world files hold plain data only",
            )
        open_nodes.add(key)
        total = 1
        if isinstance(node, yaml.SequenceNode):
            total += sum(size(child) for child in node.value)
        elif isinstance(node, yaml.MappingNode):
            total += sum(size(k) + size(v) for k, v in node.value)
        open_nodes.discard(key)
        sizes[key] = total
        return total

    expanded = size(root)
    written = len(sizes)
    if expanded - written > max(MAX_ALIAS_NODES, written):
        raise WorldError(
            _where(root.start_mark),
            f"aliases expand the document from {written} written nodes to {expanded} (more "
            f"than {max(MAX_ALIAS_NODES, written)} added): an alias bomb",
        )


def read_yaml_text(path: str, source: str) -> str:
    """The text of the YAML file ``path`` (a regular file of at most MAX_FILE_BYTES), or a
    WorldError attributed to ``source``."""
    try:
        return read_limited_text(path, MAX_FILE_BYTES)
    except UnreadableFile as exc:
        raise WorldError("", str(exc), source) from None


def parse_yaml(text: str) -> Any:
    """The plain data (dicts, lists, scalars) of one YAML document; ``None`` for an empty one.

    Raises :class:`WorldError` (without a source; the caller adds it) for every problem.
    """
    if len(text) > MAX_FILE_BYTES:
        raise WorldError("", f"file is larger than {MAX_FILE_BYTES} bytes")
    loader = (_FastLoader if len(text) >= _FAST_FROM_BYTES else _WorldLoader)(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_graph(node)
        return loader.construct_document(node)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or "invalid YAML"
        if "nesting depth" in problem:  # libyaml's word for what the pure parser recurses into
            problem = "nesting too deep"
        raise WorldError(_where(mark), f"invalid YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise WorldError("", f"invalid YAML: {exc}") from None
    except RecursionError:
        raise WorldError("", "invalid YAML: nesting too deep") from None
    finally:
        loader.dispose()
