#!/usr/bin/env python3
"""Reference geocentric Moon positions (JSON fixture) for `astro::moon` (crates/ffsim).

Independent implementation used
-------------------------------
* JPL DE421 (the `de421` 2008 package) read by jplephem 2.24
  (`jplephem.ephem.Ephemeris`): the geocentric Moon in the ICRF, km, at TDB
  Julian dates (DE421's own "moon" segment is geocentric). Geometric
  positions (no light time); TT − TDB (< 2 ms, < 2 m of lunar motion) is
  ignored.
* Python 3.11.7 `random` (seed 2027) for the epochs, 2000–2049.

Output (path relative to the repository root)
---------------------------------------------
    crates/ffsim/tests/data/moon_positions.json

Run: python3 tools/reference/gen_moon.py   (pip install jplephem de421)
"""
import json
import random

import de421
import jplephem
from jplephem.ephem import Ephemeris

J2000 = 2451545.0


def main():
    eph = Ephemeris(de421)
    rng = random.Random(2027)
    cases = []
    for _ in range(80):
        jd = J2000 + rng.uniform(0.0, 49.9 * 365.25)
        moon = eph.position("moon", jd)
        cases.append(
            {
                "tt_seconds_past_j2000": (jd - J2000) * 86400.0,
                "position_km": [float(moon[i].item()) for i in range(3)],
            }
        )
    out = {
        "source": f"JPL DE421 via jplephem {jplephem.__version__} (de421 package), geometric geocentric Moon, ICRF",
        "generator": "tools/reference/gen_moon.py",
        "cases": cases,
    }
    with open("crates/ffsim/tests/data/moon_positions.json", "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
