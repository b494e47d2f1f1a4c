"""Safe expressions of time in scenario files (``0.2 + 0.1*cos(t)``), via simpleeval; never ``eval``.

Names: ``t`` (s), ``pi``, ``e``. Functions: sin, cos, tan, asin, acos, atan, atan2, sinh, cosh,
tanh, exp, log, sqrt, abs, min, max, floor, ceil, sign, clip(x, lo, hi).
"""

from __future__ import annotations

import math

from simpleeval import SimpleEval

FUNCTIONS = {
    "sin": math.sin, "cos": math.cos, "tan": math.tan, "asin": math.asin, "acos": math.acos,
    "atan": math.atan, "atan2": math.atan2, "sinh": math.sinh, "cosh": math.cosh,
    "tanh": math.tanh, "exp": math.exp, "log": math.log, "sqrt": math.sqrt, "abs": abs,
    "min": min, "max": max, "floor": math.floor, "ceil": math.ceil,
    "sign": lambda x: math.copysign(1.0, x) if x != 0 else 0.0,
    "clip": lambda x, lo, hi: min(max(x, lo), hi),
}
CONSTANTS = {"pi": math.pi, "e": math.e}


class ExpressionError(ValueError):
    pass


class Expression:
    """A scalar function of time parsed once; a plain number is a constant expression."""

    def __init__(self, source: str | float | int):
        self.source = source
        if isinstance(source, (int, float)) and not isinstance(source, bool):
            self._const = float(source)
            return
        if not isinstance(source, str):
            raise ExpressionError(f"expected a number or an expression of t, got {source!r}")
        self._const = None
        self._eval = SimpleEval(functions=FUNCTIONS, names={**CONSTANTS, "t": 0.0})
        try:
            self._parsed = self._eval.parse(source)
            value = self(0.0)
        except ExpressionError:
            raise
        except Exception as exc:  # simpleeval raises many types for bad input
            raise ExpressionError(f"cannot evaluate {source!r}: {exc}") from None
        if not math.isfinite(value):
            raise ExpressionError(f"{source!r} is not finite at t = 0")

    def __call__(self, t: float) -> float:
        if self._const is not None:
            return self._const
        self._eval.names["t"] = float(t)
        try:
            value = self._eval.eval(self.source, previously_parsed=self._parsed)
        except Exception as exc:
            raise ExpressionError(f"cannot evaluate {self.source!r} at t = {t}: {exc}") from None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ExpressionError(f"{self.source!r} does not give a number (got {value!r})")
        return float(value)

    def __repr__(self) -> str:
        return f"Expression({self.source!r})"
