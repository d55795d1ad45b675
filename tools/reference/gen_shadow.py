#!/usr/bin/env python3
"""Reference shadow functions (JSON fixture) for `env::shadow` (crates/ffsim).

Independent implementation used
-------------------------------
* Montenbruck & Gill, *Satellite Orbits* (2000), §3.4.2, eqs. (3.85)–(3.87):
  the conical shadow function of two discs (the Sun's and the Earth's
  apparent discs seen from the spacecraft), written here from the book in
  mpmath 1.3 at 50 digits (its areas from the chord geometry, not from the
  Rust code), and the cylindrical model (umbra where r·ŝ < 0 and the
  distance from the Earth–Sun line is below the Earth's radius).
* Python 3.11.7 `random` (seed 2028) for the geometries: spacecraft on
  circles of 6 600–45 000 km around the Earth, placed near the shadow's
  boundaries (penumbra entries, umbra, annular cases with a small "Earth"),
  the Sun at 1 AU in random directions.

Output (path relative to the repository root)
---------------------------------------------
    crates/ffsim/tests/data/shadow.json

Run: python3 tools/reference/gen_shadow.py   (pip install mpmath)
"""
import json
import random

import mpmath as mp

mp.mp.dps = 50
AU = 149597870700.0
R_SUN = 696000e3
R_EARTH = 6378136.3


def conical(r, s, re, rs):
    r = [mp.mpf(x) for x in r]
    s = [mp.mpf(x) for x in s]
    d = [s[i] - r[i] for i in range(3)]
    nr = mp.sqrt(sum(x * x for x in r))
    nd = mp.sqrt(sum(x * x for x in d))
    a = mp.asin(mp.mpf(rs) / nd)
    b = mp.asin(mp.mpf(re) / nr)
    c = mp.acos(-sum(r[i] * d[i] for i in range(3)) / (nr * nd))
    if c >= a + b:
        return mp.mpf(1)
    if c < b - a:
        return mp.mpf(0)
    if c < a - b:
        return 1 - b * b / (a * a)
    x = (c * c + a * a - b * b) / (2 * c)
    y = mp.sqrt(a * a - x * x)
    area = a * a * mp.acos(x / a) + b * b * mp.acos((c - x) / b) - c * y
    return 1 - area / (mp.pi * a * a)


def cylindrical(r, s, re):
    ns = mp.sqrt(sum(mp.mpf(x) ** 2 for x in s))
    u = [mp.mpf(x) / ns for x in s]
    along = sum(mp.mpf(r[i]) * u[i] for i in range(3))
    perp = [mp.mpf(r[i]) - along * u[i] for i in range(3)]
    return mp.mpf(0) if along < 0 and mp.sqrt(sum(x * x for x in perp)) < re else mp.mpf(1)


def unit(rng):
    while True:
        v = [rng.uniform(-1, 1) for _ in range(3)]
        n = sum(x * x for x in v) ** 0.5
        if 0.1 < n <= 1:
            return [x / n for x in v]


def main():
    rng = random.Random(2028)
    cases = []
    for k in range(400):
        su = unit(rng)
        s = [AU * x for x in su]
        radius = rng.uniform(6.6e6, 4.5e7)
        # Behind the Earth, at an offset from the Earth-Sun line near the
        # shadow's edge (umbra, penumbra, sunlit), or anywhere.
        perp = unit(rng)
        dot = sum(perp[i] * su[i] for i in range(3))
        perp = [perp[i] - dot * su[i] for i in range(3)]
        n = sum(x * x for x in perp) ** 0.5
        perp = [x / n for x in perp]
        re = R_EARTH if k % 10 else R_EARTH * 0.01  # a small "Earth": annular cases
        if k % 4 == 3:
            dirn = unit(rng)
            r = [radius * x for x in dirn]
        else:
            offset = re * rng.uniform(0.9, 1.1) if k % 4 else re * rng.uniform(0.0, 1.3)
            if re < R_EARTH:
                offset = rng.uniform(0.0, 3.0) * radius * R_SUN / AU
            along = -(max(radius * radius - offset * offset, 0.0) ** 0.5)
            r = [along * su[i] + offset * perp[i] for i in range(3)]
        cases.append(
            {
                "r_gcrf": r,
                "sun_gcrf": s,
                "earth_radius": re,
                "sun_radius": R_SUN,
                "conical": float(conical(r, s, re, R_SUN)),
                "cylindrical": float(cylindrical(r, s, re)),
            }
        )
    out = {
        "source": f"Montenbruck & Gill (2000) eqs. 3.85-3.87 in mpmath {mp.__version__} at 50 digits; cylindrical model",
        "generator": "tools/reference/gen_shadow.py",
        "cases": cases,
    }
    with open("crates/ffsim/tests/data/shadow.json", "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
