"""Hypothesis strategies shared by the tests."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays


def probabilities(n: int, allow_zero: bool = True) -> st.SearchStrategy[np.ndarray]:
    """Probability vectors of length ``n``, not all zero, each in [0, 1]."""
    elems = st.floats(0.0 if allow_zero else 1e-3, 1.0, allow_nan=False)
    return arrays(np.float64, n, elements=elems).filter(lambda p: p.sum() > 1e-6)


@st.composite
def task_and_probabilities(draw, m_range=(2, 6), r_range=(1, 3), allow_zero=True):
    """``(m, p)`` with m in ``m_range`` and ``n = m + r``, r in ``r_range``."""
    m = draw(st.integers(*m_range))
    r = draw(st.integers(*r_range))
    p = draw(probabilities(m + r, allow_zero))
    return m, p


@st.composite
def random_matrices(draw, m_range=(1, 6), extra=(1, 3)):
    """Random real ``m x n`` matrices with ``m < n``, drawn from a seed."""
    m = draw(st.integers(*m_range))
    n = m + draw(st.integers(*extra))
    seed = draw(st.integers(0, 2**32 - 1))
    return np.random.default_rng(seed).standard_normal((m, n))


def random_isotropic(m: int, n: int, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """A Haar-random isotropic ``m x n`` Jacobian with singular values ``sigma``."""
    Q, R = np.linalg.qr(rng.standard_normal((n, n)))
    Q = Q * np.sign(np.diag(R))
    return sigma * Q[:m]
