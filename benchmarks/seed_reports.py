"""The results tables of docs/seed000.md ... docs/seed004.md, generated from real runs.

Runs every scenario of a seed's study for its whole duration (two at a time, no recording) into
``runs/<scenario name>/``, or reuses those folders with ``--reuse``, computes the tables from
their ``summary.json`` and ``timeseries.npz``, and writes them into the doc between its
``<!-- BEGIN generated: ... -->`` and ``<!-- END generated: ... -->`` markers. After a physics
change, run it again instead of editing numbers by hand.

    python benchmarks/seed_reports.py seed000 seed001 seed002 seed003 seed004 [--runs runs] [--reuse]
"""

from __future__ import annotations

import argparse
import json
import os
import re
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "disable")

from swarm_sim.evaluation.checks import tally  # noqa: E402

DOCS = Path(__file__).resolve().parents[1] / "docs"
STUDIES = {
    "seed000": ["seed000_uav_usv_line", "seed000_uav_usv_line_baseline",
                "seed000_uav_usv_line_disturbed", "seed000_uav_usv_line_disturbed_baseline",
                "seed000_uav_usv_line_sea_state", "seed000_uav_usv_line_sea_state_baseline"],
    "seed001": ["seed001_cs2_formation", "seed001_cs2_formation_smc",
                "seed001_cs2_formation_scaled", "seed001_cs2_formation_scaled_smc",
                "seed001_cs2_formation_scaled_no_ado", "seed001_cs2_formation_scaled_paper_speed"],
    "seed003": ["seed003_remus_line", "seed003_remus_line_no_observer", "seed003_remus_circle",
                "seed003_remus_circle_no_observer", "seed003_remus_line_pure_cascade"],
    "seed004": ["seed004_quadrotor_swarm_open", "seed004_quadrotor_swarm",
                "seed004_quadrotor_swarm_seven", "seed004_quadrotor_swarm_disturbed",
                "seed004_quadrotor_swarm_baseline", "seed004_quadrotor_swarm_rotor_effects"],
    "seed002": ["seed002_remus_school_seamount", "seed002_remus_school_seamount_no_avoidance",
                "seed002_remus_school_seamount_paper_gains", "seed002_remus_school_seamount_ci"],
}
AUVS = ["auv1", "auv2", "auv3"]


def run_one(name: str, runs: str) -> str:
    from swarm_sim.runtime import execute, prepare

    out = Path(runs) / name
    execute(prepare(name), out, record=False)
    return name


def load(runs: Path, name: str) -> tuple[dict, dict]:
    d = runs / name
    return json.loads((d / "summary.json").read_text()), dict(np.load(d / "timeseries.npz"))


def fmt(x, spec=".3g", unit=""):
    return "n/a" if x is None or (isinstance(x, float) and not np.isfinite(x)) else f"{x:{spec}}{unit}"


def convergence(r: dict) -> str:
    """A compare row's convergence time, "never" if it did not settle."""
    return "never" if r["convergence_time_s"] is None else fmt(r["convergence_time_s"], ".1f", " s")


def checks_passed(summary: dict) -> str:
    return tally(summary["checks"])


# -- seed 000 ------------------------------------------------------------------------------------
def seed000_table(runs: Path) -> str:
    from swarm_sim.evaluation.compare import row

    lines = ["| run | controller | checks | convergence to 1 m | RMS after 20 s | max after 20 s | "
             "surge force (mean / max) | surge chattering | yaw moment (mean / max) | yaw chattering |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name in STUDIES["seed000"]:
        summary, _ = load(runs, name)
        r = row(summary)
        case = "disturbed" if "disturbed" in name else "sea state" if "sea_state" in name else "ideal"
        conv = convergence(r)
        lines.append(
            f"| {case} | {r['controller']} | {checks_passed(summary)} | {conv} | "
            f"{fmt(r['rms_after_m'], '.3g', ' m')} | {fmt(r['max_after_m'], '.3g', ' m')} | "
            f"{fmt(r['force_x_mean'], '.0f')} / {fmt(r['force_x_max_abs'], '.0f')} N | "
            f"{fmt(r['force_x_chattering'], '.3g')} N/s | {fmt(r['torque_z_mean'], '.2g')} / "
            f"{fmt(r['torque_z_max_abs'], '.2g')} N m | {fmt(r['torque_z_chattering'], '.2g')} N m/s |")
    return "\n".join(lines)


# -- seed 001 ------------------------------------------------------------------------------------
VESSELS = ["cs1", "cs2", "cs3", "cs4"]


def seed001_table(runs: Path) -> str:
    """The comparison: ``swarm-sim compare`` rows (with the settling time of the coupling gains
    s_i) and the largest heel of the four vessels."""
    from swarm_sim.evaluation.compare import row

    lines = ["| case | controller | checks | convergence to 5 cm | position RMS / max after | "
             "heading RMS / max after | samples with hull contact | s_i settling (2 %) | "
             "effort X / Y / N (mean square) | chattering X / Y / N | largest heel |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name in STUDIES["seed001"]:
        summary, ts = load(runs, name)
        r = row(summary, ("s",))
        case = ("scaled, paper's speeds" if "paper_speed" in name else "scaled, no ADO"
                if "no_ado" in name else "scaled" if "scaled" in name else "paper")
        case += f" (after {r['after_s']:.0f} s)"
        conv = convergence(r)
        heel = max(float(np.nanmax(np.abs(ts[f"{v}/rpy"][:, 0]))) for v in VESSELS)
        lines.append(
            f"| {case} | {r['controller']} | {checks_passed(summary)} | {conv} | "
            f"{fmt(r['rms_after_m'], '.2g')} / {fmt(r['max_after_m'], '.2g', ' m')} | "
            f"{fmt(r['heading_rms_after_rad'], '.2g')} / {fmt(r['heading_max_after_rad'], '.2g', ' rad')} | "
            f"{r['hull_contact_samples']} | {fmt(r['s_settling_s'], '.1f', ' s')} | "
            f"{fmt(r['force_x_effort'], '.3g')} N² / {fmt(r['force_y_effort'], '.3g')} N² / "
            f"{fmt(r['torque_z_effort'], '.3g')} N² m² | "
            f"{fmt(r['force_x_chattering'], '.3g')} N/s / {fmt(r['force_y_chattering'], '.3g')} N/s / "
            f"{fmt(r['torque_z_chattering'], '.3g')} N m/s | {np.rad2deg(heel):.0f}° |")
    lines.append("")
    lines.append("Effort and chattering are averaged over the four vessels, from `evaluate_after` on; "
                 "RMS and max are the worst vessel's.")
    return "\n".join(lines)


# -- seed 003 ------------------------------------------------------------------------------------
TRIO = ["leader", "follower1", "follower2"]


def _estimate_error(ts: dict, vid: str, signal: str, column: int, after: float) -> tuple[float, float]:
    """RMS of (observer estimate - the disturbance acting) and RMS of the disturbance, after."""
    t = ts["t"]
    w = t >= after
    est, true = ts[f"{vid}/signal/{signal}"][w], ts[f"{vid}/disturbance"][w, column]
    return float(np.sqrt(np.nanmean((est - true) ** 2))), float(np.sqrt(np.mean(true**2)))


def seed003_table(runs: Path) -> str:
    """With and without the disturbance observer: ``swarm-sim compare`` rows, the leader's own
    tracking, and how well the observers' estimates follow the disturbance acting."""
    from swarm_sim.evaluation.compare import row

    lines = ["| case | observer | checks | convergence to 0.6 m | formation RMS / max after 40 s | "
             "leader tracking RMS after 40 s | estimate error RMS, surge / yaw (disturbance RMS) | "
             "surge force effort / chattering | yaw moment effort / chattering |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name in STUDIES["seed003"]:
        summary, ts = load(runs, name)
        r = row(summary)
        case = ("line, pure cascade" if "pure_cascade" in name else "circle" if "circle" in name
                else "line")
        observer = "off" if "no_observer" in name else "on"
        conv = convergence(r)
        t = ts["t"]
        lead = ts["leader/tracking_error"][t >= 40.0]
        if observer == "on":
            eu = [_estimate_error(ts, v, "d_u_hat", 0, 20.0) for v in TRIO]
            er = [_estimate_error(ts, v, "d_r_hat", 5, 20.0) for v in TRIO]
            est = (f"{max(e for e, _ in eu):.2f} N / {max(e for e, _ in er):.2f} N m "
                   f"({eu[0][1]:.2f} N / {er[0][1]:.2f} N m)")
        else:
            est = "n/a"
        lines.append(
            f"| {case} | {observer} | {checks_passed(summary)} | {conv} | "
            f"{fmt(r['rms_after_m'], '.2f')} / {fmt(r['max_after_m'], '.2f', ' m')} | "
            f"{np.sqrt(np.mean(lead ** 2)):.2f} m | {est} | "
            f"{fmt(r['force_x_effort'], '.3g')} N² / {fmt(r['force_x_chattering'], '.3g')} N/s | "
            f"{fmt(r['torque_z_effort'], '.3g')} N² m² / {fmt(r['torque_z_chattering'], '.3g')} N m/s |")
    lines.append("")
    lines.append("Convergence: the slower follower; RMS and max: the worse follower; estimate errors: the "
                 "worst of the three vehicles, after 20 s; effort and chattering: the followers' mean.")
    return "\n".join(lines)


# -- seed 002 ------------------------------------------------------------------------------------
def _window(t, mask):
    return (float(t[mask][0]), float(t[mask][-1])) if mask.any() else None


def _max_in(t, x, lo, hi):
    sel = (t >= lo) & (t <= hi) & np.isfinite(x)
    return float(np.max(np.abs(x[sel]))) if sel.any() else None


def seed002_vehicles(runs: Path) -> str:
    """Per-AUV figures of the full run."""
    from swarm_sim.runtime import prepare

    name = STUDIES["seed002"][0]
    summary, ts = load(runs, name)
    plan = prepare(name)
    t = ts["t"]
    ids = plan.ids
    limit = np.deg2rad(plan.scenario.vehicles["auv1"].controller.params.get("fin_limit_deg", 15.0))
    rows = {k: [] for k in ("potential", "before", "during", "after", "clearance", "departure", "depth",
                            "weights", "saturated", "fin_rms", "chattering")}
    for vid in AUVS:
        def sig(s, vid=vid):
            return ts[f"{vid}/signal/{s}"]

        e = sig("distance_error")
        active = np.nan_to_num(sig("obstacle_cells")) > 0
        win = _window(t, active)
        rows["potential"].append(f"{win[0]:.0f}-{win[1]:.0f} s" if win else "never")
        rows["before"].append(fmt(_max_in(t, e, 300, 670), ".2f", " m"))
        rows["during"].append(fmt(_max_in(t, e, *win), ".1f", " m") if win else "n/a")
        rows["after"].append(fmt(_max_in(t, e, 1250, t[-1]), ".2f", " m"))
        d = ts["clearance/seamount"][:, ids.index(vid)]
        k = int(np.nanargmin(d))
        rows["clearance"].append(f"{d[k]:.1f} m ({t[k]:.0f} s)")
        pos = ts[f"{vid}/position"]
        ref = np.array([plan.paths[vid](ti).position for ti in t])
        vel = np.array([plan.paths[vid](ti).velocity for ti in t])
        if win:
            sel = (t >= win[0]) & (t <= win[1])
            along = vel[sel, :2] / np.linalg.norm(vel[sel, :2], axis=1, keepdims=True)
            rel = pos[sel] - ref[sel]
            side = np.abs(rel[:, 0] * along[:, 1] - rel[:, 1] * along[:, 0])
            rows["departure"].append(f"{rel[:, 2].max():.0f} m / {side.max():.0f} m")
        else:
            rows["departure"].append("n/a")
        rows["depth"].append(f"{-pos[:, 2].max():.0f}-{-pos[:, 2].min():.0f} m")
        change = []
        for w in ("W_ul_norm", "W_q_norm", "W_r_norm"):
            x = sig(w)
            x0 = x[np.isfinite(x)][0]
            change.append(f"{100 * np.nanmax(np.abs(x - x0)) / x0:.2g}")
        rows["weights"].append(", ".join(change) + " %")
        late = t > 100.0
        sat = [100 * np.mean(np.abs(sig(f)[late]) >= 0.999 * limit) for f in ("rudder", "stern")]
        rows["saturated"].append(f"{sat[0]:.0f}, {sat[1]:.0f} %")
        rms = [np.rad2deg(np.sqrt(np.nanmean(sig(f) ** 2))) for f in ("rudder", "stern")]
        rows["fin_rms"].append(f"{rms[0]:.1f}, {rms[1]:.1f} degrees")
        cmd = summary["metrics"]["commands"][vid]
        rows["chattering"].append(", ".join(f"{cmd[c]['chattering_per_s']:.3g}"
                                            for c in ("force_x", "rudder", "stern")))
    labels = {"potential": "potential active (occupied cells within the query radius)",
              "before": "max abs(p_e - c), 300-670 s (before)",
              "during": "max abs(p_e - c) while the potential is active",
              "after": "max abs(p_e - c) from 1250 s (after)",
              "clearance": "minimum clearance to the seamount (time)",
              "departure": "largest departure from its leader's path while avoiding: above / sideways",
              "depth": "depth range",
              "weights": "largest change of the norms of W_ul, W_q, W_r from their start",
              "saturated": "fins at their limit (rudder, stern; t > 100 s)",
              "fin_rms": "fin RMS (rudder, stern)",
              "chattering": "command chattering: thrust (N/s), rudder, stern (rad/s)"}
    lines = ["| | " + " | ".join(AUVS) + " |", "|---|" + "---|" * len(AUVS)]
    lines += [f"| {labels[k]} | " + " | ".join(v) + " |" for k, v in rows.items()]
    m = summary["metrics"]["messages"]
    lines.append("")
    lines.append(f"Messages: {m['sent']} sent, {m['dropped']} lost ({100 * m['dropped'] / m['sent']:.1f} %); "
                 f"checks passed: {checks_passed(summary)}; status `{summary['status']}`; "
                 f"{summary['real_time_factor']:.1f}x real time without recording.")
    return "\n".join(lines)


def seed002_variants(runs: Path) -> str:
    """One row per variant: checks, clearances, time on the terrain, largest pitch weights."""
    lines = ["| run | checks | min clearance auv1 / auv2 / auv3 | time with clearance < 0 (s) | "
             "largest abs(p_e - c) over the run | abs(p_e - c) at the end | largest abs(W_q) / its start |",
             "|---|---|---|---|---|---|---|"]
    for name in STUDIES["seed002"]:
        summary, ts = load(runs, name)
        t = ts["t"]
        dt = float(np.median(np.diff(t)))
        ids = [k.split("/")[0] for k in ts if k.endswith("/position")]
        d = ts["clearance/seamount"]
        clear = [float(np.nanmin(d[:, ids.index(v)])) for v in AUVS]
        ground = [float(np.sum(d[:, ids.index(v)] < 0) * dt) for v in AUVS]
        err = [float(np.nanmax(np.abs(ts[f"{v}/signal/distance_error"]))) for v in AUVS]
        end = [float(abs(ts[f"{v}/signal/distance_error"][-1])) for v in AUVS]
        wq = []
        for v in AUVS:
            x = ts[f"{v}/signal/W_q_norm"]
            wq.append(float(np.nanmax(x) / x[np.isfinite(x)][0]))
        label = name.removeprefix("seed002_remus_school_seamount").lstrip("_") or "full"
        lines.append(f"| {label} | {checks_passed(summary)} | "
                     + " / ".join(f"{c:.1f}" for c in clear) + " m | "
                     + " / ".join(f"{g:.0f}" for g in ground) + " | "
                     + " / ".join(f"{e:.1f}" for e in err) + " m | "
                     + " / ".join(f"{e:.1f}" for e in end) + " m | "
                     + " / ".join(f"{w:.2f}" for w in wq) + " |")
    return "\n".join(lines)


# -- seed 004 ------------------------------------------------------------------------------------
def _settled(t: np.ndarray, err: np.ndarray, tol: float, end: float) -> float | None:
    """First time after which ``err`` stays <= tol up to ``end`` (s); None if not by then."""
    from swarm_sim.evaluation.metrics import convergence_time

    w = t <= end
    return convergence_time(t[w], err[w], tol)


def _when(time: float | None) -> str:
    return "never" if time is None else f"{time:.1f} s"


def seed004_table(runs: Path) -> str:
    """Per run: the claims' figures. "Before the obstacles" ends at the first time any drone's
    proximity sensor reports an obstacle (the whole run in the open scenario)."""
    lines = ["| run | controller | checks | attitude within 0.05 rad from | formation within 0.5 m from | "
             "formation error at 4 s | RMS / max before the obstacles (from 10 s) | max while passing | "
             "re-formed (0.5 m) from | RMS / max after re-forming | min separation | min clearance | "
             "rotor speed RMS | chattering |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name in STUDIES["seed004"]:
        summary, ts = load(runs, name)
        t = ts["t"]
        ids = [k.split("/")[0] for k in ts if k.endswith("/position")]
        followers = [v for v in ids if v != "leader"]
        att = np.max([ts[f"{v}/signal/attitude_error"] for v in ids], axis=0)
        form = np.max([ts[f"{v}/formation_error"] for v in followers], axis=0)
        seen = np.max([ts[f"{v}/signal/obstacles_near"] for v in ids], axis=0) > 0
        first = float(t[np.argmax(seen)]) if seen.any() else float(t[-1])
        last = float(t[len(seen) - 1 - np.argmax(seen[::-1])]) if seen.any() else None
        cruise = (t >= 10.0) & (t <= first)
        passing = (t >= first) & (t <= last) if last is not None else np.zeros_like(t, bool)
        reform = _settled(t, form, 0.5, float(t[-1])) if last is not None else None
        after = t >= (reform if reform is not None else t[-1])
        clear = summary["metrics"]["obstacle_clearance"]
        cmds = summary["metrics"]["commands"]
        rms = np.sqrt(np.mean([c["effort_mean_square"] for v in cmds.values() for c in v.values()]))
        tv = np.mean([c["chattering_per_s"] for v in cmds.values() for c in v.values()])
        label = name.removeprefix("seed004_quadrotor_swarm").lstrip("_") or "pillars"
        controllers = ", ".join(sorted(set(summary["controllers"].values())))
        lines.append(
            f"| {label} | {controllers} | {checks_passed(summary)} | "
            f"{_when(_settled(t, att, 0.05, first))} | {_when(_settled(t, form, 0.5, first))} | "
            f"{form[np.searchsorted(t, 4.0)]:.2f} m | "
            f"{np.sqrt(np.mean(form[cruise] ** 2)):.2g} / {np.max(form[cruise]):.2g} m | "
            + (f"{np.max(form[passing]):.1f} m | " if passing.any() else "n/a | ")
            + ("n/a | " if last is None else f"{_when(reform)} | ")
            + (f"{np.sqrt(np.mean(form[after] ** 2)):.2g} / {np.max(form[after]):.2g} m | "
               if reform is not None else "n/a | ")
            + f"{summary['metrics']['min_separation']['min']:.2f} m | "
            + (f"{min(c['min'] for c in clear.values()):.2f} m | " if clear else "n/a | ")
            + f"{rms:.0f} rad/s | {tv:.0f} rad/s² |")
    lines.append("")
    lines.append("Attitude: the worst drone; formation: the worst follower; separation and clearance are "
                 "between surfaces (drones 0.3 m radius); rotor speed RMS and chattering (total variation "
                 "of the rotor-speed commands per second) are averaged over every rotor of every drone, "
                 "over the whole run.")
    return "\n".join(lines)


TABLES = {"seed000": {"seed000-results": seed000_table},
          "seed001": {"seed001-results": seed001_table},
          "seed003": {"seed003-results": seed003_table},
          "seed004": {"seed004-results": seed004_table},
          "seed002": {"seed002-vehicles": seed002_vehicles, "seed002-variants": seed002_variants}}


def write_tables(doc: Path, tables: dict[str, str], command: str) -> None:
    text = doc.read_text()
    for key, table in tables.items():
        pattern = re.compile(rf"(<!-- BEGIN generated: {key} -->\n).*?(<!-- END generated: {key} -->)", re.S)
        if not pattern.search(text):
            raise SystemExit(f"{doc}: no markers for {key}")
        body = f"<!-- {command}; do not edit by hand -->\n{table}\n"
        text = pattern.sub(lambda m, body=body: m.group(1) + body + m.group(2), text)
    doc.write_text(text)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("studies", nargs="+", choices=sorted(STUDIES))
    p.add_argument("--runs", default="runs", help="folder of the run folders")
    p.add_argument("--reuse", action="store_true", help="use existing run folders")
    args = p.parse_args(argv)
    runs = Path(args.runs)
    todo = [n for s in args.studies for n in STUDIES[s]
            if not (args.reuse and (runs / n / "summary.json").exists())]
    with ProcessPoolExecutor(max_workers=2) as pool:
        for name in pool.map(run_one, todo, [str(runs)] * len(todo)):
            print(f"ran {name}")
    for study in args.studies:
        tables = {key: fn(runs) for key, fn in TABLES[study].items()}
        write_tables(DOCS / f"{study}.md", tables, f"generated by python benchmarks/seed_reports.py {study}")
        for key, table in tables.items():
            print(f"\n{key}\n{table}")


if __name__ == "__main__":
    main()
