"""Small numerical kernels shared by the laws' compiled row loops and the native ticks (numba):
the exponential of a 3 x 3 matrix, and scenario expressions of t evaluated from a program.

**Matrix exponential** (:func:`expm3`): scaling and squaring with the [13/13] Pade approximant
(Higham 2005, "The scaling and squaring method for the matrix exponential revisited", SIAM J.
Matrix Anal. Appl. 26(4), Algorithm 2.3: theta_13 = 5.37, the coefficients b_0..b_13 of its
eq. 2.2), the linear system solved by Gaussian elimination with partial pivoting. Accurate to
a few units in the last place (tested against SciPy's ``expm``), about a microsecond.

**Expressions** (:func:`evaluate`): an expression of t (:class:`swarm_sim.expressions.Expression`)
as a postfix program, ``ops`` (int64 codes) and ``args`` (float64: a constant's value, a
function's number of arguments), run on a small stack with the operations of Python's float
arithmetic and ``math`` module (the C library's functions), so a compiled tick evaluates an
offset as the Python expression does, bit for bit. Where Python would raise (a division by
zero, a logarithm of 0) the program gives inf or NaN instead.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

THETA_13 = 5.371920351148152  # Higham 2005, Table 2.3
PADE_13 = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
           129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
           40840800.0, 960960.0, 16380.0, 182.0, 1.0)


@njit(cache=True)
def _mm(a, b, out):
    for i in range(3):
        for j in range(3):
            out[i, j] = a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j]


@njit(cache=True)
def _solve3(q, p, out):
    """out = q^-1 p for 3 x 3 matrices (q and p overwritten): Gaussian elimination with
    partial pivoting."""
    for c in range(3):
        pivot = c
        for r in range(c + 1, 3):
            if abs(q[r, c]) > abs(q[pivot, c]):
                pivot = r
        if pivot != c:
            for j in range(3):
                q[c, j], q[pivot, j] = q[pivot, j], q[c, j]
                p[c, j], p[pivot, j] = p[pivot, j], p[c, j]
        for r in range(c + 1, 3):
            f = q[r, c] / q[c, c]
            for j in range(3):
                q[r, j] -= f * q[c, j]
                p[r, j] -= f * p[c, j]
    for j in range(3):
        for r in range(2, -1, -1):
            s = p[r, j]
            for k in range(r + 1, 3):
                s -= q[r, k] * out[k, j]
            out[r, j] = s / q[r, r]


@njit(cache=True)
def expm3(a, tau, out):
    """out = exp(a tau) for a 3 x 3 matrix a and a scalar tau (Higham 2005, Algorithm 2.3)."""
    expm3_in(a, tau, out, np.empty((EXPM_WORK, 3, 3)))


EXPM_WORK = 10  # the 3 x 3 matrices expm3_in works in


@njit(cache=True)
def expm3_in(a, tau, out, work):
    """:func:`expm3` in the scratch matrices ``work`` (EXPM_WORK, 3, 3): no allocation."""
    b = PADE_13
    x = work[0]
    norm = 0.0
    for j in range(3):
        col = abs(a[0, j] * tau) + abs(a[1, j] * tau) + abs(a[2, j] * tau)
        norm = max(norm, col)
    s = 0
    if norm > THETA_13:
        s = int(math.ceil(math.log2(norm / THETA_13)))
    scale = tau / 2.0 ** s
    for i in range(3):
        for j in range(3):
            x[i, j] = a[i, j] * scale
    a2, a4, a6 = work[1], work[2], work[3]
    _mm(x, x, a2)
    _mm(a2, a2, a4)
    _mm(a4, a2, a6)
    inner, u, v = work[4], work[5], work[6]
    for i in range(3):
        for j in range(3):
            inner[i, j] = b[13] * a6[i, j] + b[11] * a4[i, j] + b[9] * a2[i, j]
    _mm(a6, inner, u)
    for i in range(3):
        for j in range(3):
            inner[i, j] = (u[i, j] + b[7] * a6[i, j] + b[5] * a4[i, j] + b[3] * a2[i, j]
                           + (b[1] if i == j else 0.0))
    _mm(x, inner, u)
    for i in range(3):
        for j in range(3):
            inner[i, j] = b[12] * a6[i, j] + b[10] * a4[i, j] + b[8] * a2[i, j]
    _mm(a6, inner, v)
    for i in range(3):
        for j in range(3):
            v[i, j] += b[6] * a6[i, j] + b[4] * a4[i, j] + b[2] * a2[i, j] + (b[0] if i == j else 0.0)
    q, p = work[7], work[8]
    for i in range(3):
        for j in range(3):
            q[i, j], p[i, j] = v[i, j] - u[i, j], v[i, j] + u[i, j]
    _solve3(q, p, out)
    for _ in range(s):
        _mm(out, out, x)
        out[:, :] = x


@njit(cache=True)
def expm3_times(a, tau, x, out):
    """out = exp(a tau) x for a 3-vector x."""
    phi = np.empty((3, 3))
    expm3(a, tau, phi)
    for i in range(3):
        out[i] = phi[i, 0] * x[0] + phi[i, 1] * x[1] + phi[i, 2] * x[2]


# -- expressions ------------------------------------------------------------------------------
# op codes of an expression program (swarm_sim.expressions.Expression.program)
(OP_CONST, OP_T, OP_ADD, OP_SUB, OP_MUL, OP_DIV, OP_MOD, OP_FLOORDIV, OP_POW, OP_NEG, OP_POS,
 OP_SIN, OP_COS, OP_TAN, OP_ASIN, OP_ACOS, OP_ATAN, OP_ATAN2, OP_SINH, OP_COSH, OP_TANH, OP_EXP,
 OP_LOG, OP_SQRT, OP_ABS, OP_MIN, OP_MAX, OP_FLOOR, OP_CEIL, OP_SIGN, OP_CLIP) = range(31)
STACK = 32  # the deepest program's stack (an expression nested deeper stays in Python)


@njit(cache=True)
def evaluate(ops, args, t):
    """The value of an expression program at t (s)."""
    return evaluate_on(ops, args, t, np.empty(STACK))


@njit(cache=True, error_model="numpy")
def evaluate_on(ops, args, t, stack):
    """:func:`evaluate` on the scratch ``stack`` (STACK,): no allocation."""
    top = 0
    for k in range(len(ops)):
        op = ops[k]
        if op == OP_CONST:
            stack[top] = args[k]
            top += 1
        elif op == OP_T:
            stack[top] = t
            top += 1
        elif op <= OP_POW:  # binary
            b, a = stack[top - 1], stack[top - 2]
            top -= 1
            if op == OP_ADD:
                r = a + b
            elif op == OP_SUB:
                r = a - b
            elif op == OP_MUL:
                r = a * b
            elif op == OP_DIV:
                r = a / b
            elif op == OP_MOD:
                r = a % b
            elif op == OP_FLOORDIV:
                r = a // b
            else:
                r = a ** b
            stack[top - 1] = r
        elif op == OP_ATAN2:
            b, a = stack[top - 1], stack[top - 2]
            top -= 1
            stack[top - 1] = math.atan2(a, b)
        elif op == OP_MIN or op == OP_MAX:
            n = int(args[k])
            r = stack[top - n]
            for j in range(top - n + 1, top):
                x = stack[j]
                if (x < r) if op == OP_MIN else (x > r):
                    r = x
            top -= n - 1
            stack[top - 1] = r
        elif op == OP_CLIP:
            x, lo, hi = stack[top - 3], stack[top - 2], stack[top - 1]
            top -= 2
            r = lo if lo > x else x  # min(max(x, lo), hi), Python's order
            stack[top - 1] = hi if hi < r else r
        else:  # unary
            x = stack[top - 1]
            if op == OP_NEG:
                r = -x
            elif op == OP_POS:
                r = x
            elif op == OP_SIN:
                r = math.sin(x)
            elif op == OP_COS:
                r = math.cos(x)
            elif op == OP_TAN:
                r = math.tan(x)
            elif op == OP_ASIN:
                r = math.asin(x)
            elif op == OP_ACOS:
                r = math.acos(x)
            elif op == OP_ATAN:
                r = math.atan(x)
            elif op == OP_SINH:
                r = math.sinh(x)
            elif op == OP_COSH:
                r = math.cosh(x)
            elif op == OP_TANH:
                r = math.tanh(x)
            elif op == OP_EXP:
                r = math.exp(x)
            elif op == OP_LOG:
                r = math.log(x)
            elif op == OP_SQRT:
                r = math.sqrt(x)
            elif op == OP_ABS:
                r = abs(x)
            elif op == OP_FLOOR:
                r = float(math.floor(x))
            elif op == OP_CEIL:
                r = float(math.ceil(x))
            else:  # sign
                r = math.copysign(1.0, x) if x != 0 else 0.0
            stack[top - 1] = r
    return stack[0]


@njit(cache=True)
def linear_system_rows(A, x0, times, state, rate, rate2):
    """x(t) = exp(A t) x0 at each time (s), with A x(t) and A^2 x(t) (a linear system's state
    and its first two derivatives): (T, 3) each."""
    x, d = np.empty(3), np.empty(3)
    for j in range(len(times)):
        expm3_times(A, times[j], x0, x)
        for i in range(3):
            d[i] = A[i, 0] * x[0] + A[i, 1] * x[1] + A[i, 2] * x[2]
        for i in range(3):
            state[j, i], rate[j, i] = x[i], d[i]
            rate2[j, i] = A[i, 0] * d[0] + A[i, 1] * d[1] + A[i, 2] * d[2]


@njit(cache=True)
def evaluate_times(ops, args, times, out):
    """:func:`evaluate` at each of several times (s) into out."""
    stack = np.empty(STACK)
    for j in range(len(times)):
        out[j] = evaluate_on(ops, args, times[j], stack)
