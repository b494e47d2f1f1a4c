"""Statistics of a sweep's table: per parameter point and variant the mean, standard deviation
and 95 % confidence interval of every collected value (Student's t over the seeds); and paired
comparisons of each variant with the first on the same points and seeds (mean difference with
its t interval, the paired t-test and the Wilcoxon signed-rank test)."""

from __future__ import annotations

import math

import numpy as np
from scipy import stats as sps

FIXED = ("id", "variant", "seed", "status", "message", "wall_s", "traceback")


def value_columns(rows: list[dict], axes: list[str]) -> list[str]:
    """The collected columns (numbers; None where a run had none), in first-seen order."""
    cols: list[str] = []
    for r in rows:
        for k, v in r.items():
            numeric = v is None or isinstance(v, (int, float))
            if numeric and k not in FIXED and k not in axes and k not in cols:
                cols.append(k)
    return cols


def _num(v) -> float:
    return math.nan if v is None else float(v)


def mean_ci(x, level: float = 0.95) -> tuple[float, float, float, float, int]:
    """(mean, sample standard deviation, CI low, CI high, n) of the finite values of x."""
    x = np.asarray([v for v in map(_num, x) if np.isfinite(v)], float)
    n = len(x)
    if n == 0:
        return (math.nan,) * 4 + (0,)
    m = float(np.mean(x))
    if n == 1:
        return m, math.nan, math.nan, math.nan, 1
    sd = float(np.std(x, ddof=1))
    half = float(sps.t.ppf(0.5 + level / 2, n - 1)) * sd / math.sqrt(n)
    return m, sd, m - half, m + half, n


def _key(row: dict, axes: list[str]) -> tuple:
    return tuple(repr(row.get(a)) for a in axes)


def summarize(rows: list[dict], axes: list[str]) -> list[dict]:
    """One row per (point, variant) and collected value: n, mean, std, ci_low, ci_high; also the
    number of runs and how many did not end ``ok``."""
    cols = value_columns(rows, axes)
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((_key(r, axes), r["variant"]), []).append(r)
    out = []
    for (_, variant), members in groups.items():
        point = {a: members[0].get(a) for a in axes}
        failed = sum(m["status"] != "ok" for m in members)
        for c in cols:
            m, sd, lo, hi, n = mean_ci([_num(m.get(c)) for m in members])
            out.append({**point, "variant": variant, "value": c, "runs": len(members),
                        "not_ok": failed, "n": n, "mean": m, "std": sd, "ci_low": lo, "ci_high": hi})
    return out


def paired(rows: list[dict], axes: list[str], variants: list[str]) -> list[dict]:
    """Each variant against the first, per point and collected value, on the seeds both have a
    finite value for: mean of (variant - first), its 95 % t interval, and the two-sided p-values
    of the paired t-test and of Wilcoxon's signed-rank test."""
    if len(variants) < 2:
        return []
    cols = value_columns(rows, axes)
    by = {(_key(r, axes), r["variant"], r["seed"]): r for r in rows}
    points = {_key(r, axes): {a: r.get(a) for a in axes} for r in rows}
    ref = variants[0]
    out = []
    for pk, point in points.items():
        for other in variants[1:]:
            seeds = sorted({s for (k, v, s) in by if k == pk and v == other}
                           & {s for (k, v, s) in by if k == pk and v == ref})
            for c in cols:
                d = [_num(by[(pk, other, s)].get(c)) - _num(by[(pk, ref, s)].get(c)) for s in seeds]
                d = np.asarray([x for x in d if np.isfinite(x)], float)
                m, sd, lo, hi, n = mean_ci(d)
                t_p = w_p = math.nan
                if n >= 2 and sd > 0:
                    t_p = float(sps.ttest_1samp(d, 0.0).pvalue)
                    w_p = float(sps.wilcoxon(d).pvalue) if np.any(d != 0) else math.nan
                out.append({**point, "variant": other, "against": ref, "value": c, "n": n,
                            "mean_difference": m, "ci_low": lo, "ci_high": hi,
                            "t_test_p": t_p, "wilcoxon_p": w_p})
    return out
