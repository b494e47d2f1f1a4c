"""The results tables of docs/sweeps.md and docs/mission.md, generated from the shipped sweeps'
folders.

Runs each shipped sweep (sweeps/<name>.yaml) into sweeps_out/<name>/, resuming what is there
(``--fresh`` starts over), and writes its tables into its page (:data:`SWEEPS`) between the
markers ``<!-- BEGIN generated: <name> -->`` and ``<!-- END generated: <name> -->``; a sweep with
a ``plots`` page also gets its figures (the sweep's own plots) in docs/images/.

    python benchmarks/sweep_reports.py seed000_controllers seed002_sonar_range [--fresh] [--workers 2]
    python benchmarks/sweep_reports.py mission_patterns --workers 2
    python benchmarks/sweep_reports.py seed000_event_triggered seed002_event_triggered \
        mission_event_triggered --workers 2
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")
sys.path.insert(0, str(Path(__file__).resolve().parent))

from seed_reports import write_tables  # noqa: E402

from swarm_sim.sweeps import load_sweep, run_sweep  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SWEEPS = {"seed000_controllers": "sweeps.md", "seed002_sonar_range": "sweeps.md",
          "mission_patterns": "mission.md", "seed000_propeller_lost": "faults.md",
          "seed002_sonar_lost": "faults.md", "seed004_rotor_lost": "faults.md",
          "seed003_blackout": "faults.md", "seed000_event_triggered": "communication.md",
          "seed002_event_triggered": "communication.md", "mission_event_triggered": "communication.md"}

# sweeps of broadcasting policies: a row per variant, and where the swarm starts to fail: the value
# judged, its bound (None: the first variant's value on the same seed), "below" or "above" it,
# a relative margin on that bound, and what the bound is
POLICY_TABLES = {
    "seed000_event_triggered": ("rms_error_after_20s", None, "below", 0.10,
                                "10 % of the paper's link's (periodic_ideal, same seed)"),
    "seed002_event_triggered": ("rms_distance_error", None, "below", 0.25,
                                "25 % of the paper's link's (periodic_ideal, same seed)"),
    "mission_event_triggered": ("targets_found", None, "above", 0.0,
                                "the shipped links' (periodic_ideal, same seed), at least"),
}


def _ci(m, lo, hi, spec=".3g") -> str:
    if m is None or m != m:
        return "n/a"
    if lo is None or lo != lo:
        return f"{m:{spec}}"
    return f"{m:{spec}} [{lo:{spec}}, {hi:{spec}}]"


def _p(p) -> str:
    return "n/a" if p is None or p != p else f"{p:.2g}"


def variants_table(result, sweep) -> str:
    """Per variant: every chosen value's mean [95 % CI] over the seeds; then each variant against
    the first on the same seeds."""
    values = list(sweep.collect.series) + list(sweep.collect.metrics)
    variants = list(sweep.variants)
    stats = {(s["variant"], s["value"]): s for s in result.statistics}
    paired_heads = [f"{v} - {variants[0]} (paired) | t-test p | Wilcoxon p" for v in variants[1:]]
    lines = ["| value | " + " | ".join(f"{v} (mean [95 % CI])" for v in variants) + " | "
             + " | ".join(paired_heads) + " |",
             "|---|" + "---|" * (len(variants) + 3 * (len(variants) - 1))]
    comps = {(c["variant"], c["value"]): c for c in result.comparisons}
    for value in values:
        cells = [_ci(stats[(v, value)]["mean"], stats[(v, value)]["ci_low"], stats[(v, value)]["ci_high"])
                 for v in variants]
        for v in variants[1:]:
            c = comps[(v, value)]
            cells += [_ci(c["mean_difference"], c["ci_low"], c["ci_high"]), _p(c["t_test_p"]),
                      _p(c["wilcoxon_p"])]
        lines.append(f"| `{value}` | " + " | ".join(cells) + " |")
    n = {s["variant"]: s["n"] for s in result.statistics}
    status = {}
    for r in result.rows:
        status.setdefault(r["variant"], {}).setdefault(r["status"], 0)
        status[r["variant"]][r["status"]] += 1
    lines.append("")
    lines.append("Runs: " + "; ".join(f"{v}: {n.get(v, 0)} seeds, " + ", ".join(
        f"{k} {c}" for k, c in sorted(status.get(v, {}).items())) for v in variants) + ".")
    return "\n".join(lines)


def axis_table(result, sweep) -> str:
    """Per point of the (one) axis, and per variant if there are several: every chosen value's
    mean [95 % CI] over the seeds; then, with variants, each against the first on the same
    seeds at each point (mean difference [95 % CI], paired t-test p)."""
    axis = sweep.axes[0].column
    values = list(sweep.collect.series) + list(sweep.collect.metrics)
    variants = list(sweep.variants)
    several = len(variants) > 1
    points = sorted({s[axis] for s in result.statistics})
    stats = {(s["variant"], s[axis], s["value"]): s for s in result.statistics}
    head = f"| {axis} | " + ("variant | " if several else "")
    lines = [head + " | ".join(f"`{v}`" for v in values) + " | runs (not ok) |",
             "|---|" + ("---|" if several else "") + "---|" * (len(values) + 1)]
    for pt in points:
        for var in variants:
            cells = [_ci(*(stats[(var, pt, v)][k] for k in ("mean", "ci_low", "ci_high"))) for v in values]
            first = stats[(var, pt, values[0])]
            lines.append(f"| {pt:g} | " + (f"{var} | " if several else "") + " | ".join(cells)
                         + f" | {first['runs']} ({first['not_ok']}) |")
    if several:
        comps = {(c["variant"], c[axis], c["value"]): c for c in result.comparisons}
        lines += ["", f"| {axis} | value | " + " | ".join(f"{v} - {variants[0]} (paired) | t-test p"
                                                        for v in variants[1:]) + " |",
                  "|---|---|" + "---|---|" * (len(variants) - 1)]
        for pt in points:
            for value in values:
                cells = []
                for v in variants[1:]:
                    c = comps[(v, pt, value)]
                    cells += [_ci(c["mean_difference"], c["ci_low"], c["ci_high"]), _p(c["t_test_p"])]
                lines.append(f"| {pt:g} | `{value}` | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def policies_table(result, sweep, judged: tuple) -> str:
    """One row per variant (a broadcasting policy): every chosen value's mean [95 % CI] over
    the seeds; then which variants keep the judged value within its bound in every seed and
    which do not."""
    values = list(sweep.collect.metrics) + list(sweep.collect.series)
    stats = {(s["variant"], s["value"]): s for s in result.statistics}
    lines = ["| variant | " + " | ".join(f"`{v}`" for v in values) + " | runs (not ok) |",
             "|---|" + "---|" * (len(values) + 1)]
    for var in sweep.variants:
        cells = [_ci(*(stats[(var, v)][k] for k in ("mean", "ci_low", "ci_high"))) for v in values]
        first = stats[(var, values[0])]
        lines.append(f"| {var} | " + " | ".join(cells) + f" | {first['runs']} ({first['not_ok']}) |")
    value, bound, sense, margin, what = judged
    first = list(sweep.variants)[0]
    seeds = {(r["variant"], r["seed"]): r.get(value) for r in result.rows}

    def holds(var):  # every seed within the bound (or, without one, the first variant's)
        pairs = [(x, bound if bound is not None else seeds.get((first, seed)))
                 for (v, seed), x in seeds.items() if v == var]
        if not pairs or any(x is None or x != x or b is None for x, b in pairs):
            return False
        if sense == "below":
            return all(x <= b * (1 + margin) for x, b in pairs)
        return all(x >= b * (1 - margin) for x, b in pairs)

    ok = [v for v in sweep.variants if holds(v)]
    bad = [v for v in sweep.variants if v not in ok]
    limit = f" ({bound:g})" if bound is not None else ""
    lines += ["", f"`{value}` within {what}{limit}, in every seed: " + (", ".join(ok) or "none")
              + "; not: " + (", ".join(bad) or "none") + "."]
    return "\n".join(lines)


def runs_table(result, sweep, columns: list[str]) -> str:
    """One row per run (variant and seed): the chosen columns and the run's status."""
    lines = ["| variant | seed | " + " | ".join(f"`{c}`" for c in columns) + " | status |",
             "|---|---:|" + "---:|" * len(columns) + "---|"]
    order = {v: k for k, v in enumerate(sweep.variants)}
    for r in sorted(result.rows, key=lambda r: (order.get(r["variant"], 0), r["seed"])):
        cells = ["n/a" if r.get(c) is None else f"{r[c]:.4g}" for c in columns]
        lines.append(f"| {r['variant']} | {r['seed']} | " + " | ".join(cells) + f" | {r['status']} |")
    return "\n".join(lines)


# sweeps whose page also lists every run: the columns
RUN_TABLES = {"mission_patterns": ["targets_found", "time_all_found", "surface_coverage", "seabed_coverage",
                                   "false_contacts", "acoustic_lost"]}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("sweeps", nargs="+", choices=SWEEPS)
    p.add_argument("--fresh", action="store_true", help="delete the sweeps' folders first")
    p.add_argument("--workers", type=int)
    args = p.parse_args(argv)
    for name in args.sweeps:
        out = ROOT / "sweeps_out" / name
        if args.fresh:
            shutil.rmtree(out, ignore_errors=True)
        path = ROOT / "sweeps" / f"{name}.yaml"
        sweep, base = load_sweep(path)
        result = run_sweep(sweep, base, out, workers=args.workers, source=str(path))
        if name in POLICY_TABLES:
            table = policies_table(result, sweep, POLICY_TABLES[name])
        else:
            table = axis_table(result, sweep) if sweep.axes else variants_table(result, sweep)
        if name in RUN_TABLES:
            table += "\n\nEvery run:\n\n" + runs_table(result, sweep, RUN_TABLES[name])
        write_tables(ROOT / "docs" / SWEEPS[name], {name: table},
                     f"generated by python benchmarks/sweep_reports.py {name}")
        print(f"\n{name}\n{table}")


if __name__ == "__main__":
    main()
