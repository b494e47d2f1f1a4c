"""Compare runs: one row per run folder from its summary.json.

Columns: the checks passed, the smallest obstacle clearance (m) and the worst RMS tracking error
(m, vehicles with their own path); for formations the convergence time (s, the slowest follower
to its tolerance), the RMS and max formation error after the scenario's ``evaluate_after``
(m, worst follower), the same of the heading error (rad) where the slots have a heading, and the
samples with hull contacts (all vehicles); the 2 % settling time of any named controller signal
(s, the slowest follower; ``settling``); and per command channel of the followers (or, without
a formation, of every controlled vehicle), averaged over them: the mean command after the
transient, the largest magnitude after it, the mean-square effort after it and the chattering
index after it (total variation per second). Where a run had faults (the scenario's
``faults:``), every row adds which started and when, the vehicles crashed or lost, and the
smallest gap between two vehicles, so runs with and without a fault read side by side.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from swarm_sim.evaluation.checks import tally


def row(summary: dict, settling: tuple[str, ...] = ()) -> dict:
    fe = summary["metrics"]["formation_error"]
    followers = list(fe)
    conv = [fe[v]["convergence_time"] for v in followers]
    controlled = followers or list(summary.get("controllers", {}))
    checks = summary.get("checks", [])
    clearance = [c.get("min") for c in summary["metrics"].get("obstacle_clearance", {}).values()]
    tracking = [x.get("rms") for x in summary["metrics"].get("tracking_error", {}).values()]
    out = {
        "run": summary["scenario"], "status": summary["status"],
        "controller": ", ".join(sorted({summary.get("controllers", {}).get(v, "?") for v in controlled})),
        "checks_passed": tally(checks),
        "min_clearance_m": min((c for c in clearance if c is not None), default=None),
        "tracking_rms_m": _worst(tracking),
        "after_s": fe[followers[0]]["after"] if followers else None,
        "convergence_time_s": None if any(c is None for c in conv) or not conv else max(conv),
        "rms_after_m": _worst(fe[v]["rms_after"] for v in followers),
        "max_after_m": _worst(fe[v]["max_after"] for v in followers),
    }
    if any("heading_rms_after" in fe[v] for v in followers):
        out["heading_rms_after_rad"] = _worst(fe[v].get("heading_rms_after") for v in followers)
        out["heading_max_after_rad"] = _worst(fe[v].get("heading_max_after") for v in followers)
    contacts = summary["metrics"].get("hull_contacts")
    if contacts is not None:
        out["hull_contact_samples"] = sum(contacts.values())
    signals = summary["metrics"].get("signals", {})
    for name in settling:
        times = [signals.get(v, {}).get(name, {}).get("settling_time") for v in controlled]
        out[f"{name}_settling_s"] = _worst(times)
    cmds = summary["metrics"]["commands"]
    channels = sorted({c for v in controlled if v in cmds for c in cmds[v]})
    for c in channels:
        vals = [cmds[v][c] for v in controlled if v in cmds and c in cmds[v]]
        for key, name in (("mean_after", "mean"), ("max_abs_after", "max_abs"),
                          ("effort_after", "effort"), ("chattering_after_per_s", "chattering")):
            xs = [x[key] for x in vals if x.get(key) is not None]
            out[f"{c}_{name}"] = float(np.mean(xs)) if xs else None
    return out


def _worst(values):
    """The largest of the values that exist (None where a window held no samples)."""
    xs = [x for x in values if x is not None]
    return max(xs) if xs else None


def table(rows: list[dict]) -> str:
    """A markdown table of the rows (union of their columns, in first-seen order)."""
    cols = []
    for r in rows:
        cols += [k for k in r if k not in cols]

    def fmt(x):
        if x is None:
            return "n/a"
        return f"{x:.3g}" if isinstance(x, float) else str(x)

    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(fmt(r.get(c)) for c in cols) + " |" for r in rows]
    return "\n".join(lines)


def compare(run_dirs: list[str | Path], settling: tuple[str, ...] = ()) -> list[dict]:
    summaries = [json.loads((Path(d) / "summary.json").read_text()) for d in run_dirs]
    rows = [row(s, settling) for s in summaries]
    if any("faults" in s for s in summaries):  # runs with and without faults side by side
        for r, s in zip(rows, summaries):
            r.update(fault_columns(s))
    for r, s in zip(rows, summaries):
        r.update(link_columns(s))
    return rows


def link_columns(summary: dict) -> dict:
    """What the links carried over the run: messages and bits per second on the air, and the
    share of link messages delivered (all networks)."""
    m = summary["metrics"].get("messages", {})
    nets = m.get("networks", {}).values()
    rates = [n.get("messages_per_second") for n in nets]
    bits = [n.get("bits_per_second") for n in nets]
    return {"messages_per_s": sum(rates) if rates and None not in rates else None,
            "bits_per_s": sum(bits) if bits and None not in bits else None,
            "delivered_fraction": m["delivered"] / m["sent"] if m.get("sent") else None}


def fault_columns(summary: dict) -> dict:
    """The faults that started (what, when) and the vehicles not ok at the end (crashed,
    lost), with the smallest gap between two vehicles (m): the columns a run with a fault adds
    to the table, "none" for a run without one."""
    started = [f"{f['text']} at {f['onset']:.1f} s" for f in summary.get("faults", [])
               if f["onset"] is not None]
    status = summary.get("vehicle_status", {})
    gap = summary["metrics"].get("min_separation", {}).get("min")
    return {"faults": "; ".join(started) or "none",
            "vehicles_not_ok": ", ".join(f"{v} {s}" for v, s in status.items() if s != "ok") or "none",
            "min_separation_m": gap}
