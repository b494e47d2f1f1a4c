"""Scenario expressions: one call of a compiled expression against simpleeval walking its tree.

Controllers and formation slots evaluate offsets such as ``0.2 + 0.1*cos(t)`` at every tick
(seed 001's observers at every sub-step), so the call matters. Prints the time per call of each
path, measured in this run, and their ratio.

Run: python benchmarks/bench_expressions.py [expression ...]
"""

from __future__ import annotations

import argparse
import timeit

from swarm_sim.expressions import Expression

DEFAULT = ["0.2 + 0.1*cos(t)", "-1.0 + 0.5*cos(0.1*t)", "3.0 + 1.0*sin(0.5*t)"]


def per_call(x: Expression, n: int = 20000) -> float:
    """Best of five runs of n calls, s per call."""
    ts = iter(range(10**9))
    return min(timeit.repeat(lambda: x(next(ts) * 0.01), number=n, repeat=5)) / n


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("expressions", nargs="*", default=DEFAULT)
    args = p.parse_args(argv)
    print(f"{'expression':32s} {'compiled':>10s} {'simpleeval':>11s} {'ratio':>6s}")
    for src in args.expressions:
        x = Expression(src)
        fast = per_call(x)
        x._fast = None  # the same expression on simpleeval's own evaluator
        slow = per_call(x)
        print(f"{src:32s} {fast * 1e6:8.2f} us {slow * 1e6:9.2f} us {slow / fast:6.1f}")


if __name__ == "__main__":
    main()
