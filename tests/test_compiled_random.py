"""numpy's ``default_rng(words).uniform`` compiled (swarm_sim.compiled_random). Reference: numpy
itself (its SeedSequence, PCG64 and Generator.uniform), which the compiled stream must equal bit
for bit, so that a random disturbance's samples are those the numpy generators drew."""

import numpy as np
import pytest

from swarm_sim.compiled_random import uniform_into, uniform_keys_into, words


@pytest.mark.parametrize("key", [[0], [2, 0, 0], [2, 0, 1], [7, 3, 123456], [2**40, 1, 7],
                                 [5, 1, 2, 3, 4, 5, 6], [2**32 - 1, 2**32, 0]])
def test_the_compiled_stream_is_numpys_bit_for_bit(key):
    # one word to seven (the pool of four mixed, then the rest folded in), words past 32 bits
    want = np.random.default_rng(key).uniform(-1.0, 1.0, (5, 6))
    got = np.empty((5, 6))
    uniform_into(words(key), -1.0, 1.0, got)
    assert np.array_equal(got, want)


def test_many_keys_and_other_bounds_are_numpys():
    rng = np.random.default_rng(11)
    for _ in range(300):
        key = rng.integers(0, 2**31, rng.integers(1, 6)).tolist()
        lo, hi = sorted(rng.normal(0, 10, 2).tolist())
        got = np.empty(17)
        uniform_into(words(key), lo, hi, got)
        assert np.array_equal(got, np.random.default_rng(key).uniform(lo, hi, 17))


def test_negative_words_are_refused():
    with pytest.raises(ValueError, match="non-negative"):
        words([1, -2])


@pytest.mark.parametrize("prefix, first", [((0, 0), 0), ((2, 1), 4090), ((2**40, 3), 2**32 - 2)])
def test_consecutive_keys_at_once_are_numpys_one_by_one(prefix, first):
    # a window of intervals' draws (a random disturbance's), across a key that needs two words
    got = np.empty((5, 3, 6))
    uniform_keys_into(words(prefix), first, -1.0, 1.0, got)
    for j in range(5):
        want = np.random.default_rng([*prefix, first + j]).uniform(-1.0, 1.0, (3, 6))
        assert np.array_equal(got[j], want)
