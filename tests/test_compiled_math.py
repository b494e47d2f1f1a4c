"""The compiled helpers of the laws' row loops (swarm_sim.compiled_math): the 3 x 3 matrix
exponential against SciPy's ``expm`` (its own Pade approximation with scaling and squaring,
Al-Mohy and Higham 2009), and expression programs against the Python expressions they are made
from (swarm_sim.expressions), bit for bit."""

import numpy as np
import pytest
from scipy.linalg import expm

from swarm_sim.compiled_math import evaluate, evaluate_times, expm3, linear_system_rows
from swarm_sim.expressions import Expression

SOURCES = ["0.2 + 0.1*cos(t)", "-0.2 + 0.1*cos(t)", "3", 2.5, "t % 3 - t // 2", "2**t / 7",
           "-t + +t*pi - e", "min(t, 3, sin(t)) + max(sin(t), cos(t))",
           "clip(t - 5, -1, 1.5) * sign(t - 4)", "atan2(sin(t), cos(2*t))",
           "sqrt(abs(t)) + exp(-t/3) + log(1 + t) + tanh(t) + sinh(t/10) + cosh(t/10)",
           "floor(t) + ceil(t/3) + tan(t/7)", "asin(sin(t)) + acos(cos(t)) + atan(t)"]


@pytest.mark.parametrize("source", SOURCES)
def test_an_expression_program_gives_the_python_expressions_numbers(source):
    # reference: the Expression called with Python's float arithmetic and math module
    e = Expression(source)
    program = e.program()
    assert program is not None
    times = np.concatenate([np.random.default_rng(0).uniform(0.0, 60.0, 2000), 0.01 * np.arange(2000)])
    expected = np.array([e(t) for t in times.tolist()])
    got = np.array([evaluate(*program, t) for t in times.tolist()])
    assert np.array_equal(got, expected)
    many = np.empty(len(times))
    evaluate_times(*program, times, many)
    assert np.array_equal(many, expected) and np.array_equal(e.at_times(times), expected)


def test_what_a_program_cannot_hold_stays_python():
    # a condition is simpleeval's, not arithmetic: no program (its users say so, or stay Python)
    assert Expression("1.0 if t > 3 else 0.0").program() is None
    assert Expression("1.0 if t > 3 else 0.0").at_times(np.array([2.0, 4.0])).tolist() == [0.0, 1.0]


def test_the_matrix_exponential_is_scipys():
    # seed 001's leader matrix over the ages its messages are carried (and up to 50 s: six
    # squarings, measured 1.9e-13), and random matrices of 1-norm up to ~60: within 1e-12 of
    # SciPy's, relative to the largest entry (an ill-conditioned exponential loses a few more
    # digits in both)
    A = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    out = np.empty((3, 3))
    rng = np.random.default_rng(4)
    for tau in [0.0, 1e-9, 0.005, 0.01, *rng.uniform(-5.0, 50.0, 300)]:
        expm3(A, tau, out)
        ref = expm(A * tau)
        assert np.max(np.abs(out - ref)) <= 1e-12 * max(1.0, np.max(np.abs(ref))), tau
    worst = 0.0
    for _ in range(300):
        M = rng.normal(size=(3, 3)) * rng.uniform(0.01, 20.0)
        expm3(M, 1.0, out)
        ref = expm(M)
        worst = max(worst, np.max(np.abs(out - ref)) / np.max(np.abs(ref)))
    assert worst < 1e-11


def test_a_linear_systems_rows_are_its_closed_form():
    # seed 001's virtual leader kappa' = A kappa in closed form (a unit circle, the heading the
    # integral of x): kappa(t), A kappa(t) and A^2 kappa(t)
    A = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    k0 = np.array([0.1, 1.0, 0.1])
    t = np.linspace(0.0, 30.0, 301)
    k, dk, ddk = np.empty((301, 3)), np.empty((301, 3)), np.empty((301, 3))
    linear_system_rows(A, k0, t, k, dk, ddk)
    c, s = np.cos(t), np.sin(t)
    x, y = k0[0] * c + k0[1] * s, -k0[0] * s + k0[1] * c
    closed = np.column_stack([x, y, k0[2] + k0[0] * s + k0[1] * (1 - c)])
    np.testing.assert_allclose(k, closed, atol=1e-12)
    np.testing.assert_allclose(dk, closed @ A.T, atol=1e-12)
    np.testing.assert_allclose(ddk, closed @ A.T @ A.T, atol=1e-12)
