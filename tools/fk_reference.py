#!/usr/bin/env python3
"""Independent high-precision table of the Fukui-Kaneko Poiseuille flow rate Qp(D) and dQp/dD (physics.md closed
form), for libairbearing/tests/data/fk_qp_reference.txt.

Method (independent of gas.cpp's series and trapezoidal rule): the Abramowitz functions T_n(z) by mpmath's
tanh-sinh quadrature on [0, inf) split at the integrand's peak, at a working precision of 40 digits plus the
digits the closed form cancels at small D (c11 ~ D^5 from terms of size 8, and Qp ~ ln D from 1/D) and at large D
(the D^4 terms of c11 and c12^2); dQp/dD by a central difference with step 1e-15 D at that precision (error
~1e-30 relative). Printed with 20 significant digits.
Usage: python3 tools/fk_reference.py > libairbearing/tests/data/fk_qp_reference.txt (mpmath; a few minutes).
"""
import mpmath as mp


def qp(z):
    sp = mp.sqrt(mp.pi)
    peak = mp.cbrt(z / 2)  # maximum of t exp(-t^2 - z/t) is near (z/2)^(1/3)
    pts = sorted({mp.mpf(0), peak / 4, peak, 4 * peak + 1})
    T = [mp.quad(lambda t, n=n: t ** n * mp.exp(-t * t - z / t), pts + [mp.inf]) for n in range(3)]
    z2, z3 = z * z, z * z * z
    c11 = 8 - z3 * (sp / 12 - z / 16) - 2 * z * (4 + z2) * T[0] - (16 + z2 * (8 + z2 / 8)) * T[1] - z * (16 + z2) * T[2]
    c22 = 1 - 2 * T[1]
    c12 = 2 - sp / 2 * z + z2 / 4 - 2 * z * T[0] - (4 + z2 / 2) * T[1] - 2 * z * T[2]
    return sp / (c11 * c22 - c12 ** 2) * (c11 - z2 * (c12 / 6 - z2 * c22 / 144)) - 1 / z


def main():
    # 16 points per decade on [1e-5, 1e7], plus the points near D = 0.00306 where the old evaluation was not monotone
    ds = [mp.mpf(10) ** (mp.mpf(k) / 16 - 5) for k in range(12 * 16 + 1)]
    ds += [mp.mpf(s) for s in ("0.0030586", "0.00306", "0.003065", "0.00307", "0.003075", "0.00308")]
    print("# D  Qp(D)  dQp/dD: Fukui-Kaneko closed form, mpmath quadrature (tools/fk_reference.py)")
    for d in sorted(ds):
        lost = int(max(0, -6 * mp.log10(d), 2 * mp.log10(d)))
        with mp.workdps(40 + lost):
            d = mp.mpf(d)
            q = qp(d)
            h = d * mp.mpf(10) ** -15
            dq = (qp(d + h) - qp(d - h)) / (2 * h)
        print(mp.nstr(d, 20), mp.nstr(q, 20), mp.nstr(dq, 20))


if __name__ == "__main__":
    main()
