"""Scenario files: YAML validated into :class:`Scenario`, with errors that name the file, the key
path and what was expected.

A scenario is named by its path, or by the name of a shipped scenario (``default``). YAML
mappings with a key written twice, and numbers that are not finite (``.nan``, ``.inf``), are
errors that name the key (and both lines).

A file may start from another with ``extends: other.yaml`` (relative to itself): its keys are
merged over the other's, mappings key by key and everything else (lists, numbers, strings)
replaced whole, so a variant states only what differs (a shorter CI horizon, an ablation).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import yaml
from pydantic import ValidationError

from swarm_sim.scenario.schema import Scenario

__all__ = ["Scenario", "ScenarioError", "error_from_validation", "load_scenario", "merge", "parse_scenario",
           "read_scenario_data", "read_yaml", "resolve_scenario_path"]


class ScenarioError(ValueError):
    """Invalid scenario input: ``file: key.path: message``."""

    def __init__(self, file: str, path: str, message: str):
        self.file, self.path, self.message = file, path, message
        where = f"{file}: {path}" if path else file
        super().__init__(f"{where}: {message}")


def _key_path(loc) -> str:
    parts = []
    for p in loc:
        # pydantic adds the discriminator's tag ('sphere', 'line' ...) into union locations
        if isinstance(p, str) and parts and p in _UNION_TAGS:
            continue
        parts.append(str(p))
    return ".".join(parts)


_UNION_TAGS = {"line", "circle", "waypoints", "point", "expression", "sphere", "cylinder", "box", "mesh",
               "seamount"}


def _describe(err: dict) -> str:
    kind, msg = err["type"], err["msg"]
    if kind == "extra_forbidden":
        return "unknown key"
    if kind == "missing":
        return "required key is missing"
    if kind == "union_tag_invalid":
        return f"unknown type; {msg.split('expected tags: ')[-1] if 'expected tags' in msg else msg}"
    value = err.get("input")
    shown = repr(value) if not isinstance(value, (dict, list)) else type(value).__name__
    return f"{msg.removeprefix('Value error, ')} (got {shown})"


def parse_scenario(data, file: str = "<scenario>") -> Scenario:
    """Validate a mapping (already parsed YAML) into a Scenario."""
    if not isinstance(data, dict):
        raise ScenarioError(file, "", "expected a mapping of scenario keys at the top level")
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise error_from_validation(exc, file) from None


def error_from_validation(exc: ValidationError, file: str) -> ScenarioError:
    """The first error of a pydantic validation as ``file: key.path: what was expected``."""
    err = exc.errors()[0]
    path = _key_path(err["loc"])
    if err["type"] == "value_error":
        # cross-reference checks say where themselves: "formation.leader: no vehicle ..."
        msg = err["msg"].removeprefix("Value error, ")
        m = re.match(r"^([\w.\-]+): (.*)$", msg, re.S)
        if m and ("." in m.group(1) or not path):
            inner, msg = m.group(1), m.group(2)
            path = f"{path}.{inner}" if path and not inner.startswith(path) else inner
        return ScenarioError(file, path, msg)
    if err["type"] in ("missing", "too_long") and isinstance(err["loc"][-1], int):
        # a fixed-length list (a vector) with too few or too many values
        return ScenarioError(file, _key_path(err["loc"][:-1]), "wrong number of values "
                             f"({'too few' if err['type'] == 'missing' else 'too many'})")
    return ScenarioError(file, path, _describe(err))


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file (following ``extends``), or a shipped one by name."""
    path = resolve_scenario_path(path)
    return parse_scenario(read_scenario_data(path), str(path))


def resolve_scenario_path(name: str | Path) -> Path:
    """A scenario file's path: the path itself if it exists, else the shipped scenario of that
    name (with or without ``.yaml``)."""
    from swarm_sim.scenarios import shipped

    path = Path(name)
    if path.exists():
        return path
    found = shipped().get(path.name.removesuffix(".yaml")) if path.parent == Path(".") else None
    if found is not None:
        return found
    raise ScenarioError(str(name), "", "no such file, and no shipped scenario of that name "
                        f"(shipped: {', '.join(shipped())})")


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """YAML's safe loader, refusing a mapping key written twice (YAML would keep the last); with
    libyaml's parser where PyYAML has it (swarm100's file: 0.5 s -> 0.1 s)."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":  # '<<: *anchor' may be overridden
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                line = seen.get(key)
            except TypeError:  # an unhashable key: let the base class say so
                continue
            if line is not None:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r} is given twice (lines {line} and "
                    f"{key_node.start_mark.line + 1})", key_node.start_mark)
            seen[key] = key_node.start_mark.line + 1
        return super().construct_mapping(node, deep)




def _non_finite(data, path=()) -> str | None:
    """The key path of the first number that is not finite, or None."""
    if isinstance(data, float) and not math.isfinite(data):
        return ".".join(map(str, path)) or "<top>"
    if isinstance(data, dict):
        items = data.items()
    elif isinstance(data, list):
        items = enumerate(data)
    else:
        return None
    for k, v in items:
        found = _non_finite(v, path + (k,))
        if found:
            return found
    return None


def read_yaml(path: str | Path):
    """A YAML file's content; a key written twice, a number that is not finite or a syntax
    error is a :class:`ScenarioError` naming the file and where."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ScenarioError(str(path), "", f"cannot read the file ({exc.strerror})") from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 (a SafeLoader subclass)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark else ""
        raise ScenarioError(str(path), where, f"not valid YAML: {getattr(exc, 'problem', exc)}") \
            from None
    bad = _non_finite(data)
    if bad:
        raise ScenarioError(str(path), bad, "expected a finite number, got NaN or infinity")
    return data


def read_scenario_data(path: str | Path, _seen: tuple = ()) -> dict:
    """The file's YAML mapping with its ``extends`` chain merged in (not yet validated)."""
    path = Path(path)
    data = read_yaml(path)
    if not isinstance(data, dict) or "extends" not in data:
        return data
    base = data.pop("extends")
    if not isinstance(base, str):
        raise ScenarioError(str(path), "extends", "expected the path of the scenario file to extend")
    base_path = (path.parent / base).resolve()
    if base_path in _seen or base_path == path.resolve():
        raise ScenarioError(str(path), "extends", f"{base} extends itself (a cycle)")
    if not base_path.exists():
        raise ScenarioError(str(path), "extends", f"no scenario file {base} next to this one")
    return merge(read_scenario_data(base_path, _seen + (path.resolve(),)), data)


def merge(base, over):
    """over merged onto base: mappings key by key (recursively), everything else replaced."""
    if isinstance(base, dict) and isinstance(over, dict):
        out = dict(base)
        for k, v in over.items():
            out[k] = merge(base[k], v) if k in base else v
        return out
    return over
