"""YAML data -> frozen spec dataclasses, driven by the dataclasses' own field types.

One generic converter serves the world spec and every stack's params dataclass, so a new field
needs no loader code. Supported field types: ``int``, ``float``, ``bool``, ``str``, ``Literal``,
fixed tuples (``tuple[float, float]``), ``tuple[X, ...]``, ``X | None``, ``dict[str, X]``,
nested dataclasses, :class:`~lfbullet.core.types.Pose2D` (from ``[x, y, yaw]``) and
:class:`~lfbullet.world.spec.AgentSpec` (from ``{stack: NAME, estimator: NAME, ...params}``).
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import math
import types
import typing
from collections.abc import Iterable
from typing import Any, Literal, TypeVar, Union

from lfbullet.core.registry import stacks
from lfbullet.core.types import Pose2D, wrap_angle
from lfbullet.estimation.registry import DEFAULT_ESTIMATOR, ESTIMATORS
from lfbullet.system.files import resolve_data_path
from lfbullet.world.errors import WorldError
from lfbullet.world.safe_yaml import parse_yaml, read_yaml_text
from lfbullet.world.spec import AgentSpec

T = TypeVar("T")


def join(path: str, key: str) -> str:
    """The field path of ``key`` inside ``path`` (``robots[1]`` + ``pose``)."""
    return f"{path}.{key}" if path else key


def did_you_mean(word: str, choices: Iterable[str], list_all: bool = True) -> str:
    """A ``" (did you mean 'x'?)"`` hint, else (if ``list_all``) the list of valid choices."""
    choices = sorted(choices)
    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    if close:
        return f" (did you mean '{close[0]}'?)"
    return f" (choose from: {', '.join(choices)})" if choices and list_all else ""


def kind(value: Any) -> str:
    """How a YAML value reads in an error message."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return f"a boolean ({str(value).lower()})"
    if isinstance(value, int | float):
        return f"the number {value}"
    if isinstance(value, str):
        return f"the string '{value}'" if len(value) <= 40 else "a long string"
    if isinstance(value, list):
        return f"a list of {len(value)} item{'s' if len(value) != 1 else ''}"
    if isinstance(value, dict):
        return "a mapping"
    return f"a {type(value).__name__}"


def describe(tp: Any) -> str:
    """A field type as the world format names it (used in errors and in the docs)."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if tp is Pose2D:
        return "[x, y, yaw]"
    if tp is AgentSpec:
        return "{stack: NAME, estimator: NAME, ...parameters}"
    if dataclasses.is_dataclass(tp):
        return "mapping"
    if origin is Literal:
        return "one of " + _choices(args)
    if origin in (Union, types.UnionType):
        return " or ".join(describe(a) for a in args if a is not type(None)) + " or null"
    if origin is tuple and len(args) == 2 and args[1] is Ellipsis:
        return f"list of {describe(args[0])}"
    if origin is tuple:
        return "[" + ", ".join(describe(a) for a in args) + "]"
    if origin is dict:
        return f"mapping of name to {describe(args[1])}"
    return {int: "integer", float: "number", bool: "boolean", str: "string"}.get(tp, str(tp))


def _choices(args: tuple[Any, ...]) -> str:
    return " | ".join(str(a) for a in args)


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def input_fields(cls: type) -> dict[str, dataclasses.Field[Any]]:
    """The fields of ``cls`` a world file may set (internal ones such as ``source`` excluded)."""
    return {
        f.name: f
        for f in dataclasses.fields(cls)
        if f.init and not f.metadata.get("internal", False)
    }


def is_required(f: dataclasses.Field[Any]) -> bool:
    return f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING


def from_mapping(cls: type[T], data: Any, path: str = "") -> T:
    """Build the frozen dataclass ``cls`` from a YAML mapping, checking every key and type.

    Raises :class:`WorldError` naming the field path (``robots[1].pose``) for unknown keys
    (with a "did you mean" hint), missing required keys and values of the wrong type; a
    ``ValueError`` from the dataclass's own ``__post_init__`` becomes a WorldError too.
    """
    if not isinstance(data, dict):
        raise WorldError(path, f"expected a mapping, got {kind(data)}")
    fields = input_fields(cls)
    for key in data:
        if not isinstance(key, str):
            raise WorldError(path, f"key {key!r} is not a string")
        if key not in fields:
            raise WorldError(join(path, key), "unknown key" + did_you_mean(key, fields))
    hints = _hints(cls)
    values = {}
    for name, f in fields.items():
        if name in data:
            values[name] = convert(hints[name], data[name], join(path, name))
            check_bounds(f, values[name], join(path, name))
            if f.metadata.get("file") is not None and values[name] is not None:
                load_referenced(values[name], f.metadata["file"], join(path, name))
        elif is_required(f):
            raise WorldError(
                join(path, name), f"required key is missing: {f.metadata.get('doc', name)}"
            )
    try:
        return cls(**values)
    except WorldError:
        raise
    except ValueError as exc:  # the dataclass's own __post_init__ check (e.g. a stack's params)
        raise WorldError(path, str(exc)) from None


def load_referenced(name: str, schema: type[T], path: str) -> T:
    """The file a field names (``tuned_file: ...``), read and checked exactly as a world file is
    (regular file, size limit, strict YAML, every key, type and bound of ``schema``); an error
    names the field, then the referenced file and its own field."""
    try:
        return from_mapping(schema, parse_yaml(read_yaml_text(resolve_data_path(name), "")))
    except WorldError as exc:
        raise WorldError(path, f"{name}: {exc}") from None


def check_bounds(f: dataclasses.Field[Any], value: Any, path: str) -> None:
    """The field's own bounds (``spec_field(gt=..., ge=...)``) on a number from the file, or on
    each number of a tuple of them (``initial_var: [1, 1, 0.01]``)."""
    if isinstance(value, tuple):
        for i, item in enumerate(value):
            check_bounds(f, item, f"{path}[{i}]")
        return
    if not isinstance(value, int | float) or isinstance(value, bool):
        return
    if not math.isfinite(value):  # a file cannot hold one (_float); a world built in code can
        raise WorldError(path, f"expected a finite number, got {value}")
    gt, ge, le = (f.metadata.get(key) for key in ("gt", "ge", "le"))
    if gt is not None and not value > gt:
        raise WorldError(path, f"must be > {gt:g}, got {value:g}")
    if ge is not None and not value >= ge:
        raise WorldError(path, f"must be at least {ge:g}, got {value:g}")
    if le is not None and not value <= le:
        raise WorldError(path, f"must be at most {le:g}, got {value:g}")


def convert(tp: Any, value: Any, path: str) -> Any:
    """Convert one YAML value to field type ``tp``."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if tp is Any:  # free-form data kept as read (e.g. a tuned file's record of its tuning)
        return value
    if tp in SPECIAL:
        return SPECIAL[tp](value, path)
    if dataclasses.is_dataclass(tp):
        return from_mapping(tp, value, path)
    if origin in (Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        (inner,) = (a for a in args if a is not type(None))
        return convert(inner, value, path)
    if origin is Literal:
        if not any(value == a and type(value) is type(a) for a in args):
            hint = (
                did_you_mean(value, map(str, args), list_all=False)
                if isinstance(value, str)
                else ""
            )
            raise WorldError(path, f"{kind(value)} is not one of {_choices(args)}{hint}")
        return value
    if origin is tuple:
        return _tuple(args, value, path)
    if origin is dict:
        if not isinstance(value, dict):
            raise WorldError(path, f"expected {describe(tp)}, got {kind(value)}")
        for key in value:
            if not isinstance(key, str):
                raise WorldError(path, f"key {key!r} is not a string")
        return {k: convert(args[1], v, join(path, k)) for k, v in value.items()}
    if tp in _SCALARS:
        return _SCALARS[tp](value, path)
    raise TypeError(f"{path}: field type {tp!r} is not supported by the world loader")


def _tuple(args: tuple[Any, ...], value: Any, path: str) -> tuple[Any, ...]:
    variadic = len(args) == 2 and args[1] is Ellipsis
    expected = describe(tuple[args])  # type: ignore[valid-type]
    if not isinstance(value, list) or (not variadic and len(value) != len(args)):
        raise WorldError(path, f"expected {expected}, got {kind(value)}")
    item_types = [args[0]] * len(value) if variadic else list(args)
    return tuple(
        convert(t, v, f"{path}[{i}]")
        for i, (t, v) in enumerate(zip(item_types, value, strict=True))
    )


def _float(value: Any, path: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise WorldError(path, f"expected a number, got {kind(value)}")
    if not math.isfinite(value):
        raise WorldError(path, f"expected a finite number, got {value}")
    return float(value)


def _int(value: Any, path: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise WorldError(path, f"expected an integer, got {kind(value)}")
    return value


def _bool(value: Any, path: str) -> bool:
    if not isinstance(value, bool):
        raise WorldError(path, f"expected true or false, got {kind(value)}")
    return value


def _str(value: Any, path: str) -> str:
    if not isinstance(value, str):
        raise WorldError(path, f"expected a string, got {kind(value)}")
    return value


def _pose(value: Any, path: str) -> Pose2D:
    if not isinstance(value, list) or len(value) != 3:
        raise WorldError(path, f"expected [x, y, yaw], got {kind(value)}")
    x, y, yaw = _tuple((float, float, float), value, path)
    return Pose2D(x, y, wrap_angle(yaw))


def _agent(value: Any, path: str) -> AgentSpec:
    """``{stack: NAME, ...params}``: the params are checked against the stack's dataclass."""
    if not isinstance(value, dict):
        raise WorldError(path, f"expected {{stack: NAME, ...parameters}}, got {kind(value)}")
    available = stacks()
    if "stack" not in value:
        known = ", ".join(sorted(available))
        raise WorldError(
            join(path, "stack"), f"required key is missing: the stack to run, one of {known}"
        )
    name = _str(value["stack"], join(path, "stack"))
    if name not in available:
        raise WorldError(
            join(path, "stack"), f"unknown stack '{name}'{did_you_mean(name, available)}"
        )
    params = {k: v for k, v in value.items() if k not in _AGENT_KEYS}
    if value.get("params_file") is not None:
        params = {**_params_file(value["params_file"], name, join(path, "params_file")), **params}
    estimator, estimator_params = _estimator(value, path)
    return AgentSpec(
        stack=name,
        params=from_mapping(available[name].params, params, path),
        estimator=estimator,
        estimator_params=estimator_params,
    )


# Keys of an agents entry that every stack has; the rest are the stack's own parameters.
_AGENT_KEYS = ("stack", "estimator", "estimator_params", "params_file")
# Keys of a params file that are not parameters: its stack, and how it was made.
_PARAMS_FILE_KEYS = ("stack", "tuning")


def _params_file(file: Any, stack: str, path: str) -> dict[str, Any]:
    """The parameters in a params file (``{stack: NAME, ...parameters, tuning: {...}}``, as
    ``scripts/tune.py`` writes), read now so the world carries them as data; the entry's own
    keys override them. A relative path is taken from the current directory."""
    name = _str(file, path)
    try:
        data = parse_yaml(read_yaml_text(name, ""))  # a regular file within the size limit
    except WorldError as exc:
        raise WorldError(path, f"{name}: {exc}") from None
    if not isinstance(data, dict) or data.get("stack") != stack:
        got = data.get("stack") if isinstance(data, dict) else None
        raise WorldError(
            path, f"{name} holds parameters of stack {got!r}, not of this entry's stack '{stack}'"
        )
    return {k: v for k, v in data.items() if k not in _PARAMS_FILE_KEYS}


def _estimator(value: dict[str, Any], path: str) -> tuple[str, Any]:
    """The entry's ``estimator`` name (checked) and ``estimator_params`` (None: defaults)."""
    name = DEFAULT_ESTIMATOR
    if "estimator" in value:
        name = _str(value["estimator"], join(path, "estimator"))
        if name not in ESTIMATORS:
            raise WorldError(
                join(path, "estimator"),
                f"unknown estimator '{name}'{did_you_mean(name, ESTIMATORS)}",
            )
    if value.get("estimator_params") is None:
        return name, None
    params_path = join(path, "estimator_params")
    return name, from_mapping(ESTIMATORS[name].Params, value["estimator_params"], params_path)


_SCALARS = {float: _float, int: _int, bool: _bool, str: _str}
# Types read from a YAML shape of their own rather than field by field.
SPECIAL = {Pose2D: _pose, AgentSpec: _agent}
