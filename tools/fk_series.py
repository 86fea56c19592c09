#!/usr/bin/env python3
"""Small-D series of the Fukui-Kaneko closed form (physics.md), printed as the C++ table in libairbearing/src/gas.cpp.

The Abramowitz functions T_n(z) = int_0^inf t^n exp(-t^2 - z/t) dt have the convergent expansion (Mellin-Barnes:
T_n = (1/2 pi i) int Gamma(s) Gamma((n+1+s)/2)/2 z^-s ds, residues at s = -k)
    T_n(z) = sum_{k simple} (-1)^k/k! Gamma((n+1-k)/2)/2 z^k
           + sum_{j>=0} (-1)^(m+j)/(m! j!) z^m [psi(m+1) + psi(j+1)/2 - ln z],  m = n+1+2j (double poles),
where "simple" are the k that are not of the form n+1+2j. Put into the closed form, the O(1) parts of c11, c12,
c22 cancel exactly (c11 ~ z^5, c12 ~ z^3, c22 ~ z): in double precision the closed form loses them (c11 at
D = 1e-3 is 2.2e-17, computed from terms of size 8). Here the cancellation is done symbolically:
    det = c11 c22 - c12^2 = z^6 sum_a z^a (d_a0 + d_a1 L + d_a2 L^2),
    N   = sqrt(pi) z (c11 - z^2 (c12/6 - z^2 c22/144)) - det = z^7 sum_a z^a (n_a0 + n_a1 L + n_a2 L^2),
with L = ln z, and Qp = N / (z det). Terms to z^26 (after the shifts) give 1e-20 at z = 1 and 1e-17 at z = 2 against a 40-digit
quadrature of the closed form; the sums are well conditioned (sum |terms| / |sum| below 7 on (0, 1], 26 at z = 2).
Usage: python3 tools/fk_series.py > coefficients.txt (sympy; about 15 s).
"""
import sympy as sp

K = 34      # order of the T_n expansions (the products are cut at z^K before the shifts)
KEEP = 26   # highest power kept after the shifts z^6 (det) and z^7 (N)
z, L = sp.symbols('z L')


def t_series(n):
    s = 0
    for k in range(K + 1):
        if k - n - 1 >= 0 and (k - n - 1) % 2 == 0:  # double pole of Gamma(s) Gamma((n+1+s)/2) at s = -k
            j = (k - n - 1) // 2
            s += sp.Rational((-1) ** (k + j), sp.factorial(k) * sp.factorial(j)) * z ** k * (
                sp.harmonic(k) - sp.EulerGamma + (sp.harmonic(j) - sp.EulerGamma) / 2 - L)
        else:
            s += sp.Rational((-1) ** k, sp.factorial(k)) * sp.gamma(sp.Rational(n + 1 - k, 2)) / 2 * z ** k
    return sp.expand(s)


def cut(e):
    return sum(c * z ** a * L ** b for (a, b), c in sp.Poly(sp.expand(e), z, L).terms() if a <= K)


T0, T1, T2 = (t_series(n) for n in range(3))
rp = sp.sqrt(sp.pi)
c11 = cut(8 - z ** 3 * (rp / 12 - z / 16) - 2 * z * (4 + z ** 2) * T0 - (16 + z ** 2 * (8 + z ** 2 / 8)) * T1
          - z * (16 + z ** 2) * T2)
c22 = cut(1 - 2 * T1)
c12 = cut(2 - rp / 2 * z + z ** 2 / 4 - 2 * z * T0 - (4 + z ** 2 / 2) * T1 - 2 * z * T2)
det = cut(c11 * c22 - c12 ** 2)
N = cut(rp * z * (c11 - z ** 2 * (c12 / 6 - z ** 2 * c22 / 144)) - det)


def table(e, shift):
    rows = [[0, 0, 0] for _ in range(KEEP + 1)]
    for (a, b), c in sp.Poly(e, z, L).terms():
        assert a >= shift, "a lower power survived: the cancellation is not exact"
        if a - shift <= KEEP:
            rows[a - shift][b] = sp.N(c, 20)
    return rows


for name, e, shift in (("kFkSeriesDet", det, 6), ("kFkSeriesN", N, 7)):
    print(f"constexpr double {name}[{KEEP + 1}][3] = {{")
    for r in table(e, shift):
        print("    {" + ", ".join(f"{float(v):.17e}" for v in r) + "},")
    print("};")
