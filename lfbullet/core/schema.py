"""The field-schema helper every parameter dataclass uses (lowest layer: imports nothing of ours).

A field made with :func:`spec_field` carries its documentation (``doc``, ``unit``) and its bounds
(``gt``, ``ge``, ``le``) in ``metadata``; the world loader checks the bounds and
``docs/world_format.md`` is generated from the same metadata, so docs and checks cannot drift.
"""

from __future__ import annotations

from dataclasses import field
from typing import Any


def spec_field(
    default: Any = ...,
    *,
    doc: str,
    unit: str = "",
    factory: Any = None,
    gt: float | None = None,
    ge: float | None = None,
    le: float | None = None,
    file: type | None = None,
) -> Any:
    """A dataclass field with its world-format documentation attached; a world file's value
    must be greater than ``gt`` / at least ``ge`` / at most ``le`` when those are given (checked
    on loading). ``file``: the value is the path of a YAML file holding that dataclass, which the
    loader reads and checks as strictly as the world file itself."""
    meta = {"doc": doc, "unit": unit, "gt": gt, "ge": ge, "le": le, "file": file}
    if factory is not None:
        return field(default_factory=factory, metadata=meta)
    if default is ...:
        return field(metadata=meta)
    return field(default=default, metadata=meta)
