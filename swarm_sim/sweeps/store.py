"""A sweep's folder: ``runs.jsonl`` (one line per finished run, appended as runs finish, so an
interrupted sweep keeps them and resumes after them), ``results.csv`` (the table, one row per
run), ``statistics.csv``, ``comparisons.csv`` and ``sweep.json`` (what was run, provenance)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

NOT_FINISHED = {"interrupted"}  # a run stopped by the sweep's own interruption: redone on resume


def read_rows(out: Path) -> list[dict]:
    """The finished runs recorded so far (the last line per id; a torn last line is ignored)."""
    path = out / "runs.jsonl"
    rows: dict[str, dict] = {}
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue
            if row.get("status") not in NOT_FINISHED:
                rows[row["id"]] = row
    return list(rows.values())


class RowLog:
    """Appends rows to runs.jsonl, one flushed line each."""

    def __init__(self, out: Path):
        out.mkdir(parents=True, exist_ok=True)
        self._f = (out / "runs.jsonl").open("a")

    def add(self, row: dict) -> None:
        self._f.write(json.dumps({k: _plain(v) for k, v in row.items() if k != "traceback"}) + "\n")
        self._f.flush()

    def close(self) -> None:
        self._f.close()


def _plain(v):
    return None if isinstance(v, float) and not math.isfinite(v) else v


def write_csv(path: Path, rows: list[dict], first: list[str] | None = None) -> None:
    """A CSV of the rows, columns in first-seen order (``first`` leading); missing cells empty."""
    cols = list(first or [])
    for r in rows:
        cols += [k for k in r if k not in cols and k != "traceback"]
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in cols})
