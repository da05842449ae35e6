"""MINPACK's ``lmder`` written out plainly in Python, the reference of the compiled one.

A line-by-line transcription of the MINPACK-1 routines ``lmder``, ``qrfac``, ``lmpar``,
``qrsolv`` and ``enorm`` (More, Garbow and Hillstrom, ANL-80-74, 1980) with 0-based indices,
Python floats (IEEE double, no fused multiply-add) and MINPACK's column-major storage
(``a[i + m * j]`` is row ``i``, column ``j``), in MINPACK's loop order. Slow, and only for
tests: :func:`ftdesign._compiled.spatial7r.lmder` reorders the loops but must reach the same
numbers.
"""

from __future__ import annotations

import math
from collections.abc import Callable

EPSMCH = 2.220446049250313e-16
DWARF = 2.2250738585072014e-308
RGIANT = 2.0**63.5
RDWARF = 0.5 / RGIANT


def enorm(x: list[float]) -> float:
    n = len(x)
    s1 = s2 = s3 = x1max = x3max = 0.0
    agiant = RGIANT / n if n else math.inf
    for v in x:
        xabs = abs(v)
        if xabs <= RDWARF or xabs >= agiant:
            if xabs > RDWARF:
                if xabs > x1max:
                    t = x1max / xabs
                    s1 = 1.0 + s1 * (t * t)
                    x1max = xabs
                else:
                    t = xabs / x1max
                    s1 += t * t
            elif xabs > x3max:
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


def qrfac(m: int, n: int, a: list[float], ipvt: list[int], rdiag: list[float],
          acnorm: list[float], wa: list[float]) -> None:
    for j in range(n):
        acnorm[j] = enorm(a[m * j: m * j + m])
        rdiag[j] = acnorm[j]
        wa[j] = rdiag[j]
        ipvt[j] = j
    for j in range(min(m, n)):
        kmax = j
        for k in range(j, n):
            if rdiag[k] > rdiag[kmax]:
                kmax = k
        if kmax != j:
            for i in range(m):
                a[i + m * j], a[i + m * kmax] = a[i + m * kmax], a[i + m * j]
            rdiag[kmax] = rdiag[j]
            wa[kmax] = wa[j]
            ipvt[j], ipvt[kmax] = ipvt[kmax], ipvt[j]
        ajnorm = enorm(a[j + m * j: m * j + m])
        if ajnorm == 0.0:
            rdiag[j] = -ajnorm
            continue
        if a[j + m * j] < 0.0:
            ajnorm = -ajnorm
        for i in range(j, m):
            a[i + m * j] /= ajnorm
        a[j + m * j] += 1.0
        for k in range(j + 1, n):
            s = 0.0
            for i in range(j, m):
                s += a[i + m * j] * a[i + m * k]
            temp = s / a[j + m * j]
            for i in range(j, m):
                a[i + m * k] -= temp * a[i + m * j]
            if rdiag[k] != 0.0:
                temp = a[j + m * k] / rdiag[k]
                rdiag[k] *= math.sqrt(max(0.0, 1.0 - temp * temp))
                t = rdiag[k] / wa[k]
                if 0.05 * (t * t) <= EPSMCH:
                    rdiag[k] = enorm(a[j + 1 + m * k: m * k + m])  # rows j+1 .. m-1
                    wa[k] = rdiag[k]
        rdiag[j] = -ajnorm


def qrsolv(n: int, r: list[float], ldr: int, ipvt: list[int], diag: list[float],
           qtb: list[float], x: list[float], sdiag: list[float], wa: list[float]) -> None:
    for j in range(n):
        for i in range(j, n):
            r[i + ldr * j] = r[j + ldr * i]
        x[j] = r[j + ldr * j]
        wa[j] = qtb[j]
    for j in range(n):
        dl = diag[ipvt[j]]
        if dl != 0.0:
            for k in range(j, n):
                sdiag[k] = 0.0
            sdiag[j] = dl
            qtbpj = 0.0
            for k in range(j, n):
                if sdiag[k] == 0.0:
                    continue
                rkk = r[k + ldr * k]
                if abs(rkk) < abs(sdiag[k]):
                    cotan = rkk / sdiag[k]
                    sin = 0.5 / math.sqrt(0.25 + 0.25 * (cotan * cotan))
                    cos = sin * cotan
                else:
                    tan = sdiag[k] / rkk
                    cos = 0.5 / math.sqrt(0.25 + 0.25 * (tan * tan))
                    sin = cos * tan
                r[k + ldr * k] = cos * rkk + sin * sdiag[k]
                temp = cos * wa[k] + sin * qtbpj
                qtbpj = -sin * wa[k] + cos * qtbpj
                wa[k] = temp
                for i in range(k + 1, n):
                    temp = cos * r[i + ldr * k] + sin * sdiag[i]
                    sdiag[i] = -sin * r[i + ldr * k] + cos * sdiag[i]
                    r[i + ldr * k] = temp
        sdiag[j] = r[j + ldr * j]
        r[j + ldr * j] = x[j]
    nsing = n
    for j in range(n):
        if sdiag[j] == 0.0 and nsing == n:
            nsing = j
        if nsing < n:
            wa[j] = 0.0
    for k in range(1, nsing + 1):
        j = nsing - k
        s = 0.0
        for i in range(j + 1, nsing):
            s += r[i + ldr * j] * wa[i]
        wa[j] = (wa[j] - s) / sdiag[j]
    for j in range(n):
        x[ipvt[j]] = wa[j]


def lmpar(n: int, r: list[float], ldr: int, ipvt: list[int], diag: list[float],
          qtb: list[float], delta: float, par: float, x: list[float],
          sdiag: list[float]) -> float:
    wa1 = [0.0] * n
    wa2 = [0.0] * n
    nsing = n
    for j in range(n):
        wa1[j] = qtb[j]
        if r[j + ldr * j] == 0.0 and nsing == n:
            nsing = j
        if nsing < n:
            wa1[j] = 0.0
    for k in range(1, nsing + 1):
        j = nsing - k
        wa1[j] /= r[j + ldr * j]
        temp = wa1[j]
        for i in range(j):
            wa1[i] -= r[i + ldr * j] * temp
    for j in range(n):
        x[ipvt[j]] = wa1[j]
    it = 0
    for j in range(n):
        wa2[j] = diag[j] * x[j]
    dxnorm = enorm(wa2)
    fp = dxnorm - delta
    if fp <= 0.1 * delta:
        return 0.0
    parl = 0.0
    if nsing == n:
        for j in range(n):
            lj = ipvt[j]
            wa1[j] = diag[lj] * (wa2[lj] / dxnorm)
        for j in range(n):
            s = 0.0
            for i in range(j):
                s += r[i + ldr * j] * wa1[i]
            wa1[j] = (wa1[j] - s) / r[j + ldr * j]
        temp = enorm(wa1)
        parl = ((fp / delta) / temp) / temp
    for j in range(n):
        s = 0.0
        for i in range(j + 1):
            s += r[i + ldr * j] * qtb[i]
        wa1[j] = s / diag[ipvt[j]]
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
            par = max(DWARF, 0.001 * paru)
        temp = math.sqrt(par)
        for j in range(n):
            wa1[j] = temp * diag[j]
        qrsolv(n, r, ldr, ipvt, wa1, qtb, x, sdiag, wa2)
        for j in range(n):
            wa2[j] = diag[j] * x[j]
        dxnorm = enorm(wa2)
        temp = fp
        fp = dxnorm - delta
        if abs(fp) <= 0.1 * delta or (parl == 0.0 and fp <= temp and temp < 0.0) or it == 10:
            return par
        for j in range(n):
            lj = ipvt[j]
            wa1[j] = diag[lj] * (wa2[lj] / dxnorm)
        for j in range(n):
            wa1[j] /= sdiag[j]
            temp = wa1[j]
            for i in range(j + 1, n):
                wa1[i] -= r[i + ldr * j] * temp
        temp = enorm(wa1)
        parc = ((fp / delta) / temp) / temp
        if fp > 0.0:
            parl = max(parl, par)
        if fp < 0.0:
            paru = min(paru, par)
        par = max(parl, par + parc)


def lmder(fun: Callable[[list[float]], list[float]],
          jac: Callable[[list[float]], list[list[float]]], x0: list[float], tol: float,
          maxfev: int, factor: float) -> tuple[list[float], list[float], int]:
    """Minimize ``||fun(x)||`` from ``x0`` (``ftol = xtol = gtol = tol``, mode 1); ``jac``
    returns the m rows of the Jacobian. Returns the end point, its residual and ``info``."""
    x = list(x0)
    n = len(x)
    fvec = list(fun(x))
    m = len(fvec)
    nfev = 1
    fnorm = enorm(fvec)
    par, it, delta, xnorm, info = 0.0, 1, 0.0, 0.0, 0
    diag = [0.0] * n
    while True:
        rows = jac(x)
        a = [float(rows[i][j]) for j in range(n) for i in range(m)]
        ipvt = [0] * n
        wa1, wa2, wa3 = [0.0] * n, [0.0] * n, [0.0] * n
        qrfac(m, n, a, ipvt, wa1, wa2, wa3)
        if it == 1:
            diag = [w if w != 0.0 else 1.0 for w in wa2]
            xnorm = enorm([diag[j] * x[j] for j in range(n)])
            delta = factor * xnorm
            if delta == 0.0:
                delta = factor
        wa4 = list(fvec)
        qtf = [0.0] * n
        for j in range(n):
            if a[j + m * j] != 0.0:
                s = 0.0
                for i in range(j, m):
                    s += a[i + m * j] * wa4[i]
                temp = -s / a[j + m * j]
                for i in range(j, m):
                    wa4[i] += a[i + m * j] * temp
            a[j + m * j] = wa1[j]
            qtf[j] = wa4[j]
        gnorm = 0.0
        if fnorm != 0.0:
            for j in range(n):
                lj = ipvt[j]
                if wa2[lj] != 0.0:
                    s = 0.0
                    for i in range(j + 1):
                        s += a[i + m * j] * (qtf[i] / fnorm)
                    gnorm = max(gnorm, abs(s / wa2[lj]))
        if gnorm <= tol:
            return x, fvec, 4
        diag = [max(diag[j], wa2[j]) for j in range(n)]
        while True:
            p = [0.0] * n
            sdiag = [0.0] * n
            par = lmpar(n, a, m, ipvt, diag, qtf, delta, par, p, sdiag)
            p = [-v for v in p]
            trial = [x[j] + p[j] for j in range(n)]
            pnorm = enorm([diag[j] * p[j] for j in range(n)])
            if it == 1:
                delta = min(delta, pnorm)
            ftrial = list(fun(trial))
            nfev += 1
            fnorm1 = enorm(ftrial)
            actred = -1.0
            if 0.1 * fnorm1 < fnorm:
                t = fnorm1 / fnorm
                actred = 1.0 - t * t
            w3 = [0.0] * n
            for j in range(n):
                temp = p[ipvt[j]]
                for i in range(j + 1):
                    w3[i] += a[i + m * j] * temp
            temp1 = enorm(w3) / fnorm
            temp2 = (math.sqrt(par) * pnorm) / fnorm
            prered = temp1 * temp1 + temp2 * temp2 / 0.5
            dirder = -(temp1 * temp1 + temp2 * temp2)
            ratio = actred / prered if prered != 0.0 else 0.0
            if ratio <= 0.25:
                temp = 0.5 * dirder / (dirder + 0.5 * actred) if actred < 0.0 else 0.5
                if 0.1 * fnorm1 >= fnorm or temp < 0.1:
                    temp = 0.1
                delta = temp * min(delta, pnorm / 0.1)
                par = par / temp
            elif par == 0.0 or ratio >= 0.75:
                delta = pnorm / 0.5
                par = 0.5 * par
            if ratio >= 0.0001:
                x = trial
                fvec = ftrial
                xnorm = enorm([diag[j] * x[j] for j in range(n)])
                fnorm = fnorm1
                it += 1
            small = abs(actred) <= tol and prered <= tol and 0.5 * ratio <= 1.0
            if small:
                info = 1
            if delta <= tol * xnorm:
                info = 3 if small else 2
            if info:
                return x, fvec, info
            if nfev >= maxfev:
                info = 5
            if abs(actred) <= EPSMCH and prered <= EPSMCH and 0.5 * ratio <= 1.0:
                info = 6
            if delta <= EPSMCH * xnorm:
                info = 7
            if gnorm <= EPSMCH:
                info = 8
            if info:
                return x, fvec, info
            if ratio >= 0.0001:
                break
