"""Scenario files: YAML validated into :class:`Scenario`, with errors that name the file, the key
path and what was expected.

A file may start from another with ``extends: other.yaml`` (relative to itself): its keys are
merged over the other's, mappings key by key and everything else (lists, numbers, strings)
replaced whole, so a variant states only what differs (a shorter CI horizon, an ablation).
"""

from __future__ import annotations

import re
from pathlib import Path

import yaml
from pydantic import ValidationError

from swarm_sim.scenario.schema import Scenario

__all__ = ["Scenario", "ScenarioError", "load_scenario", "merge", "parse_scenario", "read_scenario_data"]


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
        scenario = Scenario.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        path = _key_path(err["loc"])
        if err["type"] == "value_error":
            # cross-reference checks say where themselves: "formation.leader: no vehicle ..."
            msg = err["msg"].removeprefix("Value error, ")
            m = re.match(r"^([\w.\-]+): (.*)$", msg, re.S)
            if m and ("." in m.group(1) or not path):
                inner, msg = m.group(1), m.group(2)
                path = f"{path}.{inner}" if path and not inner.startswith(path) else inner
            raise ScenarioError(file, path, msg) from None
        raise ScenarioError(file, path, _describe(err)) from None
    _check_names(scenario, file)
    return scenario


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file (following ``extends``)."""
    return parse_scenario(read_scenario_data(path), str(path))


def read_scenario_data(path: str | Path, _seen: tuple = ()) -> dict:
    """The file's YAML mapping with its ``extends`` chain merged in (not yet validated)."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ScenarioError(str(path), "", f"cannot read the file ({exc.strerror})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark else ""
        raise ScenarioError(str(path), where, f"not valid YAML: {getattr(exc, 'problem', exc)}") \
            from None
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


def _check_names(scenario: Scenario, file: str) -> None:
    """Names that the schema alone cannot know: models and controller types."""
    from controllers import registry
    from swarm_sim import models

    available = models.available_models()
    for vid, v in scenario.vehicles.items():
        if v.model not in available:
            raise ScenarioError(file, f"vehicles.{vid}.model",
                                f"unknown model {v.model!r}; expected one of {', '.join(available)}")
        if v.controller is not None and v.controller.type not in registry.CONTROLLERS:
            raise ScenarioError(file, f"vehicles.{vid}.controller.type",
                                f"unknown controller {v.controller.type!r}; expected one of "
                                f"{', '.join(sorted(registry.CONTROLLERS))}")
        if "/" in vid or not vid.replace("_", "").replace("-", "").isalnum():
            raise ScenarioError(file, f"vehicles.{vid}", "a vehicle id uses letters, digits, '_' or '-'")
