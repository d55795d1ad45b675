#!/usr/bin/env python3
"""Reference spherical-harmonic gravity accelerations (JSON fixture), EGM96 up to degree 120.

For the ffsim crate (crates/ffsim, `env::gravity`, full C̄_nm / S̄_nm field).

Independent implementations used
--------------------------------
* mpmath 1.3.0 at 50 significant digits (raised to 60 + 2n for the Legendre sums), this
  script's own code, the PRIMARY values stored in `a_ecef` for every case (degree 2, 8, 20
  and 120). It takes the gradient of
      U = GM/r * sum_n sum_m (R/r)^n Pbar_nm(sin phi) (Cbar_nm cos m lam + Sbar_nm sin m lam)
  written in Cartesian form, which is regular on the rotation axis:
      r^-(n+1) Pbar_nm(z/r) (C cos m lam + S sin m lam)
        = N_nm r^-(n+m+1) P_n^(m)(z/r) (C Re (x+iy)^m + S Im (x+iy)^m),
  with P_n^(m) the m-th derivative of the Legendre polynomial P_n (exact integer
  coefficients from the explicit sum, no Condon-Shortley phase) and
  N_nm = sqrt((2 - delta_m0)(2n + 1)(n - m)! / (n + m)!). The gradient is analytic (chain
  rule, no finite differences). Coefficients are the file's decimals taken exactly.
  Self-checks (asserted): the gradient equals a central difference (h = 1e-9 m) of the
  potential written the textbook way (mpmath `legenp`, spherical coordinates) at two
  generic points; the degree-120 sums agree at two working precisions.
* satkit 0.24.1 (Rust, pip `satkit`, its compiled-in EGM96, Montenbruck & Gill's Cunningham
  recursion): `satkit.gravity(pos_itrf_m, model=satkit.gravmodel.egm96, degree=N, order=M)`,
  acceleration in ITRF, m/s^2, central term included. The CROSS-CHECK for degree <= 70 (it
  refuses degree > 70); its value is stored as `a_ecef_satkit` (null at degree 120). It uses
  the model file's GM = 3.986004415e14 (checked: degree 0 gives GM r/|r|^3 with that GM),
  not satkit.consts.GM = 3.986004418e14 (WGS-84).
  satkit-data 0.9.0 is installed too but, in 0.24.1, not read for the gravity field
  (the EGM96 coefficients to degree 70 are compiled into the extension; satkit-data's
  EGM96.gfc agrees with the project's file line by line to degree 120 anyway).
  satkit's coefficients for degree <= 20 are recovered from its accelerations (every single
  (n, m) term isolated by differences of truncated fields, then C̄, S̄ fitted by least
  squares against mpmath basis accelerations) and compared with the file's (asserted).
* Python 3.11.7 `random` (seed 20260611) for the sampling; numpy (only to call satkit; its
  version is recorded in the fixture).

Coefficients: the project's ICGEM file /work/shared/data/EGM96_deg120.gfc (override with
EGM96_GFC=/path), GM = 3.986004415e14 m^3/s^2 and R = 6378136.3 m from its header,
tide-free. sha256 recorded in the fixture.

Output (path relative to the repository root)
---------------------------------------------
    crates/ffsim/tests/data/gravity_egm96.json

Layout: {"source", "generator", "packages", "gm", "radius", "gfc_file", "gfc_sha256",
"description", "agreement", "cases": [{"degree", "order", "class", "r_ecef", "a_ecef",
"a_central", "a_noncentral", "a_ecef_satkit", "satkit_rel_diff_noncentral"}]}. a_central = -GM r/|r|^3 (the physical point-mass acceleration, pointing
to the Earth's centre), a_noncentral = a_ecef - a_central computed in mpmath and rounded once
(the test can check the non-central part without the cancellation of a double subtraction).
Positions are short decimals (whole millimetres, or a few digits near the poles) that any
float parser reads exactly.

Run: python3 tools/reference/gen_gravity.py   (pip install satkit==0.24.1 satkit-data==0.9.0
mpmath==1.3.0 numpy). About 2 minutes (mostly the satkit coefficient recovery and the
mpmath self-checks); deterministic (fixed seed, no timestamps).
"""
import hashlib
import json
import math
import os
import platform
import random

import mpmath
import numpy as np
import satkit
from mpmath import mp, mpf

mp.dps = 50

SEED = 20260611
REPO_ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT_PATH = os.path.join(REPO_ROOT, "crates", "ffsim", "tests", "data", "gravity_egm96.json")
GFC_PATH = os.environ.get("EGM96_GFC", "/work/shared/data/EGM96_deg120.gfc")
GENERATOR = "tools/reference/gen_gravity.py"
NMAX = 120
R_MIN, R_MAX = 6.5e6, 4.5e7


# --------------------------------------------------------------------------
# the ICGEM file
# --------------------------------------------------------------------------
def read_gfc(path):
    header, coef = {}, {}
    in_body = False
    with open(path) as fh:
        for line in fh:
            w = line.split()
            if not w:
                continue
            if not in_body:
                if w[0] == "end_of_head":
                    in_body = True
                elif len(w) == 2:
                    header[w[0]] = w[1]
                continue
            if w[0] == "gfc" and int(w[1]) <= NMAX:
                coef[(int(w[1]), int(w[2]))] = (w[3], w[4])
    return header, coef


# --------------------------------------------------------------------------
# mpmath reference
# --------------------------------------------------------------------------
_POLY = {}
_POLY_MP = {}


def legendre_derivative_polys(n):
    """Exact integer coefficient lists (ascending powers) of 2^n d^m P_n / dt^m, m = 0..n+1, from
    P_n(t) = 2^-n sum_k (-1)^k (2n-2k)! / (k! (n-k)! (n-2k)!) t^(n-2k)."""
    if n in _POLY:
        return _POLY[n]
    c = [0] * (n + 1)
    for k in range(n // 2 + 1):
        num = (-1) ** k * math.factorial(2 * n - 2 * k)
        den = math.factorial(k) * math.factorial(n - k) * math.factorial(n - 2 * k)
        assert num % den == 0
        c[n - 2 * k] = num // den
    polys = [c]
    for _ in range(n + 1):
        q = polys[-1]
        polys.append([q[i] * i for i in range(1, len(q))] or [0])
    _POLY[n] = polys
    return polys


def legendre_derivatives(n, mmax, t):
    """d^m P_n / dt^m at t, m = 0..mmax, at the current working precision."""
    key = (n, mp.prec)
    if key not in _POLY_MP:
        _POLY_MP[key] = [[mpf(c) for c in q] for q in legendre_derivative_polys(n)]
    scale = mpf(2) ** (-n)
    return [horner(q, t) * scale for q in _POLY_MP[key][: mmax + 1]]


def horner(coefs, t):
    acc = mpf(0)
    for c in reversed(coefs):
        acc = acc * t + c
    return acc


class Field:
    def __init__(self, header, coef):
        self.gm = mpf(header["earth_gravity_constant"])
        self.re = mpf(header["radius"])
        self.coef = {k: (mpf(c), mpf(s)) for k, (c, s) in coef.items()}
        self.coef_str = coef


def norm_factor(n, m):
    return mp.sqrt(mpf((2 if m else 1) * (2 * n + 1)) * mpf(math.factorial(n - m)) / mpf(math.factorial(n + m)))


def mp_accel(field, pos, degree, order, dps=None):
    """(central, noncentral) acceleration, lists of 3 mpf, at the double position taken exactly."""
    dps = dps or (60 + 2 * degree)
    with mp.workdps(dps):
        gm, re = field.gm, field.re
        x, y, z = (mpf(v) for v in pos)
        r2 = x * x + y * y + z * z
        r = mp.sqrt(r2)
        t = z / r
        dt = [-z * x / (r2 * r), -z * y / (r2 * r), (r2 - z * z) / (r2 * r)]
        # A_m + i B_m = (x + iy)^m
        A, B = [mpf(1)], [mpf(0)]
        for m in range(1, order + 1):
            A.append(A[-1] * x - B[-1] * y)
            B.append(A[-2] * y + B[-1] * x)
        central = [-gm * c / (r2 * r) for c in (x, y, z)]
        acc = [mpf(0)] * 3
        for n in range(2, degree + 1):
            d = legendre_derivatives(n, min(n, order) + 1, t)
            rn = re**n
            for m in range(0, min(n, order) + 1):
                c, s = field.coef[(n, m)]
                if c == 0 and s == 0:
                    continue
                k = gm * rn * norm_factor(n, m)
                e = n + m + 1
                rinv = 1 / r**e
                F = c * A[m] + s * B[m]
                if m > 0:
                    Fx = m * (c * A[m - 1] + s * B[m - 1])
                    Fy = m * (-c * B[m - 1] + s * A[m - 1])
                else:
                    Fx = Fy = mpf(0)
                D, Dp = d[m], d[m + 1]
                radial = -e * D * F / r2
                acc[0] += k * rinv * (radial * x + Dp * dt[0] * F + D * Fx)
                acc[1] += k * rinv * (radial * y + Dp * dt[1] * F + D * Fy)
                acc[2] += k * rinv * (radial * z + Dp * dt[2] * F)
        return [+v for v in central], [+v for v in acc]


def mp_potential_textbook(field, pos, degree, order):
    """U (non-central part) the textbook way: spherical coordinates, mpmath legenp (type 2,
    with its Condon-Shortley phase removed), for the gradient self-check."""
    x, y, z = pos
    r = mp.sqrt(x * x + y * y + z * z)
    sphi = z / r
    lam = mp.atan2(y, x)
    u = mpf(0)
    for n in range(2, degree + 1):
        for m in range(0, min(n, order) + 1):
            c, s = field.coef[(n, m)]
            pnm = (-1) ** m * mp.legenp(n, m, sphi, type=2)
            u += (field.re / r) ** n * norm_factor(n, m) * pnm * (c * mp.cos(m * lam) + s * mp.sin(m * lam))
    return field.gm / r * u


def self_check_gradient(field, degree=20):
    """mp_accel against a central difference (h = 1e-9 m, error ~(h/r)^2 ~ 1e-32) of the
    textbook potential, at two generic points."""
    h = mpf("1e-9")
    for pos in ([4.1e6, -3.3e6, 4.4e6], [-1.2e6, 6.9e6, -0.9e6]):
        _, acc = mp_accel(field, pos, degree, degree)
        for i in range(3):
            p1 = [mpf(v) for v in pos]
            p2 = list(p1)
            p1[i] += h
            p2[i] -= h
            num = (mp_potential_textbook(field, p1, degree, degree)
                   - mp_potential_textbook(field, p2, degree, degree)) / (2 * h)
            assert abs(num - acc[i]) < mpf("1e-25") * mp.norm(acc), (pos, i, num, acc[i])


# --------------------------------------------------------------------------
# satkit
# --------------------------------------------------------------------------
def sk(pos, degree, order):
    return [float(v) for v in satkit.gravity(np.array(pos, dtype=float), model=satkit.gravmodel.egm96,
                                             degree=degree, order=order)]


def sk_term(pos, n, m):
    """Acceleration of the single (n, m) term of satkit's field: differences of truncated fields."""
    def a(dg, od):
        if dg < 0 or od < 0:
            return np.zeros(3)
        return np.array(sk(pos, dg, min(od, dg)))
    return a(n, m) - a(n - 1, m) - a(n, m - 1) + a(n - 1, m - 1)


def mp_basis(field, pos, n, m):
    """Accelerations of C̄_nm = 1 (S = 0) and of S̄_nm = 1 (C = 0) alone."""
    out = []
    for cs in ((1, 0), (0, 1)):
        f = Field.__new__(Field)
        f.gm, f.re = field.gm, field.re
        f.coef = {(nn, mm): (mpf(0), mpf(0)) for nn in range(2, n + 1) for mm in range(0, nn + 1)}
        f.coef[(n, m)] = (mpf(cs[0]), mpf(cs[1]))
        out.append(np.array([float(v) for v in mp_accel(f, pos, n, m, dps=40)[1]]))
    return out


def recover_satkit_coefficients(field, nmax=20):
    """C̄, S̄ of satkit's compiled-in EGM96 for degree 2..nmax, fitted from its accelerations."""
    probe = [[6.5e6, 0.0, 0.0], [0.0, 5.0e6, 4.0e6], [-3.0e6, -3.5e6, 4.6e6], [2.0e6, -2.5e6, -5.8e6]]
    worst = (0.0, None)  # relative, over coefficients with |C|, |S| >= 1e-9
    absworst = (0.0, None)
    for n in range(2, nmax + 1):
        for m in range(0, n + 1):
            rows, rhs = [], []
            for p in probe:
                gc, gs = mp_basis(field, p, n, m)
                t = sk_term(p, n, m)
                for i in range(3):
                    rows.append([gc[i], gs[i]] if m else [gc[i]])
                    rhs.append(t[i])
            sol, *_ = np.linalg.lstsq(np.array(rows), np.array(rhs), rcond=None)
            c_file, s_file = (float(v) for v in field.coef_str[(n, m)])
            pairs = [(sol[0], c_file)] + ([(sol[1], s_file)] if m else [])
            for got, want in pairs:
                d = abs(got - want)
                if d > absworst[0]:
                    absworst = (d, (n, m))
                if abs(want) >= 1e-9 and d / abs(want) > worst[0]:
                    worst = (d / abs(want), (n, m))
    return worst, absworst


# --------------------------------------------------------------------------
# sampling
# --------------------------------------------------------------------------
def unit(rng):
    while True:
        v = [rng.uniform(-1, 1) for _ in range(3)]
        n = math.sqrt(sum(c * c for c in v))
        if 0.1 < n <= 1:
            return [c / n for c in v]


def mm(v):
    return round(v * 1000.0) / 1000.0


def sample(rng):
    def radius():
        return math.exp(rng.uniform(math.log(R_MIN), math.log(R_MAX)))

    def random_pos(rad=None):
        rad = rad or radius()
        return [mm(rad * c) for c in unit(rng)]

    def equator(rad=None):
        rad = rad or radius()
        lam = rng.uniform(-math.pi, math.pi)
        return [mm(rad * math.cos(lam)), mm(rad * math.sin(lam)), 0.0]

    cases = []

    def add(deg, order, cls, pos):
        cases.append({"degree": deg, "order": order, "class": cls, "r_ecef": pos})

    # degree 20 x 20: 38 cases
    for _ in range(20):
        add(20, 20, "random", random_pos())
    add(20, 20, "random", random_pos(R_MIN))
    add(20, 20, "random", random_pos(R_MAX))
    for z in (6.5e6, -6.5e6, 4.2164e7, -2.6560e7):
        add(20, 20, "pole", [0.0, 0.0, z])
    # within 1e-6 rad of the axis: colatitudes ~9.6e-7, 4.3e-7, 1.5e-9, 1.1e-12
    add(20, 20, "near_pole", [5.0, -4.0, 6.7e6])
    add(20, 20, "near_pole", [-2.5, 1.75, -7.1e6])
    add(20, 20, "near_pole", [0.0, 0.01, 6.9e6])
    add(20, 20, "near_pole", [-8e-6, 0.0, -7.3e6])
    add(20, 20, "equator", [6.5e6, 0.0, 0.0])
    add(20, 20, "equator", [0.0, -4.2164e7, 0.0])
    for _ in range(4):
        add(20, 20, "equator", equator())
    # J2 only: 12 cases
    for _ in range(6):
        add(2, 0, "random", random_pos())
    add(2, 0, "pole", [0.0, 0.0, 7.0e6])
    add(2, 0, "pole", [0.0, 0.0, -4.5e7])
    add(2, 0, "near_pole", [3.0, 4.0, 6.6e6])
    add(2, 0, "near_pole", [0.0, -1e-5, -6.6e6])
    add(2, 0, "equator", [7.0e6, 0.0, 0.0])
    add(2, 0, "equator", equator())
    # 8 x 4: 6 cases
    for _ in range(4):
        add(8, 4, "random", random_pos())
    add(8, 4, "pole", [0.0, 0.0, -6.8e6])
    add(8, 4, "near_pole", [1.5, 2.5, 6.8e6])
    # 120 x 120: 6 cases (mpmath only)
    for _ in range(3):
        add(120, 120, "random", random_pos(rng.uniform(6.5e6, 7.5e6)))
    add(120, 120, "pole", [0.0, 0.0, 6.6e6])
    add(120, 120, "near_pole", [-3.0, 2.0, -6.7e6])
    add(120, 120, "equator", equator(6.9e6))
    return cases


def relnorm(a, b):
    return max(abs(a[i] - b[i]) for i in range(3)) / math.sqrt(sum(v * v for v in b))


def main():
    with open(GFC_PATH, "rb") as fh:
        sha = hashlib.sha256(fh.read()).hexdigest()
    header, coef = read_gfc(GFC_PATH)
    assert float(header["earth_gravity_constant"]) == 3.986004415e14
    assert float(header["radius"]) == 6378136.3
    assert header["tide_system"] == "tide_free"
    assert all((n, m) in coef for n in range(2, NMAX + 1) for m in range(n + 1))
    assert (1, 0) not in coef and (1, 1) not in coef
    field = Field(header, coef)
    try:  # satkit-data's EGM96.gfc, if installed: the same decimals to degree 120
        import satkit_data
        _, coef_sd = read_gfc(os.path.join(os.path.dirname(satkit_data.__file__), "data", "EGM96.gfc"))
        assert all(coef_sd[k] == v for k, v in coef.items())
    except ImportError:
        pass

    self_check_gradient(field)

    rng = random.Random(SEED)
    cases = sample(rng)
    worst_nc = {}
    worst_full = {}
    worst_eps = 0.0
    for case in cases:
        pos, deg, od = case["r_ecef"], case["degree"], case["order"]
        central, nonc = mp_accel(field, pos, deg, od)
        if deg == 120:  # the Legendre sums at a second, higher working precision
            _, nonc2 = mp_accel(field, pos, deg, od, dps=120 + 2 * deg)
            assert all(abs(nonc[i] - nonc2[i]) < mpf("1e-40") * mp.norm(nonc) for i in range(3))
        full = [central[i] + nonc[i] for i in range(3)]
        case["a_ecef"] = [float(v) for v in full]
        case["a_central"] = [float(v) for v in central]
        case["a_noncentral"] = [float(v) for v in nonc]
        if deg <= 70:
            s = sk(pos, deg, od)
            case["a_ecef_satkit"] = s
            nc_mp = [float(v) for v in nonc]
            # satkit's non-central part, subtracting mpmath's exact central term (no extra rounding)
            nc_sk = [float(mpf(s[i]) - central[i]) for i in range(3)]
            key = "%dx%d" % (deg, od)
            e = relnorm(nc_sk, nc_mp)
            ef = relnorm(s, case["a_ecef"])
            worst_nc[key] = max(worst_nc.get(key, 0.0), e)
            worst_full[key] = max(worst_full.get(key, 0.0), ef)
            worst_eps = max(worst_eps, ef / 2.0**-52)
            case["satkit_rel_diff_noncentral"] = float("%.3g" % e)
        else:
            case["a_ecef_satkit"] = None
            case["satkit_rel_diff_noncentral"] = None

    # satkit at degree 70 (its maximum) vs mpmath, a few points, not stored
    worst70 = 0.0
    for pos in ([6.5e6, 0.0, 0.0], [3.1e6, -4.2e6, 3.9e6], [0.0, 0.0, -6.6e6], [1.0, -2.0, 6.6e6]):
        central, nonc = mp_accel(field, pos, 70, 70)
        s = sk(pos, 70, 70)
        worst70 = max(worst70, relnorm([float(mpf(s[i]) - central[i]) for i in range(3)], [float(v) for v in nonc]))

    coef_rel, coef_abs = recover_satkit_coefficients(field, 20)
    assert coef_rel[0] < 1e-7 and coef_abs[0] < 1e-15, (coef_rel, coef_abs)

    agreement = {
        "satkit_vs_mpmath_noncentral_max_rel": {k: float("%.3g" % v) for k, v in sorted(worst_nc.items())},
        "satkit_vs_mpmath_full_max_rel": {k: float("%.3g" % v) for k, v in sorted(worst_full.items())},
        "satkit_vs_mpmath_full_max_in_units_of_eps_abs_a": float("%.3g" % worst_eps),
        "satkit_vs_mpmath_noncentral_max_rel_70x70_4_points": float("%.3g" % worst70),
        "satkit_coefficients_recovered_deg2_20_max_abs_diff": float("%.3g" % coef_abs[0]),
        "satkit_coefficients_recovered_deg2_20_max_abs_diff_at": list(coef_abs[1]),
        "satkit_coefficients_recovered_deg2_20_max_rel_diff_coef_ge_1e-9": float("%.3g" % coef_rel[0]),
        "satkit_coefficients_recovered_deg2_20_max_rel_diff_at": list(coef_rel[1]),
        "satkit_coefficients_recovery_note": (
            "each (n, m) term of satkit's field isolated as A(n,m) - A(n-1,m) - A(n,m-1) + A(n-1,m-1) "
            "(A = satkit.gravity truncated to degree/order) at 4 points, C/S fitted by least squares to "
            "mpmath basis accelerations; the resolution is set by satkit's double rounding of |a| ~ 10 m/s^2, "
            "so differences at this level mean 'equal to the resolution', not a coefficient difference"),
    }
    versions = {
        "python": platform.python_version(),
        "mpmath": mpmath.__version__,
        "satkit": satkit.__version__,
        "satkit_githash": satkit.utils.githash(),
        "numpy": np.__version__,
    }
    out = {
        "source": "mpmath %s (50 digits, own Cartesian spherical-harmonic gradient) primary; "
                  "satkit %s (gravity(), compiled-in EGM96, Cunningham recursion) cross-check, degree <= 70; "
                  "python %s, numpy %s" % (versions["mpmath"], versions["satkit"], versions["python"], versions["numpy"]),
        "generator": GENERATOR,
        "packages": versions,
        "gm": float(header["earth_gravity_constant"]),
        "radius": float(header["radius"]),
        "gfc_file": "EGM96_deg120.gfc (ICGEM, tide_free, shared/data)",
        "gfc_sha256": sha,
        "description": (
            "Acceleration of the EGM96 field (full C/S, degree/order as in each case, central term included) "
            "at ITRF/ECEF positions r_ecef (m), m/s^2. a_ecef = a_central + a_noncentral, evaluated in mpmath "
            "at >= 50 digits from the gfc decimals and rounded once to double; a_central = -GM r/|r|^3; "
            "a_noncentral rounded once from mpmath (not a double subtraction). a_ecef_satkit is satkit.gravity(pos, "
            "model=egm96, degree, order) (null for degree 120: satkit stops at 70). 'order' truncates m <= order for "
            "every n <= degree. Classes: random (log-uniform radius 6500-45000 km, uniform direction), pole (x = y = 0), "
            "near_pole (colatitude 1e-6 .. 1e-12 rad), equator (z = 0). satkit_rel_diff_noncentral = "
            "max_i |a_nc_satkit_i - a_nc_i| / |a_nc| with a_nc_satkit = a_ecef_satkit - a_central (exact)."),
        "agreement": agreement,
        "cases": cases,
    }
    os.makedirs(os.path.dirname(OUT_PATH), exist_ok=True)
    with open(OUT_PATH, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    print("wrote %s: %d cases" % (OUT_PATH, len(cases)))
    print(json.dumps(agreement, indent=1))


if __name__ == "__main__":
    main()
