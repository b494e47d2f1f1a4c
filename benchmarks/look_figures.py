"""The pictures of docs/looking-at-a-run.md, generated from real runs: the rerun viewer's
screenshot of the default scenario's recording (headless: ``xvfb-run`` and a software Vulkan
driver; skipped with a message without them) and ``swarm-sim plot`` figures of the default
scenario, of seed 004 against its baseline, and of seed 002.

    python benchmarks/look_figures.py [--reuse]

Runs into ``runs/`` (``--reuse``: keep run folders that exist) and writes ``docs/images/``.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")

ROOT = Path(__file__).resolve().parents[1]
IMAGES = ROOT / "docs" / "images"
RUNS = {"default": True, "seed004_quadrotor_swarm": False, "seed004_quadrotor_swarm_baseline": False,
        "seed002_remus_school_seamount_ci": False}  # name -> recorded
FIGURES = {  # image name -> (run folders, figure stem)
    "default_trajectories_top": (["default"], "trajectories_top"),
    "default_errors": (["default"], "errors"),
    "seed004_vs_baseline_top": (["seed004_quadrotor_swarm", "seed004_quadrotor_swarm_baseline"],
                                "trajectories_top"),
    "seed004_vs_baseline_errors": (["seed004_quadrotor_swarm", "seed004_quadrotor_swarm_baseline"], "errors"),
    "seed002_trajectories_top": (["seed002_remus_school_seamount_ci"], "trajectories_top"),
    "seed002_signals_auv1": (["seed002_remus_school_seamount_ci"], "signals_auv1"),
}


def run(name: str, record: bool, reuse: bool) -> Path:
    out = ROOT / "runs" / name
    if not (reuse and (out / "timeseries.npz").exists() and (not record or (out / "recording.rrd").exists())):
        args = [sys.executable, "-m", "swarm_sim.cli", "run", name, "--out", str(out)]
        subprocess.run(args + ([] if record else ["--no-record"]), cwd=ROOT, check=False)
    return out


def screenshot(recording: Path, image: Path) -> bool:
    """The rerun viewer's screenshot of a recording, 1600 x 1000, downscaled to a JPEG."""
    if not (shutil.which("xvfb-run") and shutil.which("rerun")):
        print("xvfb-run or the rerun viewer missing: no screenshot")
        return False
    raw = image.with_suffix(".raw.png")
    subprocess.run(["xvfb-run", "-a", "rerun", "--screenshot-to", str(raw), "--window-size", "1600x1000",
                    str(recording)], capture_output=True, timeout=300, check=False)
    if not raw.exists():
        print("the viewer wrote no screenshot")
        return False
    from PIL import Image

    img = Image.open(raw).convert("RGB")
    img.thumbnail((1600, 1000))
    img.save(image, quality=85)
    raw.unlink()
    return True


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reuse", action="store_true")
    args = p.parse_args(argv)
    from swarm_sim.evaluation import figures as F

    IMAGES.mkdir(parents=True, exist_ok=True)
    folders = {name: run(name, rec, args.reuse) for name, rec in RUNS.items()}
    if screenshot(folders["default"] / "recording.rrd", IMAGES / "default_rerun.jpg"):
        print("wrote default_rerun.jpg")
    plt = F._plt()
    for image, (names, stem) in FIGURES.items():
        fig = F.figures([F.Run(folders[n]) for n in names])[stem]
        fig.tight_layout()
        fig.savefig(IMAGES / f"{image}.png", dpi=90)
        plt.close("all")
        print(f"wrote {image}.png")


if __name__ == "__main__":
    main()
