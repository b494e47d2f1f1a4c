"""What ``swarm-sim smoke`` checks, found from the paths it is given.

A path is a model folder (``<name>/<name>.xml``), a scenario file (``.yaml`` / ``.yml``), a
controller module (a ``.py`` file, or a dotted module name that is not a path), or a folder to
search: every model folder in it, every scenario file (a YAML mapping with ``vehicles`` or
``extends``) and every controller module (a ``.py`` file that calls swarm-sim's ``register``)
outside model folders, skipping hidden, cache, build and run-output folders.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import yaml

KINDS = ("model", "scenario", "controller")
SCENARIO_SUFFIXES = (".yaml", ".yml")
_SKIP_DIRS = {"__pycache__", "node_modules", "build", "dist", "runs", "sweeps_out", "venv",
              "site-packages"}
_DOTTED = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)+$")
_REGISTERS = re.compile(r"\bregister\(")


class SmokeInputError(ValueError):
    """A path on the command line that names nothing to check."""


@dataclass(frozen=True)
class Item:
    """One thing to check: ``kind`` (one of :data:`KINDS`), its ``name`` as reported (a model's
    name, a path as given or found, a module name) and ``target`` (the folder, file or module
    name the check opens)."""

    kind: str
    name: str
    target: str


def collect(paths: list[str | Path]) -> list[Item]:
    """The items the paths name, in order, each once; :class:`SmokeInputError` for a path that
    does not exist or holds nothing to check."""
    items: list[Item] = []
    for raw in paths:
        found = _items_of(str(raw))
        for item in found:
            if item not in items:
                items.append(item)
    return items


def _items_of(raw: str) -> list[Item]:
    path = Path(raw)
    if not path.exists():
        if _DOTTED.match(raw) and not raw.endswith(SCENARIO_SUFFIXES + (".py", ".xml")):
            return [Item("controller", raw, raw)]
        raise SmokeInputError(f"{raw}: no such file or folder (expected a model folder, a scenario "
                              "file, a controller module's .py file or dotted name, or a folder "
                              "holding them)")
    if path.is_file():
        if path.suffix in SCENARIO_SUFFIXES:
            return [Item("scenario", raw, str(path.resolve()))]
        if path.suffix == ".py":
            return [Item("controller", raw, str(path.resolve()))]
        raise SmokeInputError(f"{raw}: not a file swarm-sim smoke checks (expected a scenario "
                              ".yaml or .yml, a controller module .py, or a folder)")
    if is_model_folder(path):
        return [Item("model", path.resolve().name, str(path.resolve()))]
    found = _search(path, raw)
    if not found:
        raise SmokeInputError(f"{raw}: holds no model folder (<name>/<name>.xml), scenario file "
                              "(.yaml with vehicles: or extends:) or controller module (.py "
                              "calling register)")
    return found


def is_model_folder(path: Path) -> bool:
    """Whether ``path`` is a model folder: it holds ``<its name>.xml``."""
    return path.is_dir() and (path / f"{path.name}.xml").is_file()


def _search(folder: Path, raw: str) -> list[Item]:
    models, scenarios, controllers = [], [], []
    for sub in _walk(folder):
        if is_model_folder(sub):
            models.append(Item("model", sub.name, str(sub.resolve())))
            continue
        for f in sorted(p for p in sub.iterdir() if p.is_file()):
            shown = str(Path(raw) / f.relative_to(folder))
            if f.suffix in SCENARIO_SUFFIXES and is_scenario_file(f):
                scenarios.append(Item("scenario", shown, str(f.resolve())))
            elif f.suffix == ".py" and _REGISTERS.search(_text(f)) and "swarm_sim" in _text(f):
                controllers.append(Item("controller", shown, str(f.resolve())))
    return models + scenarios + controllers


def _walk(folder: Path):
    """``folder`` and its subfolders, depth first in name order, not descending into model
    folders or skipped ones."""
    yield folder
    if is_model_folder(folder):
        return
    for sub in sorted(p for p in folder.iterdir() if p.is_dir()):
        if sub.name.startswith(".") or sub.name in _SKIP_DIRS or sub.name.endswith(".egg-info"):
            continue
        yield from _walk(sub)


def is_scenario_file(path: Path) -> bool:
    """Whether a YAML file looks like a scenario: a mapping with ``vehicles`` or ``extends`` (a
    sweep file has ``base``; CI workflows and other YAML have neither); YAML that does not parse
    counts if a line starts with one of those keys."""
    text = _text(path)
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError:  # a broken scenario (the check reports where), or other broken YAML
        return re.search(r"^(vehicles|extends):", text, re.M) is not None
    return isinstance(data, dict) and ("vehicles" in data or "extends" in data) and "base" not in data


def _text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return ""
