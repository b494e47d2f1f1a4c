"""benchmarks/report.py puts the previous report's figures beside the new ones: its parser of a
report, checked on a report in the format it writes."""

from pathlib import Path

from tests.scripts import load_script

ROOT = Path(__file__).resolve().parents[1]

REPORT = """# Benchmarks

## Whole scenarios

| scenario | vehicles | simulated | recorded | no recording | physics only | floor step | wall / floor |
|---|---:|---:|---:|---:|---:|---:|---:|
| default | 4 | 90 s | 27.6x | 31.4x | 255.8x | 5.1 µs | 14.1 |
| seed003_remus_line | 3 | 30 s | 62.8x | 86.2x | 1115.2x | 5.3 µs | 29.9 |

## Against the targets

| target | measured | goal | met |
|---|---:|---:|:---:|
| physics step / floor step, 5 marine vehicles | 1.47 | ≤ 1.5 | yes |
| `default` with recording, x real time | 27.57 | ≥ 100 | no |
"""


def test_the_report_reads_back_the_previous_figures_it_shows_beside_the_new(tmp_path):
    report = load_script(ROOT / "benchmarks" / "report.py", "report_under_test")
    doc = tmp_path / "benchmarks.md"
    doc.write_text(REPORT)
    prev = report.previous_figures(doc)
    assert prev["scenarios"] == {"default": ("27.6x", "5.1 µs"),
                                 "seed003_remus_line": ("62.8x", "5.3 µs")}
    # a target of its own row first, else a scenario's recorded factor from the scenarios table
    assert report._previous_target("`default` with recording, x real time", prev) == "27.57"
    assert report._previous_target("`seed003_remus_line` with recording, x real time", prev) == "62.8"
    assert report._previous_target("physics step / floor step, 5 marine vehicles", prev) == "1.47"
    assert report._previous_target("Gymnasium environment, 1 USV, steps/s", prev) == "–"
    assert report.previous_figures(tmp_path / "missing.md") == {"scenarios": {}, "targets": {}}
