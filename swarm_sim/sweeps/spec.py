"""Sweep files: a base scenario, axes over its keys, variants, seeds and what to collect,
validated with errors that name the file and the key path (as scenario files are).

    name: seed000_controllers
    scenario: seed000_uav_usv_line_disturbed   # a shipped name, or a path relative to this file
    duration: 60                               # optional: every run's duration (s)
    seeds: 20                                  # 0..19; or {start: 100, count: 20}; or a list
    axes:                                      # the grid: every combination of the axes' values
      - {key: vehicles.usv1.controller.params.K1, values: [0.5, 1.0, 2.0]}
      - {key: environment.current.speed, linspace: [0.0, 0.5, 3]}          # start, stop, count
      - {key: obstacles.0.radius, random: {low: 2, high: 5, count: 4}}     # from the sweep seed
      - {key: [vehicles.a.sonar.range, vehicles.b.sonar.range], name: sonar_range, values: [50, 100]}
    variants:                                  # optional; each run once per variant
      paper: {}
      los_pid: {scenario: seed000_uav_usv_line_disturbed_baseline, set: {duration: 60}}
    collect:
      checks: true                             # every check's value and verdict
      metrics: {rms_usv1: metrics.formation_error.usv1.rms_after}   # summary.json key paths
      series:                                  # reductions of timeseries.npz arrays
        worst_error: {series: "usv*/formation_error", reduce: max, after: 20, across: max}
    time_limit: 300                            # wall seconds per run; then recorded as timeout
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from swarm_sim.scenario import ScenarioError, error_from_validation, read_yaml

REDUCTIONS = ("max", "min", "mean", "rms", "final", "finite")


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class RandomDraw(Strict):
    low: float
    high: float
    count: int = Field(..., ge=1)
    log: bool = False  # uniform in log(value) (low, high > 0)

    @model_validator(mode="after")
    def _order(self):
        if not self.high > self.low:
            raise ValueError(f"high must exceed low (got {self.low}, {self.high})")
        if self.log and self.low <= 0:
            raise ValueError("log draws need low > 0")
        return self


class Axis(Strict):
    """A scenario key path (or several, set to the same value: ``[vehicles.a.x, vehicles.b.x]``)
    and its values: a list, an evenly spaced range, or random draws. ``name``: the column (by
    default the key path, the first one's for several)."""

    key: str | list[str]
    name: str | None = None
    values: list | None = None
    linspace: tuple[float, float, int] | None = None
    random: RandomDraw | None = None

    @property
    def keys(self) -> list[str]:
        return [self.key] if isinstance(self.key, str) else list(self.key)

    @property
    def column(self) -> str:
        return self.name or self.keys[0]

    @model_validator(mode="after")
    def _one(self):
        if not self.keys or not all(self.keys):
            raise ValueError("key: a key path, or a non-empty list of them")
        given = [k for k in ("values", "linspace", "random") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"{self.key}: give exactly one of values, linspace, random (got "
                             f"{', '.join(given) or 'none'})")
        if self.values is not None and not self.values:
            raise ValueError(f"{self.key}: values is empty")
        if self.linspace is not None and self.linspace[2] < 1:
            raise ValueError(f"{self.key}: linspace needs a count of at least 1")
        return self


class Variant(Strict):
    scenario: str | None = None  # another base scenario (default: the sweep's)
    set: dict[str, object] = {}  # key path -> value, applied after the axes


class Seeds(Strict):
    start: int = Field(0, ge=0)
    count: int = Field(..., ge=1)


class SeriesReduction(Strict):
    """A number from the run's time series: ``series`` names an array of timeseries.npz, with
    ``*`` standing for any vehicle id; the samples in [after, before] reduced by ``reduce``, the
    vehicles matched by ``across``."""

    series: str
    absolute: bool = False  # reduce |x| (a signed error)
    # finite: the fraction of the window's samples that hold a value (a signal that is NaN
    # except while something holds, e.g. a school's 'holding': the share of time it held)
    reduce: Literal["max", "min", "mean", "rms", "final", "finite"] = "max"
    after: float = 0.0
    before: float | None = None
    across: Literal["max", "min", "mean"] = "max"


class Collect(Strict):
    checks: bool = True
    metrics: dict[str, str] = {}
    series: dict[str, SeriesReduction] = {}


class Sweep(Strict):
    name: str = Field(..., pattern=r"^[A-Za-z0-9_.\-]+$")
    description: str = ""
    scenario: str
    duration: float | None = Field(None, gt=0)
    seeds: int | Seeds | list[int] = 1
    seed: int = Field(0, ge=0)  # of the random axes' draws
    axes: list[Axis] = []
    variants: dict[str, Variant] = {"default": Variant()}
    collect: Collect = Collect()
    time_limit: float | None = Field(None, gt=0)  # s of wall time per run

    @field_validator("seeds")
    @classmethod
    def _seeds(cls, v):
        if isinstance(v, int) and v < 1:
            raise ValueError(f"seeds: at least one (got {v})")
        if isinstance(v, list) and (not v or min(v) < 0 or len(set(v)) != len(v)):
            raise ValueError("seeds: a non-empty list of distinct seeds >= 0")
        return v

    @field_validator("variants")
    @classmethod
    def _variants(cls, v):
        if not v:
            raise ValueError("variants: at least one")
        return v

    @model_validator(mode="after")
    def _distinct(self):
        keys = [k for a in self.axes for k in a.keys]
        if len(set(keys)) != len(keys):
            raise ValueError("axes: a key appears twice")
        columns = [a.column for a in self.axes]
        if len(set(columns)) != len(columns):
            raise ValueError("axes: two axes have the same name")
        names = set(self.collect.metrics) | set(self.collect.series)
        if len(names) != len(self.collect.metrics) + len(self.collect.series):
            raise ValueError("collect: a name is both a metric and a series")
        return self

    def seed_list(self) -> list[int]:
        s = self.seeds
        if isinstance(s, int):
            return list(range(s))
        if isinstance(s, Seeds):
            return list(range(s.start, s.start + s.count))
        return list(s)


def load_sweep(path: str | Path) -> tuple[Sweep, Path]:
    """Read and validate a sweep file; returns it and its folder (scenario paths are relative)."""
    path = Path(path)
    if not path.exists():
        raise ScenarioError(str(path), "", "no such sweep file")
    data = read_yaml(path)
    if not isinstance(data, dict):
        raise ScenarioError(str(path), "", "expected a mapping of sweep keys at the top level")
    try:
        return Sweep.model_validate(data), path.parent
    except ValidationError as exc:
        raise error_from_validation(exc, str(path)) from None
