"""docs/world_format.md is generated from the spec and the stack registry and must match them."""

from __future__ import annotations

import dataclasses
import typing

from lfbullet.core.registry import bundled_stacks
from lfbullet.world.convert import SPECIAL, input_fields
from lfbullet.world.docs import DOC_PATH, main, render
from lfbullet.world.spec import WorldSpec


def _reachable(cls: type, seen: set[type]) -> set[type]:
    """Every dataclass a world file (or a stack's params) can spell out, field by field."""
    seen.add(cls)
    for tp in typing.get_type_hints(cls).values():
        stack = [tp]
        while stack:
            t = stack.pop()
            stack.extend(typing.get_args(t))
            if dataclasses.is_dataclass(t) and t not in SPECIAL and t not in seen:
                _reachable(t, seen)
    return seen


def test_committed_world_format_doc_is_up_to_date() -> None:
    assert DOC_PATH.read_text(encoding="utf-8") == render(), (
        "docs/world_format.md is stale: run `python -m lfbullet.world.docs`"
    )
    assert main(["--check"]) == 0


def test_every_world_key_and_stack_parameter_is_documented() -> None:
    roots = [WorldSpec, *(info.params for info in bundled_stacks().values())]
    classes = set().union(*(_reachable(root, set()) for root in roots))
    undocumented = [
        f"{cls.__name__}.{name}"
        for cls in classes
        for name, f in input_fields(cls).items()
        if not f.metadata.get("doc")
    ]
    assert undocumented == []
    text = render()
    for cls in classes:
        for name in input_fields(cls):
            assert f"| `{name}` |" in text
    for name in bundled_stacks():
        assert f"### `{name}`\n\n`stack: {name}`" in text
