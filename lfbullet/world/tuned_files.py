"""Tuned controller files: what a world's ``tuned_file`` holds, reading and writing it, and the
error controller a stack gets from its controller keys with the file applied.

Stacks that turn an (e_d, e_θ) error into rates (formation_follower, step_probe, the leader's
waypoint driving in route_planner) share three world-file keys: ``controller`` (proportional or
fuzzy), ``gains`` / ``fuzzy`` (the two controllers' parameters) and ``tuned_file`` — a YAML file
written by ``scripts/tune_fuzzy.py`` (see :func:`save_tuned`) whose contents replace ``gains`` or
``fuzzy``; its schema is :class:`TunedFile`, which the world loader checks like the world itself.
A relative ``tuned_file`` is looked up from the current directory, then from the bundled data (so
``worlds/tuned/fuzzy_follower.yaml`` works from any directory, installed or not).
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import yaml

from lfbullet.control.error_controllers import error_controller
from lfbullet.control.formation import ErrorController, ProportionalController
from lfbullet.control.fuzzy import FuzzyConfig
from lfbullet.core.schema import spec_field
from lfbullet.system.files import (
    UnreadableFile,
    read_limited_text,
    resolve_data_path,
    write_text_atomic,
)

MAX_TUNED_FILE_BYTES = 1_000_000
TUNED_FILE_DOC = (
    "tuned controller YAML from scripts/tune_fuzzy.py ({controller: fuzzy, vector: [28 numbers],"
    " fuzzy: {...}} or {controller: proportional, gains: {k_d, k_theta}}), e.g."
    " worlds/tuned/fuzzy_follower.yaml; relative paths are tried from the current directory,"
    " then the repository root; replaces"
)


@dataclass(frozen=True)
class TunedFile:
    """What a ``tuned_file`` holds (the world loader checks it field by field, with bounds)."""

    controller: Literal["proportional", "fuzzy"] = spec_field(doc="proportional or fuzzy")
    gains: ProportionalController | None = spec_field(None, doc="proportional: the gains")
    vector: tuple[float, ...] | None = spec_field(None, doc="fuzzy: the 28 breakpoints")
    fuzzy: FuzzyConfig | None = spec_field(None, doc="fuzzy: the rest of its configuration")
    tuning: dict[str, Any] = spec_field(factory=dict, doc="how it was tuned (not read)")

    def __post_init__(self) -> None:
        needs, other = (
            ("gains", "vector") if self.controller == "proportional" else ("vector", "gains")
        )
        if getattr(self, needs) is None:
            raise ValueError(f"{needs}: required for a {self.controller} controller")
        if getattr(self, other) is not None:
            raise ValueError(f"{other}: a {self.controller} controller has no {other}")
        if self.controller == "fuzzy":
            self.config()  # checks the vector's length and order

    def config(self) -> ProportionalController | FuzzyConfig:
        """The controller's parameters, as the stack's ``gains`` / ``fuzzy`` key would hold them."""
        if self.controller == "proportional":
            assert self.gains is not None
            return self.gains
        assert self.vector is not None
        return dataclasses.replace(self.fuzzy or FuzzyConfig(), params=self.vector)


def resolve_tuned_path(path: str) -> Path:
    """The file ``path`` names: absolute, else from the current directory, else bundled data."""
    return resolve_data_path(path)


def load_tuned(path: str) -> ProportionalController | FuzzyConfig:
    """The controller a tuned file describes; ValueError (one line) for a bad file.

    World files get the full check (types, unknown keys, bounds) from the world loader before
    this runs; this reads what is known good, and stays safe (bounded, plain YAML) for any path.
    """
    try:
        data = yaml.safe_load(read_limited_text(resolve_tuned_path(path), MAX_TUNED_FILE_BYTES))
        if not isinstance(data, dict):
            raise ValueError("expected a mapping {controller: ..., ...}")
        fields = dict(data)
        if isinstance(fields.get("gains"), dict):
            fields["gains"] = ProportionalController(**fields["gains"])
        if isinstance(fields.get("fuzzy"), dict):
            fields["fuzzy"] = FuzzyConfig(**fields["fuzzy"])
        if fields.get("vector") is not None:
            fields["vector"] = tuple(float(x) for x in fields["vector"])
        return TunedFile(**fields).config()
    except (UnreadableFile, yaml.YAMLError, ValueError, TypeError) as exc:
        message = " ".join(str(exc).split())
        raise ValueError(f"tuned_file {path!r}: {message}") from None


def save_tuned(
    path: str | os.PathLike[str],
    controller: ProportionalController | FuzzyConfig,
    info: dict[str, Any],
    header: str = "",
) -> Path:
    """Write a tuned controller (and how it was tuned, ``info``) as a file a world can load."""
    if isinstance(controller, FuzzyConfig):
        fields = dataclasses.asdict(controller)
        vector = [round(float(x), 6) for x in fields.pop("params") or controller.vector()]
        body: dict[str, Any] = {"controller": "fuzzy", "vector": vector, "fuzzy": fields}
    else:
        gains = {k: round(float(v), 6) for k, v in dataclasses.asdict(controller).items()}
        body = {"controller": "proportional", "gains": gains}
    body["tuning"] = info
    comment = "".join(f"# {line}\n" for line in header.splitlines())
    write_text_atomic(path, comment + yaml.safe_dump(body, sort_keys=False, width=100))
    return Path(path)


def check_choice(controller: str, tuned_file: str | None) -> None:
    """Load-time check of a stack's controller keys (ValueError names the problem)."""
    if controller not in ("proportional", "fuzzy"):
        raise ValueError(f"controller must be proportional or fuzzy, got {controller!r}")
    if tuned_file is not None:
        tuned = load_tuned(tuned_file)
        if isinstance(tuned, FuzzyConfig) != (controller == "fuzzy"):
            raise ValueError(f"tuned_file {tuned_file!r} does not hold a {controller} controller")


def make_error_controller(
    controller: str,
    gains: ProportionalController,
    fuzzy: FuzzyConfig,
    tuned_file: str | None = None,
) -> ErrorController:
    """The stack's error controller: ``tuned_file`` (if given) replaces ``gains`` / ``fuzzy``."""
    check_choice(controller, tuned_file)
    tuned = load_tuned(tuned_file) if tuned_file else None
    if isinstance(tuned, FuzzyConfig):
        return error_controller(controller, gains, tuned)
    return error_controller(controller, tuned or gains, fuzzy)
