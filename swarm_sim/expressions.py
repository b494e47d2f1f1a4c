"""Safe expressions of time in scenario files (``0.2 + 0.1*cos(t)``), via simpleeval; never ``eval``.

Names: ``t`` (s), ``pi``, ``e``. Functions: sin, cos, tan, asin, acos, atan, atan2, sinh, cosh,
tanh, exp, log, sqrt, abs, min, max, floor, ceil, sign, clip(x, lo, hi).

simpleeval parses and checks the expression; the arithmetic of numbers, names and calls of the
functions above is then turned into nested Python closures (no ``eval``, no code objects), two to
three times faster per call than walking the tree each time (``benchmarks/bench_expressions.py``;
controllers evaluate offsets at every observer sub-step); anything else is evaluated by
simpleeval itself.
"""

from __future__ import annotations

import ast
import math
import operator

import numpy as np
from simpleeval import SimpleEval, safe_power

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


_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Mod: operator.mod, ast.FloorDiv: operator.floordiv,
           ast.Pow: safe_power}
_UNARY = {ast.UAdd: operator.pos, ast.USub: operator.neg}


def _closure(node):
    """A function of t for an arithmetic tree of the whitelisted nodes, or None if the tree has
    anything else (then simpleeval evaluates it)."""
    if isinstance(node, (ast.Expression, ast.Expr)):
        return _closure(node.body if isinstance(node, ast.Expression) else node.value)
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        value = node.value
        return lambda t: value
    if isinstance(node, ast.Name):
        if node.id == "t":
            return lambda t: t
        if node.id in CONSTANTS:
            value = CONSTANTS[node.id]
            return lambda t: value
        return None
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        op, a, b = _BINARY[type(node.op)], _closure(node.left), _closure(node.right)
        return None if a is None or b is None else (lambda t: op(a(t), b(t)))
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        op, a = _UNARY[type(node.op)], _closure(node.operand)
        return None if a is None else (lambda t: op(a(t)))
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            and node.func.id in FUNCTIONS and not node.keywords):
        fn, args = FUNCTIONS[node.func.id], [_closure(a) for a in node.args]
        if any(a is None for a in args):
            return None
        return lambda t: fn(*(a(t) for a in args))
    return None


def _program(node, ops: list, args: list) -> bool:
    """Append the postfix program of an arithmetic tree (the nodes :func:`_closure` takes) to
    ops/args (:mod:`swarm_sim.compiled_math`'s codes); False if the tree has anything else."""
    from swarm_sim import compiled_math as CM

    if isinstance(node, (ast.Expression, ast.Expr)):
        return _program(node.body if isinstance(node, ast.Expression) else node.value, ops, args)
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        ops.append(CM.OP_CONST)
        args.append(float(node.value))
        return True
    if isinstance(node, ast.Name):
        if node.id == "t":
            ops.append(CM.OP_T)
        elif node.id in CONSTANTS:
            ops.append(CM.OP_CONST)
            args.append(CONSTANTS[node.id])
            return True
        else:
            return False
        args.append(0.0)
        return True
    binary = {ast.Add: CM.OP_ADD, ast.Sub: CM.OP_SUB, ast.Mult: CM.OP_MUL, ast.Div: CM.OP_DIV,
              ast.Mod: CM.OP_MOD, ast.FloorDiv: CM.OP_FLOORDIV, ast.Pow: CM.OP_POW}
    if isinstance(node, ast.BinOp) and type(node.op) in binary:
        if not (_program(node.left, ops, args) and _program(node.right, ops, args)):
            return False
        ops.append(binary[type(node.op)])
        args.append(0.0)
        return True
    unary = {ast.UAdd: CM.OP_POS, ast.USub: CM.OP_NEG}
    if isinstance(node, ast.UnaryOp) and type(node.op) in unary:
        if not _program(node.operand, ops, args):
            return False
        ops.append(unary[type(node.op)])
        args.append(0.0)
        return True
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            and node.func.id in FUNCTIONS and not node.keywords):
        name, n = node.func.id, len(node.args)
        arity = {"atan2": 2, "clip": 3}.get(name, 1)
        if (name in ("min", "max") and n < 2) or (name not in ("min", "max") and n != arity):
            return False
        if not all(_program(a, ops, args) for a in node.args):
            return False
        ops.append(getattr(CM, f"OP_{name.upper()}"))
        args.append(float(n))
        return True
    return False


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
            self._fast = _closure(self._parsed)
            value = self(0.0)
        except ExpressionError:
            raise
        except Exception as exc:  # simpleeval raises many types for bad input
            raise ExpressionError(f"cannot evaluate {source!r}: {exc}") from None
        if not math.isfinite(value):
            raise ExpressionError(f"{source!r} is not finite at t = 0")

    def program(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The expression as a program for :func:`swarm_sim.compiled_math.evaluate` (op codes,
        arguments), or None if compiled code cannot evaluate it (a construct beyond arithmetic
        and the functions, or nested deeper than its stack)."""
        from swarm_sim import compiled_math as CM

        ops, args = [], []
        if self._const is not None:
            ops, args = [CM.OP_CONST], [self._const]
        elif self._fast is None or not _program(self._parsed, ops, args):
            return None
        depth = top = 0
        for op, arg in zip(ops, args):
            top += 1 if op in (CM.OP_CONST, CM.OP_T) else -1 if op <= CM.OP_POW or op == CM.OP_ATAN2 \
                else -2 if op == CM.OP_CLIP else 1 - int(arg) if op in (CM.OP_MIN, CM.OP_MAX) else 0
            depth = max(depth, top)
        if depth > CM.STACK:
            return None
        return np.array(ops, np.int64), np.array(args, float)

    def __getstate__(self):
        return {"source": self.source}  # parsed again on loading (its closures do not pickle)

    def __setstate__(self, state):
        self.__init__(state["source"])

    def at_times(self, times) -> np.ndarray:
        """The values at several times (s), as calling it at each gives them: its compiled
        program where it has one (:meth:`program`), else one call per time."""
        times = np.ascontiguousarray(times, float)
        if self._const is not None:
            return np.full(len(times), self._const)
        if not hasattr(self, "_program"):
            self._program = self.program()
        if self._program is None:
            return np.array([self(t) for t in times.tolist()])
        from swarm_sim.compiled_math import evaluate_times

        out = np.empty(len(times))
        evaluate_times(*self._program, times, out)
        return out

    @property
    def constant(self) -> bool:
        """Whether it is a plain number (the same at every t)."""
        return self._const is not None

    def __call__(self, t: float) -> float:
        if self._const is not None:
            return self._const
        try:
            if self._fast is not None:
                value = self._fast(float(t))
            else:
                self._eval.names["t"] = float(t)
                value = self._eval.eval(self.source, previously_parsed=self._parsed)
        except Exception as exc:
            raise ExpressionError(f"cannot evaluate {self.source!r} at t = {t}: {exc}") from None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ExpressionError(f"{self.source!r} does not give a number (got {value!r})")
        return float(value)

    def __repr__(self) -> str:
        return f"Expression({self.source!r})"
