#!/usr/bin/env python3
"""Reference IGRF-14 main-field values (JSON fixture) for the ffsim crate (crates/ffsim).

Independent implementations used
--------------------------------
* ppigrf 2.1.0 (pure Python IGRF by K. M. Laundal, MIT; pandas/numpy), the PRIMARY oracle:
  `ppigrf.igrf_gc(r_km, theta_deg, phi_deg, date, coeff_fn=...)` -> (Br, Btheta, Bphi) in nT,
  geocentric spherical components (radial up, theta = south, phi = east).
  ppigrf 2.1.0 already ships IGRF14.shc as its default coefficient file, byte-identical to the
  project's /work/shared/data/IGRF14.shc (sha256 checked below). The script nevertheless passes
  the project's file explicitly through ppigrf's own `coeff_fn` argument, so nothing in ppigrf is
  patched and the oracle is guaranteed to use those IGRF-14 coefficients.
* pyIGRF14 1.0.4 (zzyztyy; a Python port of the IAGA Fortran `igrf13syn`/`igrf14syn` recursion, with
  its own copy of igrf14coeffs.txt: main-field models + the 2025-2030 secular variation), the
  SECONDARY reference: `pyIGRF14.calculate.igrf12syn(decimal_year, 2, r_km, 90 - theta_deg, phi_deg)`
  (itype = 2: geocentric) -> X north = -Btheta, Y east = Bphi, Z down = -Br.
* This script's own numpy code (Schmidt semi-normalised P_n^m by the standard recursion, its own
  .shc reader), a third check, also used to show the effect of the decimal-year convention.
* Python 3.11 `random` (fixed seed) for the sampling.

How ppigrf turns a date into model coefficients (what "decimal_year" means)
----------------------------------------------------------------------------
ppigrf never forms a decimal year. It converts the .shc model epochs (1900.0, 1905.0, ... 2030.0)
to datetimes at YYYY-01-01T00:00:00 and interpolates every Gauss coefficient linearly in TIME
(pandas `interpolate(method="time")`, i.e. in elapsed nanoseconds, UTC without leap seconds)
between the two bracketing model epochs.  IGRF14.shc's 2030.0 column is 2025.0 + 5 * SV (checked:
identical to 1e-13 nT), so 2025-2030 is the standard linear secular-variation extrapolation.
The exactly equivalent decimal year recorded per case is

    decimal_year = E_k + 5 * (t - T_k) / (T_{k+1} - T_k)

with E_k the model epoch year (multiple of 5) with T_k = E_k-01-01T00:00:00 <= t < T_{k+1}
(t = 2030-01-01 uses the 2025-2030 interval), all differences in SI seconds of a leap-second-free
UTC scale (POSIX time). Then g(t) = g_k + (g_{k+1} - g_k) * (decimal_year - E_k) / 5.
This is NOT the usual calendar decimal year  year + (t - Jan 1) / (length of that year); the two
differ by up to ~1e-3 yr inside an interval (different days per year within the 5-year span),
which changes B by up to about 0.1 nT. The calendar value is recorded too as
"decimal_year_calendar"; evaluate the model at "decimal_year" to match the fixture exactly.

Output (path relative to the repository root)
---------------------------------------------
    crates/ffsim/tests/data/igrf14.json

JSON: {"source", "generator", "packages", "shc_sha256", "cases": [{"epoch_utc",
"decimal_year", "decimal_year_calendar", "r" (m), "colatitude" (rad), "longitude" (rad),
"b_r", "b_theta", "b_phi" (tesla; up, south, east)}]}

How to run
----------
    pip install ppigrf==2.1.0 pyigrf14==1.0.4 numpy pandas
    python3 tools/reference/gen_igrf.py        # from the repository root
IGRF14_SHC=/path/to/IGRF14.shc overrides the coefficient file (default /work/shared/data/IGRF14.shc,
else crates/ffsim/data/IGRF14.shc). Deterministic (fixed seed), ~5 s.
"""
import datetime as dt
import hashlib
import importlib.metadata as md
import json
import math
import os
import platform
import random
import warnings
from fractions import Fraction

import numpy as np

warnings.filterwarnings("ignore")
import ppigrf  # noqa: E402
import pyIGRF14.calculate as pyigrf_calc  # noqa: E402

SEED = 20250514
OUT = "crates/ffsim/tests/data/igrf14.json"
RE_KM = 6371.2
EPOCH0 = dt.datetime(1970, 1, 1)


def shc_path():
    p = os.environ.get("IGRF14_SHC")
    if p:
        return p
    for c in ("/work/shared/data/IGRF14.shc", "crates/ffsim/data/IGRF14.shc"):
        if os.path.exists(c):
            return c
    raise SystemExit("IGRF14.shc not found; set IGRF14_SHC")


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def secs(t):
    """Integer/fractional POSIX seconds (no leap seconds) as an exact Fraction."""
    d = t - EPOCH0
    return Fraction(d.days * 86400 + d.seconds) + Fraction(d.microseconds, 10**6)


def decimal_year_ppigrf(t):
    k = min((t.year // 5) * 5, 2025)
    t0, t1 = dt.datetime(k, 1, 1), dt.datetime(k + 5, 1, 1)
    return float(k + 5 * (secs(t) - secs(t0)) / (secs(t1) - secs(t0)))


def decimal_year_calendar(t):
    y0, y1 = dt.datetime(t.year, 1, 1), dt.datetime(t.year + 1, 1, 1)
    return float(t.year + (secs(t) - secs(y0)) / (secs(y1) - secs(y0)))


def read_shc(path):
    lines = [l for l in open(path) if not l.startswith("#") and l.strip()]
    epochs = [float(x) for x in lines[1].split()]
    coef = {}
    for l in lines[2:]:
        p = l.split()
        coef[(int(p[0]), int(p[1]))] = [float(x) for x in p[2:]]
    return epochs, coef


def own_field(epochs, coef, dy, r_km, theta, phi):
    """Own Schmidt semi-normalised synthesis; theta, phi in rad. Returns nT (Br, Bt, Bp)."""
    k = min(int((dy - epochs[0]) // 5), len(epochs) - 2)
    w = (dy - epochs[k]) / (epochs[k + 1] - epochs[k])
    gh = {key: v[k] + (v[k + 1] - v[k]) * w for key, v in coef.items()}
    nmax = 13
    ct, st = math.cos(theta), math.sin(theta)
    # Schmidt semi-normalised P[n][m] and dP/dtheta by the standard recursion
    P = [[0.0] * (nmax + 2) for _ in range(nmax + 2)]
    dP = [[0.0] * (nmax + 2) for _ in range(nmax + 2)]
    P[0][0] = 1.0
    for n in range(1, nmax + 1):
        # sectoral
        f = math.sqrt(1.0 - 1.0 / (2 * n)) if n > 1 else 1.0
        P[n][n] = f * st * P[n - 1][n - 1]
        dP[n][n] = f * (st * dP[n - 1][n - 1] + ct * P[n - 1][n - 1])
        for m in range(0, n):
            a = (2 * n - 1) / math.sqrt(n * n - m * m)
            b = math.sqrt(((n - 1) ** 2 - m * m) / (n * n - m * m)) if n > 1 else 0.0
            pm2 = P[n - 2][m] if n >= 2 else 0.0
            dpm2 = dP[n - 2][m] if n >= 2 else 0.0
            P[n][m] = a * ct * P[n - 1][m] - b * pm2
            dP[n][m] = a * (ct * dP[n - 1][m] - st * P[n - 1][m]) - b * dpm2
    br = bt = bp = 0.0
    for n in range(1, nmax + 1):
        ar = (RE_KM / r_km) ** (n + 2)
        for m in range(0, n + 1):
            g = gh[(n, m)]
            h = gh[(n, -m)] if m > 0 else 0.0
            cm, sm = math.cos(m * phi), math.sin(m * phi)
            br += ar * (n + 1) * (g * cm + h * sm) * P[n][m]
            bt += -ar * (g * cm + h * sm) * dP[n][m]
            bp += ar * m * (g * sm - h * cm) * P[n][m] / st
    return br, bt, bp


def epochs_list():
    E = dt.datetime
    return [
        # exactly on 5-year model epochs
        E(1900, 1, 1), E(1945, 1, 1), E(1965, 1, 1), E(2000, 1, 1), E(2020, 1, 1), E(2025, 1, 1),
        E(2030, 1, 1),
        # between model epochs
        E(1903, 5, 17, 3, 0, 0), E(1912, 7, 4, 6, 0, 0), E(1927, 11, 30, 22, 15, 0),
        E(1938, 2, 28, 12, 0, 0), E(1957, 10, 4, 19, 28, 34), E(1969, 7, 20, 20, 17, 40),
        E(1976, 2, 29, 0, 0, 0), E(1983, 9, 1, 9, 30, 0), E(1991, 12, 31, 23, 59, 59),
        E(1996, 6, 30, 12, 0, 0), E(2003, 10, 29, 6, 11, 0), E(2008, 8, 8, 8, 8, 8),
        E(2012, 6, 30, 23, 0, 0), E(2017, 9, 6, 12, 2, 0), E(2019, 12, 31, 23, 59, 59),
        E(2022, 1, 15, 4, 14, 45), E(2024, 3, 20, 12, 0, 0), E(2024, 12, 31, 23, 59, 59),
        # 2025-2030: secular-variation extrapolation
        E(2025, 1, 1, 0, 0, 1), E(2025, 6, 15, 0, 0, 0), E(2026, 1, 1, 0, 0, 0),
        E(2026, 7, 2, 12, 0, 0), E(2027, 9, 30, 18, 0, 0), E(2028, 2, 29, 12, 0, 0),
        E(2029, 3, 20, 9, 1, 0), E(2029, 12, 31, 23, 59, 59),
    ]


def main():
    path = shc_path()
    digest = sha256(path)
    bundled = os.path.join(os.path.dirname(ppigrf.__file__), "IGRF14.shc")
    bundled_same = os.path.exists(bundled) and sha256(bundled) == digest
    epochs, coef = read_shc(path)
    assert epochs[0] == 1900.0 and epochs[-1] == 2030.0 and len(epochs) == 27, "not IGRF-14"

    rng = random.Random(SEED)
    dates = epochs_list()
    geoms = []
    # fixed geometries: radius extremes, poles, equator, longitude 0
    fixed = [
        (6371.2e3, 1e-4, 0.0), (6371.2e3, math.pi - 1e-4, 1.0), (6371.2e3, math.pi / 2, 0.0),
        (45000e3, 1e-4, 3.0), (45000e3, math.pi - 1e-4, 5.5), (45000e3, math.pi / 2, 2.0),
        (7000e3, 1e-4, 4.2), (7000e3, math.pi - 1e-4, 0.3), (6771.2e3, math.pi / 2, 6.0),
        (42164e3, math.pi / 2, 1.3), (26560e3, 1e-4, 6.2), (6378.137e3, math.pi - 1e-4, 2.7),
    ]
    geoms.extend(fixed)
    n_cases = 64
    while len(geoms) < n_cases:
        # log-uniform radius, colatitude uniform in cos (plus some plain uniform), lon in [0, 2pi)
        r = 6371.2e3 * math.exp(rng.uniform(0.0, math.log(45000.0 / 6371.2)))
        if rng.random() < 0.5:
            th = math.acos(rng.uniform(-1.0, 1.0))
        else:
            th = rng.uniform(1e-3, math.pi - 1e-3)
        lam = rng.uniform(0.0, 2 * math.pi)
        geoms.append((round(r, 3), th, lam))
    # pair each geometry with an epoch: every epoch used at least once
    order = list(range(len(dates)))
    while len(order) < n_cases:
        order.append(rng.randrange(len(dates)))
    rng.shuffle(order)

    cases = []
    max_py = max_own = max_cal = 0.0
    max_py_rel = max_own_rel = 0.0
    for (r, th, lam), di in zip(geoms, order):
        t = dates[di]
        r_km, th_deg, ph_deg = r / 1000.0, math.degrees(th), math.degrees(lam)
        br, bt, bp = (float(np.asarray(x).ravel()[0]) for x in ppigrf.igrf_gc(r_km, th_deg, ph_deg, t, coeff_fn=path))
        dy = decimal_year_ppigrf(t)
        dyc = decimal_year_calendar(t)
        bmag = math.sqrt(br * br + bt * bt + bp * bp)
        # secondary: pyIGRF14 (geocentric, itype 2)
        x, y, z, _ = pyigrf_calc.igrf12syn(dy, 2, r_km, 90.0 - th_deg, ph_deg)
        d_py = max(abs(br + z), abs(bt + x), abs(bp - y))
        # own code
        o = own_field(epochs, coef, dy, r_km, th, lam)
        d_own = max(abs(br - o[0]), abs(bt - o[1]), abs(bp - o[2]))
        oc = own_field(epochs, coef, dyc, r_km, th, lam)
        d_cal = max(abs(oc[i] - o[i]) for i in range(3))
        max_py, max_own, max_cal = max(max_py, d_py), max(max_own, d_own), max(max_cal, d_cal)
        max_py_rel, max_own_rel = max(max_py_rel, d_py / bmag), max(max_own_rel, d_own / bmag)
        cases.append(
            {
                "epoch_utc": t.strftime("%Y-%m-%dT%H:%M:%S"),
                "decimal_year": dy,
                "decimal_year_calendar": dyc,
                "r": r,
                "colatitude": th,
                "longitude": lam,
                "b_r": br * 1e-9,
                "b_theta": bt * 1e-9,
                "b_phi": bp * 1e-9,
            }
        )

    pk = {n: md.version(n) for n in ("ppigrf", "pyIGRF14", "numpy", "pandas")}
    pk["python"] = platform.python_version()
    source = (
        f"IGRF-14 ({os.path.basename(path)}, sha256 {digest}; identical to the file bundled with ppigrf: "
        f"{bundled_same}). Oracle: ppigrf {pk['ppigrf']} igrf_gc(r_km, theta_deg, phi_deg, datetime, "
        "coeff_fn=<that file>) (pandas " + pk["pandas"] + ", numpy " + pk["numpy"] + "), nT converted to "
        "tesla (x 1e-9); b_r up, b_theta south, b_phi east, geocentric spherical, reference radius 6371.2 km, "
        "degree 13. theta_deg = degrees(colatitude), phi_deg = degrees(longitude), r_km = r / 1000. "
        "Date handling: ppigrf interpolates each Gauss coefficient linearly in elapsed time (pandas "
        "interpolate(method='time'), UTC without leap seconds) between the bracketing model epochs, taken "
        "as YYYY-01-01T00:00:00 of the 5-year epoch years; IGRF14.shc's 2030.0 column is 2025.0 + 5*SV so "
        "2025-2030 is the linear SV extrapolation. Equivalent decimal year (recorded as decimal_year): "
        "E_k + 5*(t - T_k)/(T_{k+1} - T_k), T_k = E_k-01-01T00:00:00 <= t < T_{k+1} (2030-01-01 uses "
        "2025-2030), seconds of POSIX time; coefficients g_k + (g_{k+1} - g_k)*(decimal_year - E_k)/5. "
        "decimal_year_calendar = year + (t - Jan 1)/(length of that year) is given for reference only: "
        f"evaluating at it instead moves B by up to {max_cal:.3g} nT over these cases. "
        f"Cross-checks (max over all {len(cases)} cases, any component): pyIGRF14 {pk['pyIGRF14']} "
        f"igrf12syn(decimal_year, itype=2) vs ppigrf {max_py:.3g} nT ({max_py_rel:.2g} of |B|); "
        f"own numpy Schmidt code vs ppigrf {max_own:.3g} nT ({max_own_rel:.2g} of |B|)."
    )
    out = {
        "source": source,
        "generator": "tools/reference/gen_igrf.py",
        "packages": pk,
        "shc_sha256": digest,
        "cases": cases,
    }
    with open(OUT, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(source)
    print(f"{len(cases)} cases -> {OUT}")


if __name__ == "__main__":
    main()
