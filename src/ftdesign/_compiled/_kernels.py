"""The compiled (numba) loops of :mod:`ftdesign._compiled.postfailure`.

Every function here is compiled without ``fastmath`` (IEEE semantics) and cached on disk.
They live in one module on purpose: numba checks a cached function against its own source
file only, so a kernel cached in one file would keep a stale copy of a helper changed in
another. The one exception is the insertion sort shared by every kernel file
(:func:`ftdesign._compiled._sort.sort_by_key`), whose docstring says what to do after
changing it.

Small dense kernels
-------------------
:func:`eigh`, :func:`scaled_copy`, :func:`gram` and :func:`rayleigh` work on one small
matrix in preallocated arrays, so the loops over a stack of Jacobians allocate nothing.

The secular equation of a rank-one downdate
-------------------------------------------
With ``d`` ascending and every ``z_k`` non-zero, the eigenvalues are the roots of the
secular function ``f(lambda) = 1 - sum_k z_k^2 / (d_k - lambda)``, which decreases from
``+inf`` to ``-inf`` between consecutive poles: one root ``lambda_1`` below ``d_1`` (in
``[d_1 - ||z||^2, d_1)``) and one in each interval ``(d_{j-1}, d_j)``.

Each root is held as an offset ``x`` from a pole ``d_o`` (``lambda = d_o + x``), and every
difference ``d_k - lambda`` as ``(d_k - d_o) - x``, so none suffers cancellation. Each step
keeps the nearest pole on each side and replaces the rest of each side's sum by a constant
plus that pole's term, matched in value and slope at the current point (the rational
model of Bunch, Nielsen and Sorensen, as in LAPACK ``dlaed4``); the model's root, the root
of a quadratic, is the next point. For the outer root the model lies below ``f`` and the
iteration decreases monotonically from an upper bound; inside an interval it is kept in a
bracket and falls back to bisection if a step would leave it. Convergence is quadratic:
one to four steps.

Components with ``|z_k|`` at the rounding level deflate: ``d_k`` itself is an eigenvalue
(with eigenvector ``e_k``) and the pole is dropped (:func:`compress`); so do poles equal to
a neighbour within rounding, after a rotation in their eigenspace
(:func:`merge_close_poles`), as in LAPACK ``dlaed2``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ._sort import sort_by_key

__all__ = ["RAYLEIGH_LEVEL", "PARALLEL_BLOCK", "single_failure_kernel", "failure_set_kernel",
           "single_failure_parallel", "failure_set_parallel", "eigh", "compress",
           "merge_close_poles", "outer_root", "inner_root"]

#: Unit roundoff of float64.
EPS = float(np.finfo(np.float64).eps)

#: QR steps per eigenvalue before giving up (one to three are needed).
MAX_QR_STEPS = 40

#: Jacobians per block of the threaded kernels: each block allocates its own work arrays
#: (microseconds, against a millisecond or more of work); handed out one at a time
#: (``numba.set_parallel_chunksize(1)``, set by the caller: calling it in a kernel would
#: keep the kernel out of the disk cache), they keep both threads busy when a core is
#: shared with another process.
PARALLEL_BLOCK = 256


@njit(cache=True, nogil=True, error_model="numpy")
def _negligible(e, d0, d1, atol):  # pragma: no cover - compiled
    return abs(e) <= EPS * (abs(d0) + abs(d1)) or abs(e) <= atol


@njit(cache=True, nogil=True, error_model="numpy")
def eigh(A, V, d, e):  # pragma: no cover - compiled
    """Eigen-decomposition of the symmetric ``A`` (m x m, destroyed): ``d`` ascending, ``V``
    the orthonormal eigenvectors as columns; ``e`` is work space of length m.

    Householder reduction to tridiagonal form ``A = V T V^T``, then implicit QR steps with
    the Wilkinson shift on the unreduced blocks of ``T``; an off-diagonal entry deflates at
    the rounding level of its two diagonal neighbours, or of ``||A||_F``. The backward
    error is a few ``eps ||A||``, as for LAPACK.
    """
    m = A.shape[0]
    for r in range(m):
        for c in range(m):
            V[r, c] = 0.0
        V[r, r] = 1.0
    amax = 0.0
    for r in range(m):
        for c in range(m):
            amax = max(amax, abs(A[r, c]))
    if amax == 0.0:
        for r in range(m):
            d[r] = 0.0
        return
    # divide by a power of two (exact) so that the largest entry is in [0.5, 1): squares
    # of entries that matter neither overflow nor underflow
    expo = math.frexp(amax)[1]
    sc = math.ldexp(1.0, -expo)
    fro2 = 0.0
    for r in range(m):
        for c in range(m):
            A[r, c] *= sc
            fro2 += A[r, c] * A[r, c]
    atol = 1e-3 * EPS * math.sqrt(fro2)
    w = e  # work vectors until the tridiagonal form is read out
    p = d
    for k in range(m - 2):
        xn2 = 0.0
        cmax = 0.0
        for i in range(k + 2, m):
            xn2 += A[i, k] * A[i, k]
            cmax = max(cmax, abs(A[i, k]))
        if cmax <= atol:  # nothing to annihilate above the rounding level of A
            for i in range(k + 2, m):
                A[i, k] = 0.0
                A[k, i] = 0.0
            continue
        x0 = A[k + 1, k]
        xn = math.sqrt(xn2 + x0 * x0)
        alpha = -xn if x0 >= 0.0 else xn
        # Householder vector v = x - alpha e_1, kept in column k below the diagonal
        A[k + 1, k] = x0 - alpha
        beta = 2.0 / (A[k + 1, k] * A[k + 1, k] + xn2)
        pv = 0.0
        for i in range(k + 1, m):
            acc = 0.0
            for j in range(k + 1, m):
                acc += A[i, j] * A[j, k]
            p[i] = beta * acc
            pv += p[i] * A[i, k]
        half = 0.5 * beta * pv
        for i in range(k + 1, m):
            w[i] = p[i] - half * A[i, k]
        for i in range(k + 1, m):  # trailing block <- H A H = A - v w^T - w v^T
            vi = A[i, k]
            wi = w[i]
            for j in range(k + 1, m):
                A[i, j] -= vi * w[j] + wi * A[j, k]
        for r in range(m):  # V <- V H
            acc = 0.0
            for j in range(k + 1, m):
                acc += V[r, j] * A[j, k]
            acc *= beta
            for j in range(k + 1, m):
                V[r, j] -= acc * A[j, k]
        A[k + 1, k] = alpha
    for i in range(m):
        d[i] = A[i, i]
    for i in range(m - 1):
        e[i] = A[i + 1, i]
    e[m - 1] = 0.0
    h = m - 1
    for _ in range(MAX_QR_STEPS * m):
        if h <= 0:
            break
        if _negligible(e[h - 1], d[h - 1], d[h], atol):
            e[h - 1] = 0.0
            h -= 1
            continue
        lo = h - 1
        while lo > 0 and not _negligible(e[lo - 1], d[lo - 1], d[lo], atol):
            lo -= 1
        # Wilkinson shift: the eigenvalue of the trailing 2 x 2 closer to d[h]
        dd = 0.5 * (d[h - 1] - d[h])
        eh = e[h - 1]
        den = abs(dd) + math.sqrt(dd * dd + eh * eh)
        mu = d[h] - eh * eh / (den if dd >= 0.0 else -den)
        x = d[lo] - mu
        z = e[lo]
        for k in range(lo, h):  # chase the bulge down with Givens rotations
            r = math.sqrt(x * x + z * z)
            if r == 0.0:
                c = 1.0
                s = 0.0
            else:
                c = x / r
                s = z / r
            if k > lo:
                e[k - 1] = r
            a = d[k]
            b = d[k + 1]
            f = e[k]
            cs = c * s
            d[k] = c * c * a + 2.0 * cs * f + s * s * b
            d[k + 1] = s * s * a - 2.0 * cs * f + c * c * b
            e[k] = cs * (b - a) + (c * c - s * s) * f
            if k < h - 1:
                x = e[k]
                z = s * e[k + 1]
                e[k + 1] = c * e[k + 1]
            for i in range(m):
                qk = V[i, k]
                qk1 = V[i, k + 1]
                V[i, k] = c * qk + s * qk1
                V[i, k + 1] = c * qk1 - s * qk
    for i in range(m):
        d[i] = math.ldexp(d[i], expo)
    for i in range(m - 1):  # selection sort, ascending, columns of V along
        j = i
        for k in range(i + 1, m):
            if d[k] < d[j]:
                j = k
        if j != i:
            t = d[i]
            d[i] = d[j]
            d[j] = t
            for r in range(m):
                t = V[r, i]
                V[r, i] = V[r, j]
                V[r, j] = t


@njit(cache=True, nogil=True, error_model="numpy")
def scaled_copy(J, b, Js):  # pragma: no cover - compiled
    """Copy ``J[b]`` into ``Js`` times ``2^-e``, where ``2^e`` is the power of two above its
    largest ``|entry|`` (exact: the largest entry becomes [0.5, 1) in magnitude, as in
    :mod:`ftdesign.measures`). Returns ``2^-e``, or 0.0 for a zero matrix."""
    m, n = Js.shape
    amax = 0.0
    for r in range(m):
        for c in range(n):
            a = abs(J[b, r, c])
            if a > amax:
                amax = a
    if amax == 0.0:
        return 0.0
    e = math.frexp(amax)[1]
    sc = math.ldexp(1.0, -e)
    for r in range(m):
        for c in range(n):
            Js[r, c] = J[b, r, c] * sc
    return sc


@njit(cache=True, nogil=True, error_model="numpy")
def gram(Js, keep, A):  # pragma: no cover - compiled
    """``A = sum_{c : keep[c]} j_c j_c^T`` over the columns ``j_c`` of ``Js`` (a sum, not a
    downdate: no cancellation)."""
    m, n = Js.shape
    for r in range(m):
        for s in range(r, m):
            acc = 0.0
            for c in range(n):
                if keep[c]:
                    acc += Js[r, c] * Js[s, c]
            A[r, s] = acc
            A[s, r] = acc


@njit(cache=True, nogil=True, error_model="numpy")
def rayleigh(Js, keep, y, v):  # pragma: no cover - compiled
    """``sum_{c : keep[c]} (j_c . v)^2`` for the unit vector ``v = y / ||y||`` (written to
    ``v``): the Rayleigh quotient of the reduced Gram matrix, computed from the Jacobian, so
    that its rounding error is that of ``J^T v`` and not that of the Gram matrix."""
    m, n = Js.shape
    nrm = 0.0
    for r in range(m):
        nrm += y[r] * y[r]
    nrm = math.sqrt(nrm)
    for r in range(m):
        v[r] = y[r] / nrm
    acc = 0.0
    for c in range(n):
        if keep[c]:
            w = 0.0
            for r in range(m):
                w += Js[r, c] * v[r]
            acc += w * w
    return acc


# --- the secular equation ----------------------------------------------------

#: Iterations before giving up (one to four are needed).
MAX_SECULAR = 80

#: A step smaller than this, relative to the offset, ends the iteration: the error left
#: after a step of the quadratically convergent iteration is of the order of its square.
SECULAR_STEP = 1e-9


@njit(cache=True, nogil=True, error_model="numpy")
def compress(d, z, dc, zc, idx):  # pragma: no cover - compiled
    """Keep the components of ``z`` above the rounding level of ``diag(d) - z z^T``.

    Dropping ``z_k`` changes ``z z^T`` by about ``2 |z_k| ||z||``; it is dropped when that is
    below a few ``eps max(|d|, ||z||^2)``. Writes the kept poles ``dc``, components ``zc``
    and their indices ``idx``; returns how many were kept.
    """
    m = d.shape[0]
    zn2 = 0.0
    for k in range(m):
        zn2 += z[k] * z[k]
    if zn2 == 0.0:
        return 0
    dabs = max(abs(d[0]), abs(d[m - 1]))
    ztol = 4.0 * EPS * max(dabs, zn2) / math.sqrt(zn2)
    q = 0
    for k in range(m):
        if abs(z[k]) > ztol:
            dc[q] = d[k]
            zc[q] = z[k]
            idx[q] = k
            q += 1
    return q


@njit(cache=True, nogil=True, error_model="numpy")
def merge_close_poles(d, z, V, Vw):  # pragma: no cover - compiled
    """Rotate away the components of ``z`` on (nearly) equal poles.

    Where ``d_k - d_{k-1}`` is at the rounding level, the columns ``k - 1, k`` of ``V`` span
    (to rounding) one eigenspace, and a rotation of the two makes ``z_{k-1} = 0``: ``d_{k-1}``
    then deflates with the rotated column as its eigenvector (the secular equation has no
    root in a vanishing interval). Chains of equal poles merge into the last one. When a
    rotation is needed, ``V`` is copied to ``Vw`` first and ``Vw`` is rotated; returns
    whether ``Vw`` holds the basis to use.
    """
    m = d.shape[0]
    zn2 = 0.0
    for k in range(m):
        zn2 += z[k] * z[k]
    dtol = 8.0 * EPS * max(max(abs(d[0]), abs(d[m - 1])), zn2)
    rotated = False
    for k in range(1, m):
        if z[k - 1] == 0.0 or d[k] - d[k - 1] > dtol:
            continue
        if not rotated:
            Vw[:, :] = V
            rotated = True
        r = math.sqrt(z[k - 1] * z[k - 1] + z[k] * z[k])
        c = z[k] / r
        s = z[k - 1] / r
        z[k - 1] = 0.0
        z[k] = r
        for i in range(m):
            a = Vw[i, k - 1]
            b = Vw[i, k]
            Vw[i, k - 1] = c * a - s * b
            Vw[i, k] = s * a + c * b
    return rotated


@njit(cache=True, nogil=True, error_model="numpy")
def _positive_root(a, bq, cq):  # pragma: no cover - compiled
    """The positive root of ``a t^2 + bq t - cq = 0`` for ``a > 0``, ``cq >= 0``, stably."""
    disc = math.sqrt(bq * bq + 4.0 * a * cq)
    if bq <= 0.0:
        return (disc - bq) / (2.0 * a)
    return 2.0 * cq / (bq + disc)


@njit(cache=True, nogil=True, error_model="numpy")
def outer_root(dc, zc, q):  # pragma: no cover - compiled
    """The smallest root, as ``tau = dc[0] - lambda_1 > 0`` (``q >= 1`` kept components).

    In ``tau``, ``g(tau) = 1 - z_0^2 / tau - phi(tau)`` with
    ``phi(tau) = sum_{k>0} z_k^2 / (dc_k - dc_0 + tau)``. The model replaces ``phi`` by
    ``r + s / (dc_1 - dc_0 + tau)`` matched in value and slope; it lies above ``phi``, so
    the next ``tau`` is never below the root, and the iteration decreases monotonically
    from the bound ``||z||^2``.
    """
    zp2 = zc[0] * zc[0]
    z2 = 0.0
    for k in range(q):
        z2 += zc[k] * zc[k]
    tau = z2
    if q == 1:
        return tau
    dp = dc[0]
    delta2 = dc[1] - dp
    # start: the two nearest poles exactly, the others at tau = 0 (an upper bound of their
    # sum), so that this model, too, lies below g and its root is above the root
    c0 = 0.0
    for k in range(2, q):
        den = dc[k] - dp
        if den <= 0.0:
            c0 = 2.0
            break
        c0 += zc[k] * zc[k] / den
    a = 1.0 - c0
    if a > 0.0:
        t0 = _positive_root(a, a * delta2 - zp2 - zc[1] * zc[1], zp2 * delta2)
        if 0.0 < t0 < tau:
            tau = t0
    lo = 0.0
    for _ in range(MAX_SECULAR):
        psi = zp2 / tau
        phi = 0.0
        dphi = 0.0
        for k in range(1, q):
            inv = 1.0 / ((dc[k] - dp) + tau)
            t = zc[k] * zc[k] * inv
            phi += t
            dphi += t * inv
        g = 1.0 - psi - phi
        if g <= 4.0 * EPS * (1.0 + psi + phi):
            break
        D2 = delta2 + tau
        s = dphi * D2 * D2
        a = 1.0 - (phi - s / D2)
        if a <= 0.0:
            break
        tnew = _positive_root(a, a * delta2 - zp2 - s, zp2 * delta2)
        if tnew >= tau:
            break
        if tnew <= lo:  # safeguard; in exact arithmetic the model never passes the root
            tnew = 0.5 * (lo + tau)
        if tau - tnew <= SECULAR_STEP * tnew:
            tau = tnew
            break
        tau = tnew
    return tau


@njit(cache=True, nogil=True, error_model="numpy")
def _inside(x, lo_x, hi_x):  # pragma: no cover - compiled
    # the bracket is closed (the root may sit on the midpoint end) but 0 is the pole
    return lo_x <= x <= hi_x and x != 0.0


@njit(cache=True, nogil=True, error_model="numpy")
def _model_step(A, B, C, lo_x, hi_x):  # pragma: no cover - compiled
    """The root of ``A x^2 + B x + C`` in the bracket ``[lo_x, hi_x]`` (not at the pole
    ``x = 0``), or NaN."""
    if A == 0.0:
        if B == 0.0:
            return math.nan
        x = -C / B
        return x if _inside(x, lo_x, hi_x) else math.nan
    disc = B * B - 4.0 * A * C
    if disc < 0.0:
        return math.nan
    t = -0.5 * (B + math.copysign(math.sqrt(disc), B))
    x1 = t / A
    if _inside(x1, lo_x, hi_x):
        return x1
    if t != 0.0:
        x2 = C / t
        if _inside(x2, lo_x, hi_x):
            return x2
    return math.nan


@njit(cache=True, nogil=True, error_model="numpy")
def inner_root(dc, zc, q, j):  # pragma: no cover - compiled
    """The root in ``(dc[j-1], dc[j])``, ``1 <= j < q``, as ``(o, x)``: ``lambda = dc[o] + x``
    with ``o`` the closer pole."""
    a = j - 1
    b = j
    gap = dc[b] - dc[a]
    half = 0.5 * gap
    za2 = zc[a] * zc[a]
    zb2 = zc[b] * zc[b]
    rest = 0.0  # the other poles' terms at the midpoint
    for k in range(q):
        if k != a and k != b:
            rest += zc[k] * zc[k] / ((dc[k] - dc[a]) - half)
    f = 1.0 - rest + za2 / half - zb2 / half
    if f > 0.0:  # the root is above the midpoint: measure from dc[b]
        o = b
        xl = -half
        xh = 0.0
    else:
        o = a
        xl = 0.0
        xh = half
    da = dc[a] - dc[o]
    db = dc[b] - dc[o]
    # start: the two poles exactly, the other terms frozen at the midpoint:
    # (1 - rest) (da - X)(db - X) - za2 (db - X) - zb2 (da - X) = 0
    A = 1.0 - rest
    x = _model_step(A, za2 + zb2 - A * (da + db), A * da * db - za2 * db - zb2 * da, xl, xh)
    if math.isnan(x):
        x = 0.5 * (xl + xh)
    for _ in range(MAX_SECULAR):
        psi = 0.0
        dpsi = 0.0
        for k in range(0, b):
            inv = 1.0 / ((dc[k] - dc[o]) - x)
            t = zc[k] * zc[k] * inv
            psi += t
            dpsi += t * inv
        phi = 0.0
        dphi = 0.0
        for k in range(b, q):
            inv = 1.0 / ((dc[k] - dc[o]) - x)
            t = zc[k] * zc[k] * inv
            phi += t
            dphi += t * inv
        f = 1.0 - psi - phi
        if abs(f) <= 4.0 * EPS * (1.0 + abs(psi) + phi):
            break
        if f > 0.0:
            xl = max(xl, x)
        else:
            xh = min(xh, x)
        ua = da - x
        ub = db - x
        qa = dpsi * ua * ua
        sb = dphi * ub * ub
        A = 1.0 - (psi - qa / ua) - (phi - sb / ub)
        # A (da - X)(db - X) - qa (db - X) - sb (da - X) = 0
        xn = _model_step(A, qa + sb - A * (da + db), A * da * db - qa * db - sb * da, xl, xh)
        if math.isnan(xn):
            xn = 0.5 * (xl + xh)
        step = abs(xn - x)
        x = xn
        if step <= SECULAR_STEP * abs(xn) or xh - xl <= 2.0 * EPS * max(abs(xl), abs(xh)):
            break
    return o, x


@njit(cache=True, nogil=True, error_model="numpy")
def vector(dc, zc, idx, q, o, x, y):  # pragma: no cover - compiled
    """Eigenvector of the root ``dc[o] + x`` in the coordinates of ``diag(d)`` (not
    normalized): ``y_k = z_k / (d_k - lambda)``, zero on the deflated components."""
    for k in range(y.shape[0]):
        y[k] = 0.0
    for k in range(q):
        y[idx[k]] = zc[k] / ((dc[k] - dc[o]) - x)


# --- the kernels ------------------------------------------------------------

#: Eigenvalues below this fraction of ``lambda_max(J J^T)`` are recomputed as Rayleigh
#: quotients of the reduced Jacobian (above it a Gram eigenvalue is accurate to about
#: ``20 eps / RAYLEIGH_LEVEL`` relative already, so a singular value to ``2e-11``).
RAYLEIGH_LEVEL = 1e-4

#: Below ``refine * lambda_max(J J^T)`` a value is still taken as a Rayleigh quotient, not
#: recomputed by an SVD, when it is at least ``RAYLEIGH_FLOOR * lambda_max`` and the next
#: eigenvalue is at least ``RAYLEIGH_GAP * lambda_max`` above it. The eigenvector is then
#: within an angle ``theta <~ 20 eps / RAYLEIGH_GAP`` of the exact one (Davis-Kahan, with
#: the Gram route's backward error ``<~ 20 eps lambda_max``), and the quotient within
#: ``theta^2 sigma_1^2 / (2 sigma)``: at most ``1e-17 sigma_1`` and ``1e-11 sigma`` at the
#: floor (``sigma >= 1e-6 sigma_1``), below the SVD's own rounding.
RAYLEIGH_GAP = 1e-3
RAYLEIGH_FLOOR = 1e-12


@njit(cache=True, nogil=True, error_model="numpy")
def _polish(Js, keep, V, y, W, v, lam, level):  # pragma: no cover - compiled
    """``lam``, or, below ``level``, the Rayleigh quotient at the eigenvector ``V y``."""
    if lam >= level:
        return lam
    m = V.shape[0]
    for r in range(m):
        acc = 0.0
        for k in range(m):
            acc += V[r, k] * y[k]
        W[r] = acc
    return rayleigh(Js, keep, W, v)


@njit(cache=True, nogil=True, error_model="numpy")
def _needs_svd(l1, l2, thresh, dmax):  # pragma: no cover - compiled
    """Whether the smallest eigenvalue ``l1`` (next ``l2``) must come from an SVD; NaN
    (never expected) does."""
    if l1 >= thresh:
        return False
    return not (l1 >= RAYLEIGH_FLOOR * dmax and l2 - l1 >= RAYLEIGH_GAP * dmax)


@njit(cache=True, nogil=True, error_model="numpy")
def _second(lam, cnt, jmin):  # pragma: no cover - compiled
    """The smallest of ``lam[:cnt]`` other than entry ``jmin`` (inf if none)."""
    best = math.inf
    for j in range(cnt):
        if j != jmin and lam[j] < best:
            best = lam[j]
    return best


@njit(cache=True, nogil=True, error_model="numpy")
def _downdate_values(d, dc, zc, idx, q, lam, org, off, count):  # pragma: no cover
    """The eigenvalues of ``diag(d) - z z^T`` from its compressed form: all ``m`` (every
    deflated ``d_k`` and every root) for ``count >= m``, else the first ``count`` deflated
    ones and the first ``count`` roots, which include the ``count`` smallest eigenvalues
    (``d`` is ascending and the roots interlace the kept poles). Returns how many were
    written."""
    m = d.shape[0]
    cnt = 0
    kept = 0
    ndefl = 0
    for k in range(m):
        if kept < q and idx[kept] == k:
            kept += 1
        elif ndefl < count:
            lam[cnt] = d[k]
            org[cnt] = -1 - k
            cnt += 1
            ndefl += 1
    if q > 0:
        tau = outer_root(dc, zc, q)
        lam[cnt] = dc[0] - tau
        org[cnt] = 0
        off[cnt] = -tau
        cnt += 1
        if count > 1:
            for j in range(1, min(q, count)):
                o, x = inner_root(dc, zc, q, j)
                lam[cnt] = dc[o] + x
                org[cnt] = o
                off[cnt] = x
                cnt += 1
    return cnt


@njit(cache=True, nogil=True, error_model="numpy")
def _argmin(lam, cnt):  # pragma: no cover - compiled
    jmin = 0
    for j in range(1, cnt):
        if lam[j] < lam[jmin]:
            jmin = j
    return jmin


@njit(cache=True, nogil=True, error_model="numpy")
def _unit(y, k):  # pragma: no cover - compiled
    for r in range(y.shape[0]):
        y[r] = 0.0
    y[k] = 1.0


@njit(cache=True, nogil=True, error_model="numpy")
def _singular_values(Js, keep, V, d, level, y, W, v, sc, out, b):  # pragma: no cover
    """Singular values of ``J`` (descending) from the eigen-decomposition of ``G``."""
    m = d.shape[0]
    for k in range(m):
        lam = d[k]
        if lam < level:
            _unit(y, k)
            lam = _polish(Js, keep, V, y, W, v, lam, level)
        out[b, m - 1 - k] = math.sqrt(max(lam, 0.0)) / sc


@njit(cache=True, nogil=True)
def _zero_jacobian(b, want_sv, vals, flag, sv, sv_flag):  # pragma: no cover - compiled
    """Results of an all-zero Jacobian ``b``: every value 0, none to refine."""
    vals[b] = 0.0
    flag[b] = False
    if want_sv:
        sv[b] = 0.0
        sv_flag[b] = False


@njit(cache=True, nogil=True, error_model="numpy")
def _diagonalize(A, V, d, e, refine):  # pragma: no cover - compiled
    """Eigen-decompose the Gram matrix ``A`` into ``V``, ``d`` (ascending); return its
    largest eigenvalue, the SVD refinement threshold and the Rayleigh level."""
    eigh(A, V, d, e)
    dmax = d[d.shape[0] - 1]
    return dmax, refine * dmax, RAYLEIGH_LEVEL * dmax


@njit(cache=True, nogil=True, error_model="numpy")
def _single_failure_range(J, lo, hi, refine, want_all, want_sv, vals, flag, sv,
                          sv_flag):  # pragma: no cover - compiled
    """:func:`single_failure_kernel` on the Jacobians ``lo`` to ``hi - 1``, with work
    arrays of its own (every one is written for a Jacobian before it is read)."""
    m, n = J.shape[1], J.shape[2]
    Js = np.empty((m, n))
    A = np.empty((m, m))
    V = np.empty((m, m))
    Vw = np.empty((m, m))
    d = np.empty(m)
    e = np.empty(m)
    z = np.empty(m)
    y = np.empty(m)
    W = np.empty(m)
    v = np.empty(m)
    dc = np.empty(m)
    zc = np.empty(m)
    idx = np.empty(m, dtype=np.int64)
    lam = np.empty(m)
    org = np.empty(m, dtype=np.int64)  # >= 0: pole of the root; < 0: deflated d[-1 - org]
    off = np.empty(m)
    keep = np.ones(n, dtype=np.bool_)
    for b in range(lo, hi):
        sc = scaled_copy(J, b, Js)
        if sc == 0.0:
            _zero_jacobian(b, want_sv, vals, flag, sv, sv_flag)
            continue
        gram(Js, keep, A)
        dmax, thresh, level = _diagonalize(A, V, d, e, refine)
        if want_sv:
            sv_flag[b] = _needs_svd(d[0], d[1] if m > 1 else math.inf, thresh, dmax)
            _singular_values(Js, keep, V, d, level, y, W, v, sc, sv, b)
        for i in range(n):
            for k in range(m):
                acc = 0.0
                for r in range(m):
                    acc += V[r, k] * Js[r, i]
                z[k] = acc
            Vi = Vw if merge_close_poles(d, z, V, Vw) else V
            q = compress(d, z, dc, zc, idx)
            keep[i] = False
            cnt = _downdate_values(d, dc, zc, idx, q, lam, org, off, m if want_all else 1)
            jmin = _argmin(lam, cnt)
            if lam[jmin] < thresh and not want_all:  # the gap to the next value decides
                cnt = _downdate_values(d, dc, zc, idx, q, lam, org, off, 2)
                jmin = _argmin(lam, cnt)
            flag[b, i] = _needs_svd(lam[jmin], _second(lam, cnt, jmin), thresh, dmax)
            top = cnt if want_all else 1
            for t in range(top):
                j = t if want_all else jmin
                if lam[j] < level:
                    if org[j] < 0:
                        _unit(y, -1 - org[j])
                    else:
                        vector(dc, zc, idx, q, org[j], off[j], y)
                    lam[j] = _polish(Js, keep, Vi, y, W, v, lam[j], level)
            if want_all:
                sort_by_key(lam, lam, lam.shape[0])  # cnt == m here
                for j in range(m):
                    vals[b, i, j] = math.sqrt(max(lam[m - 1 - j], 0.0)) / sc
            else:
                vals[b, i, 0] = math.sqrt(max(lam[jmin], 0.0)) / sc
            keep[i] = True


@njit(cache=True, nogil=True, error_model="numpy")
def single_failure_kernel(J, refine, want_all, want_sv, vals, flag, sv,
                          sv_flag):  # pragma: no cover - compiled
    """``k = 1`` by the secular equation. ``vals`` is ``(B, n, m)`` (descending) when
    ``want_all``, else ``(B, n, 1)`` (sigma_min)."""
    _single_failure_range(J, 0, J.shape[0], refine, want_all, want_sv, vals, flag, sv,
                          sv_flag)


@njit(cache=True, nogil=True, error_model="numpy", parallel=True)
def single_failure_parallel(J, refine, want_all, want_sv, vals, flag, sv,
                            sv_flag):  # pragma: no cover - compiled
    """:func:`single_failure_kernel` on numba's threads, one block of
    :data:`PARALLEL_BLOCK` Jacobians per iteration (the same values). Run it with
    ``numba.set_parallel_chunksize(1)``, so that free threads take the next block."""
    B = J.shape[0]
    blocks = (B + PARALLEL_BLOCK - 1) // PARALLEL_BLOCK
    for k in prange(blocks):
        _single_failure_range(J, k * PARALLEL_BLOCK, min(B, (k + 1) * PARALLEL_BLOCK), refine,
                              want_all, want_sv, vals, flag, sv, sv_flag)


@njit(cache=True, nogil=True, error_model="numpy")
def _downdated(G, Js, keep, A):  # pragma: no cover - compiled
    """``A = G - sum_{c : not keep[c]} j_c j_c^T``: the reduced Gram matrix from the full one
    (cheaper than the sum when few joints fail; rounding ``eps ||G||``, as the numpy
    route)."""
    m, n = Js.shape
    for r in range(m):
        for s in range(r, m):
            acc = G[r, s]
            for c in range(n):
                if not keep[c]:
                    acc -= Js[r, c] * Js[s, c]
            A[r, s] = acc
            A[s, r] = acc


@njit(cache=True, nogil=True, error_model="numpy")
def _smallest3(A, d, gap):  # pragma: no cover - compiled
    """The eigenvalues of the symmetric 3 x 3 ``A`` (ascending, into ``d``) from its
    characteristic polynomial (the eigenvector of the smallest: :func:`_vector3`).

    ``q(x) = det(x I - A)`` is concave and increasing below the smallest root, so Newton's
    method from a point below it (``c0 / c1``) rises monotonically to it; the two
    others solve the deflated quadratic. Returns False, leaving the work to :func:`eigh`,
    when that is not reliable: ``det A <= 0`` or the two smallest eigenvalues closer than
    ``gap`` (a double root makes Newton linear and the cross products small).
    """
    a00, a01, a02 = A[0, 0], A[0, 1], A[0, 2]
    a11, a12, a22 = A[1, 1], A[1, 2], A[2, 2]
    c2 = a00 + a11 + a22
    c1 = (a00 * a11 - a01 * a01) + (a00 * a22 - a02 * a02) + (a11 * a22 - a12 * a12)
    c0 = a00 * (a11 * a22 - a12 * a12) - a01 * (a01 * a22 - a12 * a02) \
        + a02 * (a01 * a12 - a11 * a02)
    if not (c0 > 0.0 and c1 > 0.0):
        return False
    # start at c0 / c1 = l1 l2 l3 / (l1 l2 + l1 l3 + l2 l3) <= l1: below the root, and close
    # to it when l1 is small (where it matters)
    x = c0 / c1
    converged = False
    for _ in range(40):
        qv = ((x - c2) * x + c1) * x - c0
        dq = (3.0 * x - 2.0 * c2) * x + c1
        if not dq > 0.0:
            return False
        xn = x - qv / dq
        if xn <= x or xn - x <= 2.0 * EPS * xn:
            converged = True
            x = max(x, xn)
            break
        x = xn
    if not converged:
        return False
    p = c2 - x
    prod = c0 / x
    disc = p * p - 4.0 * prod
    root = math.sqrt(disc if disc > 0.0 else 0.0)
    l3 = 0.5 * (p + root)
    l2 = prod / l3 if l3 > 0.0 else 0.0
    if not l2 - x >= gap:
        return False
    d[0] = x
    d[1] = l2
    d[2] = l3
    return True


@njit(cache=True, nogil=True, error_model="numpy")
def _vector3(A, x, V):  # pragma: no cover - compiled
    """Into ``V[:, 0]``: the unit eigenvector of the symmetric 3 x 3 ``A`` for its simple
    eigenvalue ``x``, the largest cross product of two rows of ``A - x I``; False if all
    vanish."""
    a00, a01, a02 = A[0, 0], A[0, 1], A[0, 2]
    a11, a12, a22 = A[1, 1], A[1, 2], A[2, 2]
    r00, r11, r22 = a00 - x, a11 - x, a22 - x
    best = -1.0
    for k in range(3):  # the cross products of rows (0, 1), (0, 2), (1, 2)
        if k == 0:
            u0, u1, u2, w0, w1, w2 = r00, a01, a02, a01, r11, a12
        elif k == 1:
            u0, u1, u2, w0, w1, w2 = r00, a01, a02, a02, a12, r22
        else:
            u0, u1, u2, w0, w1, w2 = a01, r11, a12, a02, a12, r22
        x0 = u1 * w2 - u2 * w1
        x1 = u2 * w0 - u0 * w2
        x2 = u0 * w1 - u1 * w0
        nrm = x0 * x0 + x1 * x1 + x2 * x2
        if nrm > best:
            best = nrm
            V[0, 0] = x0
            V[1, 0] = x1
            V[2, 0] = x2
    if not best > 0.0:
        return False
    nrm = math.sqrt(best)
    for r in range(3):
        V[r, 0] /= nrm
    return True


@njit(cache=True, nogil=True, error_model="numpy")
def _failure_set_range(J, lo, hi, keeps, refine, want_all, want_sv, vals, flag, sv,
                       sv_flag):  # pragma: no cover - compiled
    """:func:`failure_set_kernel` on the Jacobians ``lo`` to ``hi - 1``, with work arrays
    of its own (every one is written for a Jacobian before it is read)."""
    m, n = J.shape[1], J.shape[2]
    S = keeps.shape[0]
    Js = np.empty((m, n))
    G = np.empty((m, m))
    A = np.empty((m, m))
    V = np.empty((m, m))
    d = np.empty(m)
    e = np.empty(m)
    y = np.empty(m)
    W = np.empty(m)
    v = np.empty(m)
    lam = np.empty(m)
    full = np.ones(n, dtype=np.bool_)
    for b in range(lo, hi):
        sc = scaled_copy(J, b, Js)
        if sc == 0.0:
            _zero_jacobian(b, want_sv, vals, flag, sv, sv_flag)
            continue
        gram(Js, full, G)
        A[:, :] = G
        dmax, thresh, level = _diagonalize(A, V, d, e, refine)
        if want_sv:
            sv_flag[b] = _needs_svd(d[0], d[1] if m > 1 else math.inf, thresh, dmax)
            _singular_values(Js, full, V, d, level, y, W, v, sc, sv, b)
        for j in range(S):
            keep = keeps[j]
            # m = 3, sigma_min only: the characteristic polynomial (about 3x cheaper)
            fast = not want_all and m == 3
            if fast:
                _downdated(G, Js, keep, A)
                fast = _smallest3(A, d, RAYLEIGH_GAP * dmax)
                if fast and d[0] < level:
                    fast = _vector3(A, d[0], V)
            if not fast:
                gram(Js, keep, A)
                eigh(A, V, d, e)
            flag[b, j] = _needs_svd(d[0], d[1] if m > 1 else math.inf, thresh, dmax)
            top = m if want_all else 1
            for k in range(top):
                lam[k] = d[k]
                if d[k] < level:
                    _unit(y, k)
                    lam[k] = _polish(Js, keep, V, y, W, v, d[k], level)
            if want_all:
                sort_by_key(lam, lam, lam.shape[0])  # near-equal Rayleigh quotients may swap
                for k in range(m):
                    vals[b, j, k] = math.sqrt(max(lam[m - 1 - k], 0.0)) / sc
            else:
                vals[b, j, 0] = math.sqrt(max(lam[0], 0.0)) / sc


@njit(cache=True, nogil=True, error_model="numpy")
def failure_set_kernel(J, keeps, refine, want_all, want_sv, vals, flag, sv,
                       sv_flag):  # pragma: no cover - compiled
    """Any ``k``: each reduced Gram matrix diagonalized. ``vals`` as for
    :func:`single_failure_kernel`, with one row per failure set."""
    _failure_set_range(J, 0, J.shape[0], keeps, refine, want_all, want_sv, vals, flag, sv,
                       sv_flag)


@njit(cache=True, nogil=True, error_model="numpy", parallel=True)
def failure_set_parallel(J, keeps, refine, want_all, want_sv, vals, flag, sv,
                         sv_flag):  # pragma: no cover - compiled
    """:func:`failure_set_kernel` on numba's threads, as :func:`single_failure_parallel`."""
    B = J.shape[0]
    blocks = (B + PARALLEL_BLOCK - 1) // PARALLEL_BLOCK
    for k in prange(blocks):
        _failure_set_range(J, k * PARALLEL_BLOCK, min(B, (k + 1) * PARALLEL_BLOCK), keeps,
                           refine, want_all, want_sv, vals, flag, sv, sv_flag)
