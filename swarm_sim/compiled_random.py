"""numpy's ``default_rng(words).uniform(low, high, n)`` compiled (numba), bit for bit: the
SeedSequence that mixes the words into a 128-bit state and increment (O'Neill's design as numpy
implements it, with the hash multipliers of ``numpy.random.bit_generator``), the PCG64
generator (PCG-XSL-RR 128/64: a 128-bit LCG, output the high and low halves xor-ed and rotated
by the top six bits; O'Neill 2014), and doubles from its outputs' top 53 bits.

A fresh generator per key is what makes a random disturbance's samples independent of the order
they are asked for (:mod:`swarm_sim.disturbances`); made in numpy, each costs ~15 us, here well
under one. Only the uniform distribution is compiled (numpy's normal draws use its ziggurat).
"""

from __future__ import annotations

import numpy as np
from numba import njit, uint64

M32 = uint64(0xFFFFFFFF)
INIT_A, MULT_A = uint64(0x43B0D7E5), uint64(0x931E8875)
INIT_B, MULT_B = uint64(0x8B51F9DD), uint64(0x58F38DED)
MIX_MULT_L, MIX_MULT_R = uint64(0xCA01F9DD), uint64(0x4973F715)
XSHIFT = uint64(16)
POOL = 4
# PCG's 128-bit multiplier (high and low halves)
MUL_HI, MUL_LO = uint64(2549297995355413924), uint64(4865540595714422341)


def words(values) -> np.ndarray:
    """Non-negative integers as numpy's SeedSequence reads them: each in 32-bit words, least
    significant first (0 is one word)."""
    out = []
    for v in values:
        v = int(v)
        if v < 0:
            raise ValueError("seed words must be non-negative")
        out.append(v & 0xFFFFFFFF)
        v >>= 32
        while v:
            out.append(v & 0xFFFFFFFF)
            v >>= 32
    return np.array(out, np.uint64)


@njit(cache=True)
def _hashmix(value, hash_const):
    """(mixed value, next hash constant), in 32-bit arithmetic."""
    value = (value ^ hash_const) & M32
    hash_const = (hash_const * MULT_A) & M32
    value = (value * hash_const) & M32
    value ^= value >> XSHIFT
    return value, hash_const


@njit(cache=True)
def _mix(x, y):
    r = (MIX_MULT_L * x - MIX_MULT_R * y) & M32
    return r ^ (r >> XSHIFT)


@njit(cache=True)
def seed_state(entropy):
    """SeedSequence(entropy).generate_state(4, uint64): four 64-bit words (entropy: 32-bit
    words as uint64)."""
    pool = np.zeros(POOL, np.uint64)
    h = INIT_A
    for i in range(POOL):
        v = entropy[i] if i < entropy.shape[0] else uint64(0)
        pool[i], h = _hashmix(v, h)
    for i_src in range(POOL):
        for i_dst in range(POOL):
            if i_src != i_dst:
                v, h = _hashmix(pool[i_src], h)
                pool[i_dst] = _mix(pool[i_dst], v)
    for i_src in range(POOL, entropy.shape[0]):
        for i_dst in range(POOL):
            v, h = _hashmix(entropy[i_src], h)
            pool[i_dst] = _mix(pool[i_dst], v)
    out = np.zeros(4, np.uint64)
    hb = INIT_B
    for i in range(8):  # 32-bit words, two per output word (the low one first)
        v = (pool[i % POOL] ^ hb) & M32
        hb = (hb * MULT_B) & M32
        v = (v * hb) & M32
        v ^= v >> XSHIFT
        out[i // 2] |= v << uint64(32 * (i % 2))
    return out


@njit(cache=True)
def _mul64(a, b):
    """The 128-bit product of two 64-bit words: (high, low)."""
    a0, a1, b0, b1 = a & M32, a >> uint64(32), b & M32, b >> uint64(32)
    p00, p01, p10, p11 = a0 * b0, a0 * b1, a1 * b0, a1 * b1
    mid = (p00 >> uint64(32)) + (p01 & M32) + (p10 & M32)
    hi = p11 + (p01 >> uint64(32)) + (p10 >> uint64(32)) + (mid >> uint64(32))
    return hi, (mid << uint64(32)) | (p00 & M32)


@njit(cache=True)
def _step(s, inc):
    """state = state * MULT + inc (mod 2^128); s, inc: (high, low) arrays, s in place."""
    hi, lo = _mul64(s[1], MUL_LO)
    hi += s[1] * MUL_HI + s[0] * MUL_LO
    lo2 = lo + inc[1]
    s[0] = hi + inc[0] + (uint64(1) if lo2 < lo else uint64(0))
    s[1] = lo2


@njit(cache=True)
def pcg64(words_):
    """PCG64 seeded as ``numpy.random.PCG64(SeedSequence(words_))``: (state, increment), each
    (high, low)."""
    v = seed_state(words_)
    s, inc = np.zeros(2, np.uint64), np.zeros(2, np.uint64)
    inc[0] = (v[2] << uint64(1)) | (v[3] >> uint64(63))
    inc[1] = (v[3] << uint64(1)) | uint64(1)
    _step(s, inc)
    lo = s[1] + v[1]
    s[0] = s[0] + v[0] + (uint64(1) if lo < s[1] else uint64(0))
    s[1] = lo
    _step(s, inc)
    return s, inc


@njit(cache=True)
def next64(s, inc):
    """The generator's next 64-bit output (XSL-RR of the advanced state)."""
    _step(s, inc)
    x = s[0] ^ s[1]
    rot = s[0] >> uint64(58)
    return (x >> rot) | (x << ((uint64(64) - rot) & uint64(63)))


@njit(cache=True)
def uniform_into(words_, low, high, out):
    """out[:] = ``numpy.random.default_rng(words_).uniform(low, high, out.size)`` (C order)."""
    s, inc = pcg64(words_)
    flat = out.reshape(-1)
    span = high - low
    for k in range(flat.shape[0]):
        flat[k] = low + span * ((next64(s, inc) >> uint64(11)) * (1.0 / 9007199254740992.0))


@njit(cache=True)
def uniform_keys_into(prefix, first, low, high, out):
    """out[j] = ``numpy.random.default_rng([*prefix, first + j]).uniform(low, high, out[j].size)``
    for every j: the draws of consecutive keys at once (prefix: the leading keys' 32-bit words
    as :func:`words` gives them; first >= 0)."""
    n = prefix.shape[0]
    entropy = np.zeros(n + 2, np.uint64)
    entropy[:n] = prefix
    for j in range(out.shape[0]):
        key = uint64(first + j)
        entropy[n] = key & M32
        size = n + 1
        if key >> uint64(32):
            entropy[n + 1] = key >> uint64(32)
            size = n + 2
        uniform_into(entropy[:size], low, high, out[j])
