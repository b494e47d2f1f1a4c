"""The scenarios shipped with swarm-sim (package data): ``swarm-sim run default`` finds
``default.yaml`` here from any folder. :func:`shipped` lists them by name."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

SCENARIOS_DIR = Path(str(resources.files(__name__)))


def shipped() -> dict[str, Path]:
    """Shipped scenario files by name (the file name without ``.yaml``)."""
    return {p.stem: p for p in sorted(SCENARIOS_DIR.glob("*.yaml"))}
