"""Compiled (numba) 7R problems: residuals, derivatives and Levenberg-Marquardt runs.

The residual functions are those of :class:`ftdesign.spatial7r._residual.IsotropyProblem`
(the reference, whose docstring gives the mathematics), for one parameter vector at a time:
the columns of eq. (22) from the angles, the upper triangle of ``J J^T / sigma^2 - I`` (21
entries, in the order of ``numpy.triu_indices(6)``), its derivatives with respect to the
free angles and to the linear-velocity norms; and the penalized residual ``[R; mu z]`` of
the nearest-weights search with its Jacobian
(``ftdesign.spatial7r.nearest._PenaltyProblem``). Compiled without fastmath, they agree
with the numpy ones to rounding (``tests/_compiled/test_spatial7r.py``).

A Levenberg-Marquardt run evaluates them a few hundred times on a 6 x 7 matrix, so the run
is compiled too: :func:`lmder` is MINPACK's ``lmder`` calling them directly, without the
per-call Python overhead of :func:`scipy.optimize.leastsq`. It is built from the MINPACK-1
routines ``enorm``, ``qrfac``, ``qrsolv`` and ``lmpar`` (J. J. More, B. S. Garbow and
K. E. Hillstrom, *User Guide for MINPACK-1*, Argonne National Laboratory report ANL-80-74,
1980). Every stored number is computed by the same floating-point operations, in the same
order, as in MINPACK (no reassociation, no fused multiply-add), so :func:`lmder`
reproduces MINPACK's iterates bit for bit (``tests/_compiled/test_spatial7r.py`` checks it
against MINPACK written out in Python).

It is also bit for bit the C translation of MINPACK that :func:`scipy.optimize.leastsq` runs
(scipy >= 1.15), with one known exception: when a column norm has fallen so far that
``qrfac`` recomputes it, scipy's translation sums one entry past the column (the first
entry of the next one, or memory past the matrix for the last). That happens once a column
has all but vanished, in rank-deficient Jacobians (those of 8 joints; some steps of the
nearest-weights penalty problem), and there this module follows MINPACK. On the 7-joint
exact solve the two agree to the last bit on every start tested.

What differs from MINPACK is the schedule, never the arithmetic of a stored number.
MINPACK's loops are chains of dependent additions, divisions and square roots; where the
chains are independent of one another they are interleaved so that the processor overlaps
them:

- :func:`column_norms` and :func:`qrfac` sum four columns at a time, each column still
  summed from its first entry to its last;
- :func:`qrsolv` applies the Givens rotations that eliminate ``D`` along anti-diagonals.
  Rotation ``(j, k)`` (row ``j`` of ``D`` against pivot ``k``) depends only on ``(j, k - 1)``
  and ``(j - 1, k)``, so the rotations with the same ``j + k`` touch disjoint numbers;
  MINPACK runs them row by row, and every number sees the same rotations in the same
  order either way.

Loop indices are unsigned (``numba.uintp``): numba then skips its negative-index
wraparound, three integer instructions per array access that also keep LLVM from
vectorizing the elementwise loops (which changes no result: no reduction is vectorized).

Storage is MINPACK's column-major one, transposed into numpy's row-major: the ``m x n``
Jacobian is ``a`` of shape ``(n, m)``, ``a[j, i]`` its entry in row ``i`` and column ``j``.
After :func:`qrfac`, ``R(i, j) = a[j, i]`` for ``i < j`` (the diagonal is ``rdiag``).
:func:`qrsolv` leaves ``a`` unchanged and returns ``S`` (``P^T (A^T A + D D) P = S^T S``) in
a work array, ``work[0, j, i] = S(i, j)`` for ``i > j``, the numbers MINPACK keeps in the
strict lower triangle of its ``r``.

Everything :func:`lmder` calls lives in this one module on purpose: numba checks a cached
function against its own source file only, so a cached :func:`lmder` would keep a stale
copy of a routine changed in another file (as for :mod:`ftdesign._compiled._kernels`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, uintp

__all__ = ["constants", "residual", "jacobian_angles", "jacobian_norms", "penalty_norms",
           "penalty_residual", "penalty_jacobian", "lmder", "fit_isotropy", "fit_penalty",
           "EPSMCH", "DWARF", "enorm", "column_norms", "qrfac", "qrsolv", "lmpar",
           "qrsolv_work"]

#: Row and column indices of the 21 residual entries (``numpy.triu_indices(6)``).
_IU = np.ascontiguousarray(np.stack(np.triu_indices(6)))


# --- MINPACK: the linear algebra of lmder ------------------------------------------------

#: Machine precision and smallest positive normal double (MINPACK's ``dpmpar(1)``, ``(2)``).
EPSMCH = float(np.finfo(np.float64).eps)
DWARF = float(np.finfo(np.float64).tiny)

#: Thresholds of :func:`enorm` between small, intermediate and large components.
_RGIANT = 2.0**63.5
_RDWARF = 0.5 / _RGIANT


@njit(cache=True, nogil=True, error_model="numpy")
def _enorm_scaled(v):  # pragma: no cover - compiled
    """MINPACK's ``enorm`` in full: three sums, the small and large ones scaled."""
    n = v.shape[0]
    s1 = 0.0
    s2 = 0.0
    s3 = 0.0
    x1max = 0.0
    x3max = 0.0
    agiant = _RGIANT / n
    for i in range(uintp(n)):
        xabs = abs(v[i])
        if xabs <= _RDWARF or xabs >= agiant:
            if xabs > _RDWARF:  # large component
                if xabs > x1max:
                    t = x1max / xabs
                    s1 = 1.0 + s1 * (t * t)
                    x1max = xabs
                else:
                    t = xabs / x1max
                    s1 += t * t
            elif xabs > x3max:  # small component
                t = x3max / xabs
                s3 = 1.0 + s3 * (t * t)
                x3max = xabs
            elif xabs != 0.0:
                t = xabs / x3max
                s3 += t * t
        else:
            s2 += xabs * xabs
    if s1 != 0.0:
        return x1max * math.sqrt(s1 + (s2 / x1max) / x1max)
    if s2 != 0.0:
        if s2 >= x3max:
            return math.sqrt(s2 * (1.0 + (x3max / s2) * (x3max * s3)))
        return math.sqrt(x3max * ((s2 / x3max) + (x3max * s3)))
    return x3max * math.sqrt(s3)


@njit(cache=True, nogil=True, error_model="numpy")
def enorm(v):  # pragma: no cover - compiled
    """Euclidean norm of ``v`` as MINPACK's ``enorm`` computes it (no overflow, no underflow).

    When every ``|v_i|`` is intermediate (neither below ``2^-64.5`` nor above
    ``2^63.5 / n``) ``enorm`` reduces to ``sqrt(v_1^2 + ... + v_n^2)`` summed in order,
    computed here without its per-entry branches; otherwise it runs in full.
    """
    n = v.shape[0]
    agiant = _RGIANT / n
    s2 = 0.0
    inside = True
    for i in range(uintp(n)):
        xabs = abs(v[i])
        inside &= (xabs > _RDWARF) & (xabs < agiant)
        s2 += xabs * xabs
    if inside and n > 0:
        return math.sqrt(s2)  # MINPACK's sqrt(s2 * (1 + (x3max / s2) (x3max s3))), x3max = 0
    return _enorm_scaled(v)


@njit(cache=True, nogil=True, error_model="numpy")
def column_norms(a, out):  # pragma: no cover - compiled
    """:func:`enorm` of every row of ``a`` (the columns of the Jacobian) into ``out``,
    four rows at a time."""
    n, m = a.shape
    agiant = _RGIANT / m
    un = uintp(n)
    um = uintp(m)
    k = uintp(0)
    while k + uintp(3) < un:
        k1 = k + uintp(1)
        k2 = k + uintp(2)
        k3 = k + uintp(3)
        s0 = s1 = s2 = s3 = 0.0
        inside = True
        for i in range(um):
            x0 = abs(a[k, i])
            x1 = abs(a[k1, i])
            x2 = abs(a[k2, i])
            x3 = abs(a[k3, i])
            inside &= ((x0 > _RDWARF) & (x0 < agiant) & (x1 > _RDWARF) & (x1 < agiant)
                       & (x2 > _RDWARF) & (x2 < agiant) & (x3 > _RDWARF) & (x3 < agiant))
            s0 += x0 * x0
            s1 += x1 * x1
            s2 += x2 * x2
            s3 += x3 * x3
        if inside and m > 0:
            out[k] = math.sqrt(s0)
            out[k1] = math.sqrt(s1)
            out[k2] = math.sqrt(s2)
            out[k3] = math.sqrt(s3)
        else:
            for q in range(k, k + uintp(4)):
                out[q] = _enorm_scaled(a[q])
        k += uintp(4)
    while k < un:
        out[k] = enorm(a[k])
        k += uintp(1)


@njit(cache=True, nogil=True, error_model="numpy")
def qrfac(a, ipvt, rdiag, acnorm, wa):  # pragma: no cover - compiled
    """Householder QR with column pivoting of the Jacobian held as ``a`` (n, m), in place.

    On return ``rdiag`` holds the diagonal of ``R``, ``acnorm`` the column norms of the
    input and ``ipvt`` (unsigned) the permutation (column ``j`` of ``A P`` is column
    ``ipvt[j]`` of ``A``); ``wa`` (n,) is a work array.
    """
    n, m = a.shape
    un = uintp(n)
    um = uintp(m)
    one = uintp(1)
    column_norms(a, acnorm)
    for j in range(un):
        rdiag[j] = acnorm[j]
        wa[j] = rdiag[j]
        ipvt[j] = j
    for j in range(min(um, un)):
        kmax = j
        for k in range(j, un):
            if rdiag[k] > rdiag[kmax]:
                kmax = k
        if kmax != j:
            for i in range(um):
                temp = a[j, i]
                a[j, i] = a[kmax, i]
                a[kmax, i] = temp
            rdiag[kmax] = rdiag[j]
            wa[kmax] = wa[j]
            p = ipvt[j]
            ipvt[j] = ipvt[kmax]
            ipvt[kmax] = p
        ajnorm = enorm(a[j, j:])
        if ajnorm == 0.0:
            rdiag[j] = -ajnorm
            continue
        if a[j, j] < 0.0:
            ajnorm = -ajnorm
        for i in range(j, um):
            a[j, i] = a[j, i] / ajnorm
        a[j, j] = a[j, j] + 1.0
        if j == un - one:
            rdiag[j] = -ajnorm
            continue
        # For each later column k: s = sum_i a(i, j) a(i, k) from i = j down, then
        # a(:, k) -= (s / a(j, j)) a(:, j); four columns at a time.
        ajj = a[j, j]
        k = j + one
        while k + uintp(3) < un:
            k1 = k + one
            k2 = k + uintp(2)
            k3 = k + uintp(3)
            s0 = s1 = s2 = s3 = 0.0
            for i in range(j, um):
                aji = a[j, i]
                s0 += aji * a[k, i]
                s1 += aji * a[k1, i]
                s2 += aji * a[k2, i]
                s3 += aji * a[k3, i]
            t0 = s0 / ajj
            t1 = s1 / ajj
            t2 = s2 / ajj
            t3 = s3 / ajj
            for i in range(j, um):
                aji = a[j, i]
                a[k, i] = a[k, i] - t0 * aji
                a[k1, i] = a[k1, i] - t1 * aji
                a[k2, i] = a[k2, i] - t2 * aji
                a[k3, i] = a[k3, i] - t3 * aji
            k += uintp(4)
        while k < un:
            s0 = 0.0
            for i in range(j, um):
                s0 += a[j, i] * a[k, i]
            t0 = s0 / ajj
            for i in range(j, um):
                a[k, i] = a[k, i] - t0 * a[j, i]
            k += one
        # The norm downdates, MINPACK's after each column's update, read only that column:
        # one loop of independent divisions and square roots.
        for q in range(j + one, un):
            if rdiag[q] != 0.0:
                temp = a[q, j] / rdiag[q]
                rdiag[q] = rdiag[q] * math.sqrt(max(0.0, 1.0 - temp * temp))
                t = rdiag[q] / wa[q]
                if 0.05 * (t * t) <= EPSMCH:
                    rdiag[q] = enorm(a[q, j + one :])
                    wa[q] = rdiag[q]
        rdiag[j] = -ajnorm


def qrsolv_work(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Work arrays of :func:`qrsolv` and :func:`lmpar` for ``n`` unknowns."""
    return np.empty((2, n, n)), np.empty((3, n))


@njit(cache=True, nogil=True, error_model="numpy")
def qrsolv(r, ipvt, diag, qtb, x, sdiag, wa, work, vec):  # pragma: no cover - compiled
    """Least-squares solution ``x`` of ``A x = b``, ``D x = 0`` from the QR of ``A``.

    ``r`` (n, at least n) holds ``R`` as :func:`qrfac` leaves it with the diagonal put
    back (``r[j, i] = R(i, j)``, ``i <= j``) and is not changed. ``qtb`` is the first ``n``
    entries of ``Q^T b``, ``diag`` the diagonal of ``D``. On return ``sdiag`` holds the
    diagonal of ``S`` and ``work[0]`` the rest (``work[0, j, i] = S(i, j)``, ``i > j``).
    ``wa`` (n,), ``work`` (2, n, n) and ``vec`` (3, n) are work arrays (one array for all
    the rows being eliminated, so the compiler sees they are distinct from ``S``).
    """
    n = x.shape[0]
    un = uintp(n)
    z = uintp(0)
    one = uintp(1)
    two = uintp(2)
    for j in range(un):
        for i in range(j, un):
            work[z, j, i] = r[i, j]  # work[0, k, k] is the working diagonal, MINPACK's r(k,k)
        x[j] = r[j, j]
        wa[j] = qtb[j]
    for j in range(un):  # work[1, j] is MINPACK's sdiag while row j of D is eliminated
        d = diag[ipvt[j]]
        if d != 0.0:
            for k in range(j, un):
                work[one, j, k] = 0.0
            work[one, j, j] = d
            vec[z, j] = 0.0  # the running entry of (Q^T b, 0) of row j (MINPACK's qtbpj)
    for t in range(2 * n - 1):
        jlo = uintp(max(0, t - (n - 1)))
        jhi = uintp(t // 2)
        ut = uintp(t)
        for j in range(jlo, jhi + one):  # the rotations (j, k = t - j) of anti-diagonal t
            k = ut - j
            sdk = work[one, j, k]
            if diag[ipvt[j]] == 0.0 or sdk == 0.0:
                continue
            skk = work[z, k, k]
            if abs(skk) < abs(sdk):
                cotan = skk / sdk
                sin = 0.5 / math.sqrt(0.25 + 0.25 * (cotan * cotan))
                cos = sin * cotan
            else:
                tan = sdk / skk
                cos = 0.5 / math.sqrt(0.25 + 0.25 * (tan * tan))
                sin = cos * tan
            vec[one, j] = cos
            vec[two, j] = sin
        for j in range(jlo, jhi + one):
            k = ut - j
            sdk = work[one, j, k]
            if diag[ipvt[j]] == 0.0 or sdk == 0.0:
                continue
            cos = vec[one, j]
            sin = vec[two, j]
            skk = work[z, k, k] * cos
            work[z, k, k] = skk + sin * sdk
            wk = wa[k]
            q = vec[z, j]
            wa[k] = cos * wk + sin * q
            vec[z, j] = -sin * wk + cos * q
            for i in range(k + one, un):
                u = work[z, k, i]
                v = work[one, j, i]
                work[z, k, i] = cos * u + sin * v
                work[one, j, i] = -sin * u + cos * v
    for j in range(un):
        sdiag[j] = work[z, j, j]
    nsing = un
    for j in range(un):
        if sdiag[j] == 0.0 and nsing == un:
            nsing = j
        if nsing < un:
            wa[j] = 0.0
    for k in range(one, nsing + one):
        j = nsing - k
        ssum = 0.0
        for i in range(j + one, nsing):
            ssum += work[z, j, i] * wa[i]
        wa[j] = (wa[j] - ssum) / sdiag[j]
    for j in range(un):
        x[ipvt[j]] = wa[j]


@njit(cache=True, nogil=True, error_model="numpy")
def lmpar(r, ipvt, diag, qtb, delta, par, x, sdiag, wa1, wa2, work,
          vec):  # pragma: no cover - compiled
    """More's Levenberg-Marquardt parameter: returns ``par`` and the step ``x``.

    ``x`` solves ``A x = b``, ``sqrt(par) D x = 0`` in the least-squares sense with either
    ``par = 0`` and ``||D x|| - delta <= delta / 10``, or ``par > 0`` and
    ``| ||D x|| - delta | <= delta / 10`` (at most ten iterations). ``r``, ``ipvt`` and
    ``qtb`` are those of :func:`qrsolv`; ``wa1``, ``wa2`` (n,), ``work`` and ``vec``
    (:func:`qrsolv_work`) are work arrays.
    """
    n = x.shape[0]
    un = uintp(n)
    z = uintp(0)
    one = uintp(1)
    nsing = un
    for j in range(un):
        wa1[j] = qtb[j]
        if r[j, j] == 0.0 and nsing == un:
            nsing = j
        if nsing < un:
            wa1[j] = 0.0
    for k in range(one, nsing + one):
        j = nsing - k
        wa1[j] = wa1[j] / r[j, j]
        temp = wa1[j]
        for i in range(j):
            wa1[i] = wa1[i] - r[j, i] * temp
    for j in range(un):
        x[ipvt[j]] = wa1[j]
    it = 0
    for j in range(un):
        wa2[j] = diag[j] * x[j]
    dxnorm = enorm(wa2)
    fp = dxnorm - delta
    if fp <= 0.1 * delta:
        return 0.0
    parl = 0.0
    if nsing == un:
        for j in range(un):
            lj = ipvt[j]
            wa1[j] = diag[lj] * (wa2[lj] / dxnorm)
        for j in range(un):
            ssum = 0.0
            for i in range(j):
                ssum += r[j, i] * wa1[i]
            wa1[j] = (wa1[j] - ssum) / r[j, j]
        temp = enorm(wa1)
        parl = ((fp / delta) / temp) / temp
    for j in range(un):
        ssum = 0.0
        for i in range(j + one):
            ssum += r[j, i] * qtb[i]
        wa1[j] = ssum / diag[ipvt[j]]
    gnorm = enorm(wa1)
    paru = gnorm / delta
    if paru == 0.0:
        paru = DWARF / min(delta, 0.1)
    par = min(max(par, parl), paru)
    if par == 0.0:
        par = gnorm / dxnorm
    while True:
        it += 1
        if par == 0.0:
            par = max(DWARF, paru * 0.001)
        temp = math.sqrt(par)
        for j in range(un):
            wa1[j] = temp * diag[j]
        qrsolv(r, ipvt, wa1, qtb, x, sdiag, wa2, work, vec)
        for j in range(un):
            wa2[j] = diag[j] * x[j]
        dxnorm = enorm(wa2)
        temp = fp
        fp = dxnorm - delta
        if abs(fp) <= 0.1 * delta or (parl == 0.0 and fp <= temp and temp < 0.0) or it == 10:
            return par
        for j in range(un):
            lj = ipvt[j]
            wa1[j] = diag[lj] * (wa2[lj] / dxnorm)
        for j in range(un):
            wa1[j] = wa1[j] / sdiag[j]
            temp = wa1[j]
            for i in range(j + one, un):
                wa1[i] = wa1[i] - work[z, j, i] * temp
        temp = enorm(wa1)
        parc = ((fp / delta) / temp) / temp
        if fp > 0.0:
            parl = max(parl, par)
        if fp < 0.0:
            paru = min(paru, par)
        par = max(parl, par + parc)


# --- The 7R residuals and their derivatives --------------------------------------------

@njit(cache=True, nogil=True, error_model="numpy")
def _trig(x, c, n, T):  # pragma: no cover - compiled
    """``T[i] = (cos a, sin a, cos b, sin b, cos g, sin g)`` of joint ``i`` (n, 6), from the
    free angles ``x`` (3 (n - 1)) and the gauge joint's angles in ``c``."""
    gauge = uintp(c[0])
    f = uintp(0)
    for i in range(uintp(n)):
        if i == gauge:
            a, b, g = c[1], c[2], c[3]
        else:
            a, b, g = x[uintp(3) * f], x[uintp(3) * f + uintp(1)], x[uintp(3) * f + uintp(2)]
            f += uintp(1)
        T[i, 0] = math.cos(a)
        T[i, 1] = math.sin(a)
        T[i, 2] = math.cos(b)
        T[i, 3] = math.sin(b)
        T[i, 4] = math.cos(g)
        T[i, 5] = math.sin(g)


@njit(cache=True, nogil=True, error_model="numpy")
def _columns(T, v_norms, J):  # pragma: no cover - compiled
    """``J`` (6 x n), the columns of eq. (22), from the cosines and sines ``T`` of
    :func:`_trig`: ``omega = [ca cb, sa cb, sb]``, ``v = s (cg e1 + sg e2)`` with
    ``e1 = [ca sb, sa sb, -cb]`` and ``e2 = [sa, -ca, 0]``."""
    for i in range(uintp(v_norms.shape[0])):
        ca, sa, cb, sb, cg, sg = T[i, 0], T[i, 1], T[i, 2], T[i, 3], T[i, 4], T[i, 5]
        s = v_norms[i]
        J[0, i] = s * (cg * (ca * sb) + sg * sa)
        J[1, i] = s * (cg * (sa * sb) + sg * (-ca))
        J[2, i] = s * (cg * (-cb) + sg * 0.0)
        J[3, i] = ca * cb
        J[4, i] = sa * cb
        J[5, i] = sb


@njit(cache=True, nogil=True, error_model="numpy")
def residual(x, v_norms, c, iu, out):  # pragma: no cover - compiled
    """Upper triangle of ``J J^T / sigma^2 - I`` into ``out`` (21,)."""
    n = v_norms.shape[0]
    sigma2 = c[4]
    T = np.empty((n, 6))
    J = np.empty((6, n))
    _trig(x, c, n, T)
    _columns(T, v_norms, J)
    for t in range(uintp(iu.shape[1])):
        r = uintp(iu[0, t])
        k2 = uintp(iu[1, t])
        acc = 0.0
        for k in range(uintp(n)):
            acc += J[r, k] * J[k2, k]
        out[t] = acc / sigma2 - (1.0 if r == k2 else 0.0)


@njit(cache=True, nogil=True, error_model="numpy")
def _jacobian_angles(T, J, v_norms, gauge, sigma2, iu, out):  # pragma: no cover - compiled
    """:func:`jacobian_angles` from the cosines and sines ``T`` and the columns ``J``."""
    D = np.empty((3, 6))
    nt = uintp(iu.shape[1])
    f = uintp(0)
    for i in range(uintp(v_norms.shape[0])):
        if i == gauge:
            continue
        s = v_norms[i]
        ca, sa, cb, sb, cg, sg = T[i, 0], T[i, 1], T[i, 2], T[i, 3], T[i, 4], T[i, 5]
        # d/d alpha: omega -> [-sa cb, ca cb, 0], e1 -> [-sa sb, ca sb, 0], e2 -> [ca, sa, 0]
        D[0, 0] = s * (cg * (-sa * sb) + sg * ca)
        D[0, 1] = s * (cg * (ca * sb) + sg * sa)
        D[0, 2] = s * (cg * 0.0 + sg * 0.0)
        D[0, 3] = -sa * cb
        D[0, 4] = ca * cb
        D[0, 5] = 0.0
        # d/d beta: omega -> -e1, e1 -> omega, e2 -> 0
        D[1, 0] = s * (cg * (ca * cb))
        D[1, 1] = s * (cg * (sa * cb))
        D[1, 2] = s * (cg * sb)
        D[1, 3] = -(ca * sb)
        D[1, 4] = -(sa * sb)
        D[1, 5] = cb  # -(-cb)
        # d/d gamma: v -> s (-sg e1 + cg e2), omega -> 0
        D[2, 0] = s * (-sg * (ca * sb) + cg * sa)
        D[2, 1] = s * (-sg * (sa * sb) + cg * (-ca))
        D[2, 2] = s * (-sg * (-cb) + cg * 0.0)
        D[2, 3] = 0.0
        D[2, 4] = 0.0
        D[2, 5] = 0.0
        for k in range(uintp(3)):
            col = uintp(3) * f + k
            for t in range(nt):
                r = uintp(iu[0, t])
                q = uintp(iu[1, t])
                out[t, col] = (D[k, r] * J[q, i] + J[r, i] * D[k, q]) / sigma2
        f += uintp(1)


@njit(cache=True, nogil=True, error_model="numpy")
def _jacobian_norms(J, v_norms, sigma2, iu, out):  # pragma: no cover - compiled
    """:func:`jacobian_norms` from the columns ``J``."""
    d = np.zeros(6)
    for i in range(uintp(v_norms.shape[0])):
        safe = v_norms[i] if v_norms[i] > 0 else 1.0
        for r in range(uintp(3)):
            d[r] = J[r, i] / safe
        for t in range(uintp(iu.shape[1])):
            r = uintp(iu[0, t])
            q = uintp(iu[1, t])
            out[t, i] = (d[r] * J[q, i] + J[r, i] * d[q]) / sigma2


@njit(cache=True, nogil=True, error_model="numpy")
def jacobian_angles(x, v_norms, c, iu, out):  # pragma: no cover - compiled
    """d residual / d free angles into ``out`` (21, 3 (n - 1)); column ``3 f + k`` is angle
    ``k`` of the ``f``-th free joint."""
    n = v_norms.shape[0]
    T = np.empty((n, 6))
    J = np.empty((6, n))
    _trig(x, c, n, T)
    _columns(T, v_norms, J)
    _jacobian_angles(T, J, v_norms, uintp(c[0]), c[4], iu, out)


@njit(cache=True, nogil=True, error_model="numpy")
def jacobian_norms(x, v_norms, c, iu, out):  # pragma: no cover - compiled
    """d residual / d ||v_i|| into ``out`` (21, n) (zero where ``||v_i|| = 0``, as in the
    reference)."""
    n = v_norms.shape[0]
    T = np.empty((n, 6))
    J = np.empty((6, n))
    _trig(x, c, n, T)
    _columns(T, v_norms, J)
    _jacobian_norms(J, v_norms, c[4], iu, out)


@njit(cache=True, nogil=True, error_model="numpy")
def _penalty_norms(w, P, z, r, floor, s, ds, want_ds):  # pragma: no cover - compiled
    """``||v_i||`` (into ``s``) at the weights ``w + P z`` and its derivative with respect to
    ``z`` (into ``ds``, n x (n - 1)): ``nu = sqrt(r) |w'| / ||w'||`` (eq. 15, 29),
    ``s = sqrt(max(sigma^2 (1 - nu^2) - 1, floor))`` (eq. 23), as
    ``ftdesign.spatial7r.nearest._PenaltyProblem.norms``; ``ds`` only if ``want_ds``."""
    n = w.shape[0]
    m = z.shape[0]
    wz = np.empty(n)
    for i in range(n):
        acc = w[i]
        for k in range(m):
            acc += P[i, k] * z[k]
        wz[i] = acc
    norm2 = 0.0
    for i in range(n):
        norm2 += wz[i] * wz[i]
    norm = math.sqrt(norm2)
    root_r = math.sqrt(r)
    s2 = n / 3.0
    nu = np.empty(n)
    u = np.empty(n)
    sign = np.empty(n)
    for i in range(n):
        a = abs(wz[i])
        nu[i] = root_r * a / norm
        u[i] = a / norm
        sign[i] = 1.0 if wz[i] > 0 else (-1.0 if wz[i] < 0 else 0.0)
        s[i] = math.sqrt(max(s2 * (1.0 - nu[i] * nu[i]) - 1.0, floor))
    if not want_ds:
        return
    # d nu_i / d w_j = sqrt(r) (delta_ij - u_i u_j) / ||w|| * sign(w_j); ds = diag(c) dnu P
    dnu = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            dnu[i, j] = root_r * ((1.0 if i == j else 0.0) - u[i] * u[j]) / norm * sign[j]
    for i in range(n):
        c = -s2 * nu[i] / s[i]
        for k in range(m):
            acc = 0.0
            for j in range(n):
                acc += dnu[i, j] * P[j, k]
            ds[i, k] = c * acc


@njit(cache=True, nogil=True, error_model="numpy")
def penalty_norms(w, P, z, r, floor, s, ds):  # pragma: no cover - compiled
    """``||v_i||`` (into ``s``) at the weights ``w + P z`` and its derivative with respect to
    ``z`` (into ``ds``, n x (n - 1)): ``nu = sqrt(r) |w'| / ||w'||`` (eq. 15, 29),
    ``s = sqrt(max(sigma^2 (1 - nu^2) - 1, floor))`` (eq. 23), as
    ``ftdesign.spatial7r.nearest._PenaltyProblem.norms``."""
    _penalty_norms(w, P, z, r, floor, s, ds, True)


@njit(cache=True, nogil=True, error_model="numpy")
def penalty_residual(y, w, P, pen, c, iu, out):  # pragma: no cover - compiled
    """``[R(theta, s(z)); mu z]`` into ``out`` (21 + n - 1) for ``y = [theta; z]``, with
    ``pen = [r, floor, mu]`` and ``s(z)`` of :func:`penalty_norms`, as
    ``ftdesign.spatial7r.nearest._PenaltyProblem.residual``."""
    n = w.shape[0]
    nx = 3 * (n - 1)
    nt = iu.shape[1]
    s = np.empty(n)
    _penalty_norms(w, P, y[nx:], pen[0], pen[1], s, np.empty((0, 0)), False)
    residual(y[:nx], s, c, iu, out[:nt])
    mu = pen[2]
    for k in range(n - 1):
        out[nt + k] = mu * y[nx + k]


@njit(cache=True, nogil=True, error_model="numpy")
def penalty_jacobian(y, w, P, pen, c, iu, out):  # pragma: no cover - compiled
    """Derivative of :func:`penalty_residual` with respect to ``y`` into ``out``
    (21 + n - 1, 3 (n - 1) + n - 1): ``[dR/dtheta, dR/ds ds/dz; 0, mu I]``."""
    n = w.shape[0]
    nx = 3 * (n - 1)
    nt = iu.shape[1]
    s = np.empty(n)
    ds = np.empty((n, n - 1))
    _penalty_norms(w, P, y[nx:], pen[0], pen[1], s, ds, True)
    T = np.empty((n, 6))
    J = np.empty((6, n))
    _trig(y[:nx], c, n, T)
    _columns(T, s, J)
    _jacobian_angles(T, J, s, uintp(c[0]), c[4], iu, out[:nt, :nx])
    jn = np.empty((nt, n))
    _jacobian_norms(J, s, c[4], iu, jn)
    for t in range(nt):
        for k in range(n - 1):
            acc = 0.0
            for i in range(n):
                acc += jn[t, i] * ds[i, k]
            out[t, nx + k] = acc
    mu = pen[2]
    for k in range(n - 1):
        for col in range(nx + n - 1):
            out[nt + k, col] = 0.0
        out[nt + k, nx + k] = mu


#: Problem codes of :func:`lmder` (numba does not cache functions that take compiled
#: functions as arguments, so the residual is chosen by a code).
ISOTROPY, PENALTY = 0, 1


@njit(cache=True, nogil=True, error_model="numpy")
def _evaluate(kind, want_jac, x, v_norms, w, P, pen, c, iu, fvec, fjac):  # pragma: no cover
    if kind == ISOTROPY:
        if want_jac:
            jacobian_angles(x, v_norms, c, iu, fjac)
        else:
            residual(x, v_norms, c, iu, fvec)
    elif want_jac:
        penalty_jacobian(x, w, P, pen, c, iu, fjac)
    else:
        penalty_residual(x, w, P, pen, c, iu, fvec)


@njit(cache=True, nogil=True, error_model="numpy")
def lmder(kind, x, fvec, v_norms, w, P, pen, c, iu, ftol, xtol, gtol, maxfev,
          factor):  # pragma: no cover - compiled
    """MINPACK ``lmder`` on the residual ``kind`` (:data:`ISOTROPY`: :func:`residual` of
    the free angles ``x`` with norms ``v_norms``; :data:`PENALTY`: :func:`penalty_residual`
    of ``x = [theta; z]``), scaling mode 1, no printing.

    The iteration of :func:`scipy.optimize.leastsq` with ``Dfun``, ``diag=None`` and these
    ``ftol``, ``xtol``, ``gtol``, ``maxfev`` and ``factor``, bit for bit (the module
    docstring gives the exception, rank-deficient Jacobians): ``x`` (in and out) ends at
    the last accepted iterate and ``fvec`` holds its residual. Returns MINPACK's
    ``(info, nfev, njev)``.
    """
    n = x.shape[0]
    m = fvec.shape[0]
    un = uintp(n)  # unsigned loop indices: no wraparound code (see ftdesign._compiled.spatial7r)
    um = uintp(m)
    one = uintp(1)
    a = np.empty((n, m))  # the Jacobian, transposed (contiguous columns)
    at = a.T
    diag = np.empty(n)
    qtf = np.empty(n)
    wa1 = np.empty(n)
    wa2 = np.empty(n)
    wa3 = np.empty(n)
    wa4 = np.empty(m)
    wa5 = np.empty(n)  # MINPACK passes wa4 here; its first n entries are all lmpar uses
    ipvt = np.empty(n, dtype=np.uintp)
    work, vec = np.empty((2, n, n)), np.empty((3, n))  # those of qrsolv_work
    info = 0
    _evaluate(kind, False, x, v_norms, w, P, pen, c, iu, fvec, at)
    nfev = 1
    njev = 0
    fnorm = enorm(fvec)
    par = 0.0
    it = 1
    delta = 0.0
    xnorm = 0.0
    while True:
        _evaluate(kind, True, x, v_norms, w, P, pen, c, iu, fvec, at)
        njev += 1
        qrfac(a, ipvt, wa1, wa2, wa3)
        if it == 1:
            for j in range(un):
                diag[j] = wa2[j] if wa2[j] != 0.0 else 1.0
            for j in range(un):
                wa3[j] = diag[j] * x[j]
            xnorm = enorm(wa3)
            delta = factor * xnorm
            if delta == 0.0:
                delta = factor
        for i in range(um):
            wa4[i] = fvec[i]
        for j in range(un):
            if a[j, j] != 0.0:
                ssum = 0.0
                for i in range(j, um):
                    ssum += a[j, i] * wa4[i]
                temp = -ssum / a[j, j]
                for i in range(j, um):
                    wa4[i] = wa4[i] + a[j, i] * temp
            a[j, j] = wa1[j]
            qtf[j] = wa4[j]
        gnorm = 0.0
        if fnorm != 0.0:
            for j in range(un):
                lj = ipvt[j]
                if wa2[lj] != 0.0:
                    ssum = 0.0
                    for i in range(j + one):
                        ssum += a[j, i] * (qtf[i] / fnorm)
                    gnorm = max(gnorm, abs(ssum / wa2[lj]))
        if gnorm <= gtol:
            info = 4
            break
        for j in range(un):
            diag[j] = max(diag[j], wa2[j])
        while True:
            par = lmpar(a, ipvt, diag, qtf, delta, par, wa1, wa2, wa3, wa5, work, vec)
            for j in range(un):
                wa1[j] = -wa1[j]
                wa2[j] = x[j] + wa1[j]
                wa3[j] = diag[j] * wa1[j]
            pnorm = enorm(wa3)
            if it == 1:
                delta = min(delta, pnorm)
            _evaluate(kind, False, wa2, v_norms, w, P, pen, c, iu, wa4, at)
            nfev += 1
            fnorm1 = enorm(wa4)
            actred = -1.0
            if 0.1 * fnorm1 < fnorm:
                t = fnorm1 / fnorm
                actred = 1.0 - t * t
            for j in range(un):
                wa3[j] = 0.0
                temp = wa1[ipvt[j]]
                for i in range(j + one):
                    wa3[i] = wa3[i] + a[j, i] * temp
            temp1 = enorm(wa3) / fnorm
            temp2 = (math.sqrt(par) * pnorm) / fnorm
            prered = temp1 * temp1 + temp2 * temp2 / 0.5
            dirder = -(temp1 * temp1 + temp2 * temp2)
            ratio = actred / prered if prered != 0.0 else 0.0
            if ratio <= 0.25:
                temp = (0.5 * dirder) / (dirder + 0.5 * actred) if actred < 0.0 else 0.5
                if 0.1 * fnorm1 >= fnorm or temp < 0.1:
                    temp = 0.1
                delta = temp * min(delta, pnorm / 0.1)
                par = par / temp
            elif par == 0.0 or ratio >= 0.75:
                delta = pnorm / 0.5
                par = par * 0.5
            if ratio >= 0.0001:
                for j in range(un):
                    x[j] = wa2[j]
                    wa2[j] = diag[j] * x[j]
                for i in range(um):
                    fvec[i] = wa4[i]
                xnorm = enorm(wa2)
                fnorm = fnorm1
                it += 1
            small = abs(actred) <= ftol and prered <= ftol and 0.5 * ratio <= 1.0
            if small:
                info = 1
            if delta <= xtol * xnorm:
                info = 3 if small else 2
            if info != 0:
                return info, nfev, njev
            if nfev >= maxfev:
                info = 5
            if abs(actred) <= EPSMCH and prered <= EPSMCH and 0.5 * ratio <= 1.0:
                info = 6
            if delta <= EPSMCH * xnorm:
                info = 7
            if gnorm <= EPSMCH:
                info = 8
            if info != 0:
                return info, nfev, njev
            if ratio >= 0.0001:
                break
    return info, nfev, njev


#: Placeholders for the arrays :func:`lmder` does not use for a problem.
_NO_VECTOR = np.empty(0)
_NO_MATRIX = np.empty((0, 0))


def fit_isotropy(x, v_norms, c, iu, tol, maxfev, factor, fvec):
    """:func:`lmder` on :func:`residual` from the free angles ``x`` (overwritten by the end
    point; ``fvec`` (21,) gets its residual); returns ``(info, nfev, njev)``. Plain Python:
    one compiled :func:`lmder` serves both problems (each compiled caller would optimize
    its own copy of it)."""
    return lmder(ISOTROPY, x, fvec, v_norms, _NO_VECTOR, _NO_MATRIX, _NO_VECTOR, c, iu, tol,
                 tol, tol, maxfev, factor)


def fit_penalty(y, w, P, pen, c, iu, tol, maxfev, factor, fvec):
    """:func:`lmder` on :func:`penalty_residual` from ``y = [theta; z]`` (overwritten by the
    end point; ``fvec`` (21 + n - 1,) gets its residual); returns ``(info, nfev, njev)``."""
    return lmder(PENALTY, y, fvec, _NO_VECTOR, w, P, pen, c, iu, tol, tol, tol, maxfev,
                 factor)


def constants(gauge: int, gauge_angles: tuple[float, float, float],
              sigma2: float) -> tuple[np.ndarray, np.ndarray]:
    """The packed constants ``[gauge, alpha, beta, gamma, sigma^2]`` and the residual's
    index pairs, the last two arguments of :func:`residual` and the Jacobians."""
    return np.array([float(gauge), *gauge_angles, sigma2]), _IU
