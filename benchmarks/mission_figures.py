"""The figures of docs/mission.md: the CI mission's coverage maps (run into runs/mission_search_ci,
or reused with --reuse) and the pattern study's plots, copied from the sweep's folder
(sweeps_out/mission_patterns/plots, written by ``python benchmarks/sweep_reports.py
mission_patterns``).

    python benchmarks/mission_figures.py [--reuse]
"""

from __future__ import annotations

import argparse
import os
import shutil
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")

from swarm_sim.evaluation.figures import Run, _plt  # noqa: E402
from swarm_sim.evaluation.mission_figures import coverage_maps  # noqa: E402
from swarm_sim.runtime.execute import execute, prepare  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
IMAGES = ROOT / "docs" / "images"
STUDY_PLOTS = {"time_all_found": "mission_patterns_time_all_found.png",
               "seabed_coverage": "mission_patterns_seabed_coverage.png"}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reuse", action="store_true", help="use an existing runs/mission_search_ci")
    args = p.parse_args(argv)
    run = ROOT / "runs" / "mission_search_ci"
    if not (args.reuse and (run / "summary.json").exists()):
        execute(prepare("mission_search_ci"), run, record=False)
    fig = coverage_maps(Run(run))
    fig.tight_layout()
    fig.savefig(IMAGES / "mission_ci_coverage.png", dpi=110)
    _plt().close(fig)
    plots = ROOT / "sweeps_out" / "mission_patterns" / "plots"
    for value, name in STUDY_PLOTS.items():
        found = sorted(plots.glob(f"*{value}*.png")) if plots.exists() else []
        if found:
            shutil.copyfile(found[0], IMAGES / name)
            print(f"copied {found[0].name} -> docs/images/{name}")
        else:
            print(f"no plot of {value} in {plots} (run the sweep first)")


if __name__ == "__main__":
    main()
