"""The series engine's fast paths give the numbers of its general path, bit for bit.

``modal_integral`` evaluates a block of terms on the flat block when every row is past its
Kummer start (the usual case), else entry by entry by mask; it keeps the constants of a block
(``q``, ``D0_q^2``, ``c_q^2``) for the last few panels, and while every row is still summed it
works on the arrays themselves rather than copies by index. Each is a second way to the same
floating-point operations, so the checks here are exact equality: the general path on the same
block, a cold cache against a warm one. A row summed alone and among others that converge
sooner is equal to rounding only: the block's matrix-vector product of several rows sums in
another order than that of one. (The values themselves are checked against a 2-D Chebyshev
solution in test_analytical.py.)
"""

import numpy as np
import pytest

from skfem_narrowgap.reference.series import (
    _BLOCK_CACHE,
    _BLOCK_CACHE_PANELS,
    _block_constants,
    _block_values,
    _block_values_masked,
    _int_corrected,
    _int_direct,
    _kummer_start,
    modal_integral,
)


def _blocks_of(beta, odd_m, n_blocks):
    gen = _block_constants(2 if odd_m else 1, beta, odd_m, 2_000_000)
    return [next(gen) for _ in range(n_blocks)]


@pytest.mark.parametrize("odd_m, odd_p", [(False, False), (True, False), (False, True),
                                          (True, True)])
def test_flat_block_equals_the_masked_block(odd_m, odd_p):
    rng = np.random.default_rng(1)
    kt = 10.0 ** rng.uniform(-3, 1, 5) * np.exp(1j * rng.uniform(-0.4, 0.1, 5))
    for rows in (kt[:1], kt):
        q0t = np.full(rows.size, 2.0 if odd_m else 1.0)
        for q, d0sq, _, _ in _blocks_of(1.7, odd_m, 3):
            k = rows[:, None]
            d2 = d0sq[None, :] - k
            fast = _block_values(d2, d0sq, k, rows, q, q0t, odd_p)
            masked = _block_values_masked(d2, d0sq, k, q, q0t, odd_p)
            assert fast.shape == masked.shape == d2.shape
            assert fast.tobytes() == masked.tobytes()


def test_a_block_across_the_kummer_start_takes_both_forms():
    """|kappa'| large: Q0 inside the first block, the direct form below it (masked path)."""
    kt = np.array([4e3 - 10j, 0.1 + 0j])
    q0t = _kummer_start(np.abs(kt), 1.0, False)
    assert q0t[0] > 1 and q0t[1] == 1
    q, d0sq, _, _ = _blocks_of(1.0, False, 1)[0]
    k = kt[:, None]
    d2 = d0sq[None, :] - k
    val = _block_values(d2, d0sq, k, kt, q, q0t, False)
    below = q < q0t[0]
    assert np.array_equal(val[0, below], _int_direct(d2[0, below], False))
    rest = ~below
    assert np.array_equal(val[0, rest], _int_corrected(d2[0, rest], d0sq[rest],
                                                       np.full(rest.sum(), kt[0]), False))


def test_block_constants_cold_equal_warm_and_the_cache_is_bounded():
    K2 = np.array([3.0 - 0.5j, 40.0 - 8j])
    lam = np.ones(2, dtype=complex)
    _BLOCK_CACHE.clear()
    cold = modal_integral(K2, lam, 0.645, 0.835, True, False, 1e-12, 2_000_000, "test")
    warm = modal_integral(K2, lam, 0.645, 0.835, True, False, 1e-12, 2_000_000, "test")
    assert cold.tobytes() == warm.tobytes()
    for i in range(3 * _BLOCK_CACHE_PANELS):
        modal_integral(K2, lam, 0.5, 0.5 + 0.01 * i, False, False, 1e-6, 2_000_000, "test")
    assert len(_BLOCK_CACHE) <= _BLOCK_CACHE_PANELS
    again = modal_integral(K2, lam, 0.645, 0.835, True, False, 1e-12, 2_000_000, "test")
    assert again.tobytes() == cold.tobytes()
    # a cached block is frozen: no caller can change the next call's constants
    q, d0sq, c2, _ = _blocks_of(1.0, False, 1)[0]
    with pytest.raises(ValueError):
        d0sq[0] = 0.0


def test_rows_leaving_early_do_not_change_the_others():
    """A row with |kappa'| >> 1 (its Kummer start past the first terms) summed among rows of
    small |kappa'| gives its value summed alone, to rounding (the block's matrix-vector
    product sums several rows in another order than one)."""
    slow, fast = 700.0 - 1j, 0.5 - 0.01j
    lam = np.ones(1, dtype=complex)
    alone = modal_integral(np.array([slow]), lam, 0.49, 0.49, False, False, 1e-12, 2_000_000,
                           "test")
    mixed = modal_integral(np.array([fast, slow, fast]), np.ones(3, dtype=complex), 0.49, 0.49,
                           False, False, 1e-12, 2_000_000, "test")
    assert abs(mixed[1] - alone[0]) <= 1e-14 * abs(alone[0])
    assert mixed[0] == mixed[2]


def test_threads_filling_the_cache_together_give_the_same_numbers():
    """Threads that start on an empty cache at once: every result the one-thread value, and
    the cache holds each block once, in order."""
    from concurrent.futures import ThreadPoolExecutor

    K2 = np.array([3.0 - 0.5j])
    lam = np.ones(1, dtype=complex)
    args = (K2, lam, 0.645, 0.835, True, False, 1e-12, 2_000_000, "test")
    expected = modal_integral(*args)
    for _ in range(5):
        _BLOCK_CACHE.clear()
        with ThreadPoolExecutor(4) as pool:
            results = list(pool.map(lambda _: modal_integral(*args), range(16)))
        assert all(r.tobytes() == expected.tobytes() for r in results)
        (blocks,) = _BLOCK_CACHE.values()
        starts = [b[0][0] for b in blocks]
        assert starts == sorted(set(starts))
