"""Vehicle model registry: the model folders shipped in this package (and those on
``SWARM_SIM_MODELS``) and the named parameters in their MJCF.

A model folder ``<name>/`` holds ``<name>.xml`` (the vehicle, no free joint), ``scene.xml``,
``assets/`` and ``README.md``. Its physical parameters are MJCF ``<custom><numeric>`` fields read
by name; ``<custom><text name="adapter">`` names the Python adapter that drives it.

A scenario overrides any named parameter of one instance (:func:`apply_overrides`), so one model
family gives a heterogeneous fleet and a Monte Carlo study can perturb coefficients.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import mujoco
import numpy as np
from dm_control import mjcf

MODELS_DIR = Path(str(resources.files(__name__)))  # the shipped model folders (package data)


def model_dirs() -> dict[str, Path]:
    """Every model folder: the built-in ``models/`` plus those on ``SWARM_SIM_MODELS`` (os.pathsep list)."""
    roots = [MODELS_DIR] + [Path(p) for p in os.environ.get("SWARM_SIM_MODELS", "").split(os.pathsep)
                            if p]
    found: dict[str, Path] = {}
    for root in roots:
        if not root.is_dir():
            continue
        for d in sorted(root.iterdir()):
            if (d / f"{d.name}.xml").is_file():
                found.setdefault(d.name, d)
    return found


def available_models() -> list[str]:
    return sorted(model_dirs())


def model_path(name: str) -> Path:
    dirs = model_dirs()
    if name not in dirs:
        raise ValueError(f"unknown vehicle model {name!r}; available: {', '.join(sorted(dirs))}")
    return dirs[name] / f"{name}.xml"


def load_model(name: str) -> mjcf.RootElement:
    """A fresh MJCF tree of the model (each call parses again, so overrides stay per instance)."""
    return mjcf.from_path(str(model_path(name)))


@dataclass(frozen=True)
class Variant:
    """One model with one set of overrides, parsed once per process (:func:`variant`).

    ``root`` is the MJCF tree (read-only: it is shared by every vehicle of this variant);
    ``spec`` the same model as a ``mujoco.MjSpec`` that worlds attach copies of; ``assets`` the
    files its meshes name (file name -> bytes)."""

    root: mjcf.RootElement
    spec: mujoco.MjSpec
    assets: dict


def variant(name: str, overrides: dict | None = None, where: str = "overrides") -> Variant:
    """The model ``name`` with ``overrides`` applied (:func:`apply_overrides`; errors name
    ``where``), parsed once per process and kept for reuse (dm_control's parser costs ~70 ms a
    model; a world of 100 vehicles of two models parses two). The cache holds the 64 variants used
    last and follows edits of the model file (its modification time is part of the key)."""
    path = model_path(name)
    key = (str(path), path.stat().st_mtime_ns,
           json.dumps(overrides or {}, sort_keys=True, default=_as_list))
    found = _VARIANTS.pop(key, None)
    if found is None:
        root = mjcf.from_path(str(path))
        apply_overrides(root, dict(overrides or {}), where=where)
        root_body(root)
        assets = root.get_assets()
        found = Variant(root, mujoco.MjSpec.from_string(root.to_xml_string(), assets), assets)
        while len(_VARIANTS) >= _VARIANTS_KEPT:
            _VARIANTS.pop(next(iter(_VARIANTS)))
    _VARIANTS[key] = found  # the newest last: the oldest goes first
    return found


_VARIANTS: dict[tuple, Variant] = {}
_VARIANTS_KEPT = 64


def _as_list(value):
    return np.asarray(value, float).tolist()


def root_body(root: mjcf.RootElement):
    """The vehicle's single top-level body; it must sit at the model origin, unrotated."""
    bodies = root.worldbody.body
    if len(bodies) != 1:
        raise ValueError(f"model {root.model!r}: expected one top-level body, found {len(bodies)}")
    body = bodies[0]
    for attr in ("pos", "quat", "euler", "axisangle", "xyaxes", "zaxis"):
        value = getattr(body, attr)
        if value is not None and attr == "pos" and np.allclose(value, 0):
            continue
        if value is not None and attr == "quat" and np.allclose(value, [1, 0, 0, 0]):
            continue
        if value is not None:
            raise ValueError(f"model {root.model!r}: the root body must sit at the origin, unrotated "
                             f"(found {attr}={value})")
    return body


def numerics(root: mjcf.RootElement) -> dict[str, np.ndarray]:
    """All ``<custom><numeric>`` fields by (unprefixed) name."""
    out = {}
    if root.custom is not None:
        for el in root.custom.numeric:
            out[el.name] = np.atleast_1d(np.asarray(el.data, float))
    return out


def texts(root: mjcf.RootElement) -> dict[str, str]:
    """All ``<custom><text>`` fields by (unprefixed) name."""
    out = {}
    if root.custom is not None:
        for el in root.custom.text:
            out[el.name] = el.data
    return out


def overridable_keys(root: mjcf.RootElement) -> list[str]:
    body = root_body(root)
    keys = ["mass", "inertia", "com"] + sorted(numerics(root))
    keys += [f"{s.name}.pos" for s in body.find_all("site")]
    for a in root.actuator.general:
        keys += [f"{a.name}.ctrlrange", f"{a.name}.time_constant"]
    return keys


def apply_overrides(root: mjcf.RootElement, overrides: dict, where: str = "overrides") -> None:
    """Set named parameters of one instance before compilation.

    Keys: ``mass`` (kg), ``inertia`` (3 principal moments about the CG, kg m^2), ``com`` (m, body
    frame), any ``<numeric>`` name (e.g. ``Y_v|v|``, ``k_f``), ``<site>.pos`` (e.g. thruster
    layout ``prop_left.pos``), ``<actuator>.ctrlrange`` and ``<actuator>.time_constant`` (s).
    ``where`` names the source in error messages (file and key path).
    """
    body = root_body(root)
    inertial = body.inertial
    nums = {el.name: el for el in (root.custom.numeric if root.custom is not None else [])}
    sites = {s.name: s for s in body.find_all("site")}
    acts = {a.name: a for a in root.actuator.general}
    for key, value in overrides.items():
        arr = np.atleast_1d(np.asarray(value, float))
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{where}.{key}: expected finite numbers, got {value!r}")

        def need(n, key=key, arr=arr):
            if arr.size != n:
                raise ValueError(f"{where}.{key}: expected {n} number(s), got {arr.size}")

        if key == "mass":
            need(1)
            if arr[0] <= 0:
                raise ValueError(f"{where}.mass: expected a positive mass in kg, got {arr[0]}")
            inertial.mass = float(arr[0])
        elif key == "inertia":
            need(3)
            if np.any(arr <= 0):
                raise ValueError(f"{where}.inertia: expected 3 positive moments (kg m^2)")
            inertial.diaginertia = arr
            inertial.fullinertia = None
        elif key == "com":
            need(3)
            inertial.pos = arr
        elif key in nums:
            need(np.atleast_1d(nums[key].data).size)
            nums[key].data = arr
        elif key.endswith(".pos") and key[:-4] in sites:
            need(3)
            sites[key[:-4]].pos = arr
        elif key.endswith(".ctrlrange") and key[:-10] in acts:
            need(2)
            if arr[0] >= arr[1]:
                raise ValueError(f"{where}.{key}: expected [low, high] with low < high")
            acts[key[:-10]].ctrlrange = arr
        elif key.endswith(".time_constant") and key[:-14] in acts:
            need(1)
            if arr[0] <= 0:
                raise ValueError(f"{where}.{key}: expected a positive time constant in s")
            act = acts[key[:-14]]
            prm = np.zeros(10)
            prm[: np.size(act.dynprm)] = act.dynprm
            prm[0] = arr[0]
            act.dynprm = prm[:max(1, np.size(act.dynprm))]
        else:
            valid = ", ".join(overridable_keys(root))
            raise KeyError(f"{where}.{key}: model {root.model!r} has no parameter {key!r}; "
                           f"valid keys: {valid}")
