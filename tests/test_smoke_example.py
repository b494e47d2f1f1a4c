"""The worked example of docs/smoke-tests.md: the user repository is built from the page's own
files, and the commands the page gives run in it and say what the page says they say."""

import os
import re
import subprocess
import sys
from pathlib import Path

import yaml

from tests.test_smoke import COMMAND

PAGE = Path(__file__).resolve().parents[1] / "docs" / "smoke-tests.md"
FILE_BLOCK = re.compile(r"^`([^`\s]+)`:\n\n```[a-z]*\n(.*?)```", re.S | re.M)


def build(root: Path) -> dict[str, str]:
    """Write every file the page shows (a line naming it, then its block) under ``root``."""
    files = {m.group(1): m.group(2) for m in FILE_BLOCK.finditer(PAGE.read_text())}
    for name, text in files.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(text)
    return files


def user_env() -> dict:
    return {k: v for k, v in os.environ.items() if k not in ("SWARM_SIM_MODELS", "PYTEST_ADDOPTS")}


def test_the_page_shows_a_whole_repository(tmp_path):
    files = build(tmp_path)
    model = "models/heavy_quad/"
    assert set(files) == {"pyproject.toml", model + "heavy_quad.xml", model + "scene.xml",
                          model + "README.md", "controllers/waypoint_pd.py", "scenarios/patrol.yaml",
                          "tests/test_physics.py", ".github/workflows/ci.yml"}
    workflow = yaml.safe_load(files[".github/workflows/ci.yml"])
    steps = [s.get("run", "") for s in workflow["jobs"]["physics"]["steps"]]
    assert "swarm-sim smoke --junit smoke.xml" in steps and "python -m pytest -q" in steps


def test_swarm_sim_smoke_at_its_defaults_passes_in_it_as_printed(tmp_path):
    build(tmp_path)
    r = subprocess.run(COMMAND + ["smoke"], cwd=tmp_path, env=user_env(), capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    printed = PAGE.read_text().split("prints:\n\n```\n")[1].split("```")[0].splitlines()
    seen = r.stdout.splitlines()
    assert len(seen) == len(printed)
    for page_line, line in zip(printed, seen):  # the page elides the numbers with "..."
        parts = [re.escape(p) for p in page_line.split("...")]
        assert re.fullmatch(".*".join(parts), line), (page_line, line)


def test_its_own_pytest_passes_with_the_fixtures(tmp_path):
    build(tmp_path)
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"], cwd=tmp_path,
                       env=user_env(), capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "3 passed" in r.stdout
    marked = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-m", "smoke",
                             "-W", "error::pytest.PytestUnknownMarkWarning"], cwd=tmp_path, env=user_env(),
                            capture_output=True, text=True, timeout=600)
    assert marked.returncode == 0 and "1 passed, 2 deselected" in marked.stdout, marked.stdout  # the marker


def test_its_scenario_runs_from_the_shell_as_the_page_says(tmp_path):
    build(tmp_path)
    r = subprocess.run(COMMAND + ["run", "scenarios/patrol.yaml", "--no-record"], cwd=tmp_path,
                       env={**user_env(), "SWARM_SIM_MODELS": "models"}, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.count("[PASS]") == 2
