"""Deliberate breaks of the native physics step, to see which ones the smoke suite catches.

Each mutation edits one line of swarm-sim's compiled physics in a copy of the repository
(``swarm_sim/`` and ``tests/``; the model folders, scenarios and controllers are read from this
checkout), compiles it into a numba cache of its own and runs ``pytest -m smoke -x`` there. A
mutation is caught if the smoke suite fails; the table names the first test that failed.

    python -m tests.physics_mutations [--write] [--only NAME]

prints the table (markdown); ``--write`` also puts it into docs/smoke-tests.md between its
``mutations`` markers. Each mutation compiles the native step anew (2-4 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
KERNELS = "swarm_sim/native/kernels.py"
DOC = ROOT / "docs" / "smoke-tests.md"
BEGIN, END = "<!-- mutations:begin -->", "<!-- mutations:end -->"

# name: (what it breaks, file, the line as it is, the line broken)
MUTATIONS = {
    "buoyancy_low": (
        "calm-water buoyancy 1 % low", KERNELS,
        "w[2] += rg * V * up2 + rho * V * acc_all[i, 2]",
        "w[2] += 0.99 * rg * V * up2 + rho * V * acc_all[i, 2]"),
    "no_added_mass": (
        "added mass left out of the mass matrix", KERNELS,
        "M[addr[k]] += wet * g", "M[addr[k]] += 0.0 * g"),
    "half_hydrodynamics": (
        "damping, Coriolis and lift at half strength", KERNELS,
        "w[k] += wet * tau[k] + props[i, k]", "w[k] += 0.5 * wet * tau[k] + props[i, k]"),
    "reverse_thrust_ahead": (
        "propellers ahead with the astern thrust coefficient", KERNELS,
        "kt = prop_kpos[p] if rev >= 0 else prop_kneg[p]", "kt = prop_kneg[p]"),
    "rotor_thrust_high": (
        "rotor thrust and torques 2 % high", KERNELS,
        "acc += B[j, i, k] * (om[k] * om[k])", "acc += 1.02 * B[j, i, k] * (om[k] * om[k])"),
    "rotor_drag_sign": (
        "rotor drag pushing along the airspeed instead of against it", KERNELS,
        "w[c] += (-(c_rotor[j] * total) * (v[c] - along * rotor_axis[j, c])",
        "w[c] += ((c_rotor[j] * total) * (v[c] - along * rotor_axis[j, c])"),
    "hull_moment_sign": (
        "the hydrostatic roll moment's sign flipped (calm water)", KERNELS,
        "            w[3] += rg * (Sy * up2 - Sz * up1)\n            w[4] += rg * (Sz * up0 - Sx * up2)\n"
        "            w[5] += rg * (Sx * up1 - Sy * up0)\n        if m_fx[i, FX_WAVES]",
        "            w[3] -= rg * (Sy * up2 - Sz * up1)\n            w[4] += rg * (Sz * up0 - Sx * up2)\n"
        "            w[5] += rg * (Sx * up1 - Sy * up0)\n        if m_fx[i, FX_WAVES]"),
}


def mutated_copy(name: str, into: Path) -> Path:
    """A copy of ``swarm_sim/`` and ``tests/`` with mutation ``name`` applied (it must match once)."""
    _, file, before, after = MUTATIONS[name]
    for part in ("swarm_sim", "tests"):
        shutil.copytree(ROOT / part, into / part, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", into / "pyproject.toml")
    target = into / file
    text = target.read_text()
    if text.count(before) != 1:
        raise SystemExit(f"{name}: the line to break is found {text.count(before)} times in {file}")
    target.write_text(text.replace(before, after))
    return into


def run_smoke(copy: Path) -> tuple[bool, str, float]:
    """(caught, the first failing test or '', wall s) of ``pytest -m smoke -x`` in the copy."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(copy / ".numba"), "MUJOCO_GL": "disable"}
    env.pop("SWARM_SIM_MODELS", None)
    t0 = time.perf_counter()
    command = [sys.executable, "-m", "pytest", "-q", "-m", "smoke", "-x", "-p", "no:cacheprovider"]
    out = subprocess.run(command, cwd=copy, env=env, capture_output=True, text=True)
    failed = re.findall(r"^FAILED (\S+)", out.stdout, re.M)
    if out.returncode not in (0, 1):
        raise SystemExit(f"pytest could not run (exit {out.returncode}):\n"
                         f"{out.stdout[-3000:]}{out.stderr[-2000:]}")
    return out.returncode == 1, failed[0] if failed else "", time.perf_counter() - t0


def table(rows: list[tuple[str, str, bool, str]]) -> str:
    lines = ["| mutation | what it breaks | caught | first test failed |", "|---|---|---|---|"]
    for name, what, caught, test in rows:
        first = f"`{test}`" if test else ""
        lines.append(f"| `{name}` | {what} | {'yes' if caught else '**no**'} | {first} |")
    caught = sum(r[2] for r in rows)
    return "\n".join(lines) + f"\n\n{caught} of {len(rows)} caught.\n"


def write_doc(text: str) -> None:
    doc = DOC.read_text()
    start, end = doc.index(BEGIN) + len(BEGIN), doc.index(END)
    DOC.write_text(doc[:start] + "\n" + text + doc[end:])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--write", action="store_true", help="put the table into docs/smoke-tests.md")
    ap.add_argument("--only", action="append", choices=sorted(MUTATIONS), help="these mutations only")
    args = ap.parse_args(argv)
    rows = []
    for name in args.only or list(MUTATIONS):
        with tempfile.TemporaryDirectory(prefix=f"mutation_{name}_") as tmp:
            caught, test, wall = run_smoke(mutated_copy(name, Path(tmp)))
        rows.append((name, MUTATIONS[name][0], caught, test))
        print(f"{name}: {'caught by ' + test if caught else 'NOT caught'} ({wall:.0f} s)", flush=True)
    text = table(rows)
    print(text)
    if args.write:
        write_doc(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
