"""numpy's floating-point sum in compiled code, bit for bit.

``np.sum`` of a float64 array is not the left-to-right loop of ``numba``'s ``np.sum``: numpy adds the
contiguous data by pairwise summation (``pairwise_sum`` of numpy's ``loops_utils.h``: below 8 values a
plain loop, up to 128 eight interleaved partial sums combined as ``((r0 + r1) + (r2 + r3)) + ((r4 + r5) +
(r6 + r7))``, beyond that the two halves, split at a multiple of 8) onto the reduction's initial value
0.0. :func:`numpy_sum` does the same, so that a compiled caller keeps the floats of the numpy code it
replaces (``tests/unit/contact/test_numpy_sum.py`` checks it against ``np.sum``).
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def _block(a, lo, n):  # pragma: no cover - compiled
    """numpy's pairwise sum of ``a[lo:lo + n]`` for ``n <= 128`` (no split)."""
    if n < 8:
        res = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0 = a[lo]
    r1 = a[lo + 1]
    r2 = a[lo + 2]
    r3 = a[lo + 3]
    r4 = a[lo + 4]
    r5 = a[lo + 5]
    r6 = a[lo + 6]
    r7 = a[lo + 7]
    m = n - n % 8
    i = 8
    while i < m:
        r0 += a[lo + i]
        r1 += a[lo + i + 1]
        r2 += a[lo + i + 2]
        r3 += a[lo + i + 3]
        r4 += a[lo + i + 4]
        r5 += a[lo + i + 5]
        r6 += a[lo + i + 6]
        r7 += a[lo + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@numba.njit(cache=True)
def _pairwise(a, lo, n):  # pragma: no cover - compiled
    """numpy's pairwise sum of ``a[lo:lo + n]``: ``sum(first n2) + sum(rest)`` above 128 values, ``n2``
    half of ``n`` rounded down to a multiple of 8.

    The recursion of numpy's C code as a loop over an explicit stack (a recursive function compiled with
    ``cache=True`` crashes when numba loads it from the cache): depth-first, left part first, every
    node's sum formed as ``left + right`` as numpy does.
    """
    if n <= 128:
        return _block(a, lo, n)
    s_lo = np.empty(64, dtype=np.int64)  # 64 levels: n < 2^63
    s_n = np.empty(64, dtype=np.int64)
    s_left = np.empty(64)
    s_has_left = np.zeros(64, dtype=np.bool_)
    top = 0
    s_lo[0] = lo
    s_n[0] = n
    while True:
        # descend along left parts to a block
        l = s_lo[top]
        m = s_n[top]
        while m > 128:
            n2 = m // 2
            n2 -= n2 % 8
            top += 1
            s_lo[top] = l
            s_n[top] = n2
            s_has_left[top] = False
            m = n2
        v = _block(a, l, m)
        top -= 1
        # hand the sum up: a left part waits for its right part, a right part completes its node
        while True:
            if top < 0:
                return v
            if not s_has_left[top]:
                s_left[top] = v
                s_has_left[top] = True
                m = s_n[top]
                n2 = m // 2
                n2 -= n2 % 8
                top += 1
                s_lo[top] = s_lo[top - 1] + n2
                s_n[top] = m - n2
                s_has_left[top] = False
                break
            v = s_left[top] + v
            top -= 1


@numba.njit(cache=True)
def numpy_sum(a):  # pragma: no cover - compiled
    """``np.sum(a)`` of a C-contiguous float64 array ``a`` (any shape), the same float bit for bit."""
    return 0.0 + _pairwise(a.ravel(), 0, a.size)
