#!/usr/bin/env python3
"""Reference atmospheric densities (JSON fixture) for the ffsim crate (crates/ffsim).

Three sections, three models.

(a) "nrlmsise00": NRLMSISE-00 total mass density for drag
---------------------------------------------------------
* PRIMARY oracle: nrlmsise00 0.1.2 (pynrlmsise00 by S. Bender, GPL-2), the C reference code of
  NRLMSISE-00 by Dominik Brodowski wrapped for Python. Called directly as
  `nrlmsise00._nrlmsise00.gtd7d(year, doy, sec, alt_km, glat_deg, glon_deg, lst_h, f107a, f107, ap)`
  with the wrapper's default flags: switches 1..23 = 1 (switch 9 = 1: daily Ap only), switch 0 = 0
  (CGS output). rho = d[5] of gtd7d (the "effective total mass density for drag", INCLUDING
  anomalous oxygen) in g/cm^3, x 1000 -> kg/m^3.
* SECONDARY: pymsis 0.13.0 `pymsis.calculate(..., version=0)` (the NRLMSISE-00 Fortran, which pymsis
  builds in single precision and returns as float32), same inputs, aps = [ap] * 7.
* Inputs: doy = day of year (1..366) and sec = seconds of the UTC day of epoch_utc (whole seconds:
  pymsis truncates to seconds); lst_h = sec/3600 + glon_deg/15 (the model's definition, NOT
  wrapped to [0, 24)); glon_deg = degrees(longitude) with longitude in [0, 2 pi); glat_deg =
  degrees(latitude), geodetic; alt_km = altitude / 1000, geodetic height on WGS84.
  NOTE: the model is not exactly periodic in longitude or local time. NRLMSISE-00 (C and Fortran)
  uses truncated constants dgtr = 1.74533e-2 and hr = 0.2618 (not pi/180 and 2 pi/24), so the
  same place given as lon - 360 deg (with lst - 24 h) changes rho by up to the figure recorded in
  "source". To match this fixture, pass glon_deg and lst_h exactly as recorded.

(b) "harris_priester": Modified Harris-Priester (Montenbruck & Gill 2000, sec. 3.5.2)
-------------------------------------------------------------------------------------
* PRIMARY oracle: Orekit 13.1.9 (Java, through orekit-jpype 13.1.9.0 / JPype on OpenJDK 17),
  `HarrisPriester(sun, earth, n).getDensity(Vector3D sunInEarth, Vector3D posInEarth)` with its
  built-in table (M&G Table 3.8, mean solar activity, 100-1000 km, kg/m^3: copied into the
  section as "table") and earth = OneAxisEllipsoid(a = 6378137 m, f = 1/298.257223563). No Orekit
  data bundle is needed (none is available offline): that getDensity overload takes both vectors
  already in the Earth body frame and never transforms, so the ellipsoid's frame is GCRF as a
  stand-in for ITRF (creating ITRF would need EOP data); the Sun provider is a stub that is never
  called. Lag angle 30 deg (the bulge apex is the Sun direction rotated +30 deg about the body z
  axis), cos^n(psi/2) computed as c2 * c^(n-2) with c = sqrt((1 + cos psi)/2).
* HEIGHT: Orekit's HarrisPriester does NOT use the geodetic altitude. Its private getHeight is
  h = |r| - a sqrt((1 - e^2) / (1 - e^2 cos^2(phi_gc))), with sin(phi_gc) = z/|r| (the distance
  above the ellipsoid surface point on the same geocentric radius). Each case records it as
  "height_orekit" and also the true geodetic height "height_geodetic" (Orekit
  OneAxisEllipsoid.transform); they differ by up to a few metres here, which changes rho by up
  to the figure given in "source".
* SECONDARY: this script's own Python implementation of M&G eq. (3.100)-(3.103) on Orekit's table,
  with Orekit's height; agreement recorded in "source".

(c) "exponential": Vallado, Fundamentals of Astrodynamics and Applications, 4th ed. (2013), Table 8-4
-----------------------------------------------------------------------------------------------------
* Table typed here (28 rows: base altitude h0 km, nominal density rho0 kg/m^3, scale height H km)
  and cross-checked digit for digit against two independent transcriptions: pyatmos 1.2.7
  `pyatmos.standardatmos.expo` (cites Vallado 4th ed.; imported and compared at run time when
  installed) and JuliaSpace SatelliteToolboxAtmosphericModels.jl src/exponential/constants.jl
  (cites Vallado 4th ed.; compared by hand); NASA GMAT's ExponentialAtmosphere.cpp has the same
  values and notes that the 350 km density 9.518e-12 "was corrected from Vallado's value of
  9.158e-12" (a transposition in some printings). 9.518e-12 is the one consistent with the
  neighbouring scale heights (the script checks H_i ~ (h_{i+1} - h_i)/ln(rho_i/rho_{i+1})).
* rho = rho0 exp(-(h - h0)/H) with the band h0 <= h < h_next (the last band for h >= 1000 km).
  At a band edge the upper band applies (rho = rho0 of that band); each case records its band's
  h0 as "band_h0_km".

Output (path relative to the repository root)
---------------------------------------------
    crates/ffsim/tests/data/atmosphere.json

How to run
----------
    pip install nrlmsise00==0.1.2 pymsis==0.13.0 orekit-jpype==13.1.9.0 numpy   # Java runtime needed
    pip install pyatmos==1.2.7      # optional: cross-check of the exponential table
    python3 tools/reference/gen_atmosphere.py        # from the repository root
Deterministic (fixed seed), a few seconds.
"""
import datetime as dt
import importlib.metadata as md
import json
import math
import platform
import random

import numpy as np
from nrlmsise00 import _nrlmsise00 as msis_c
import pymsis

SEED = 20260311
OUT = "crates/ffsim/tests/data/atmosphere.json"
AU = 149597870700.0
WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563

# Vallado (2013) Table 8-4: h0 [km], rho0 [kg/m^3], H [km]
VALLADO_8_4 = [
    (0, 1.225, 7.249), (25, 3.899e-2, 6.349), (30, 1.774e-2, 6.682), (40, 3.972e-3, 7.554),
    (50, 1.057e-3, 8.382), (60, 3.206e-4, 7.714), (70, 8.770e-5, 6.549), (80, 1.905e-5, 5.799),
    (90, 3.396e-6, 5.382), (100, 5.297e-7, 5.877), (110, 9.661e-8, 7.263), (120, 2.438e-8, 9.473),
    (130, 8.484e-9, 12.636), (140, 3.845e-9, 16.149), (150, 2.070e-9, 22.523),
    (180, 5.464e-10, 29.740), (200, 2.789e-10, 37.105), (250, 7.248e-11, 45.546),
    (300, 2.418e-11, 53.628), (350, 9.518e-12, 53.298), (400, 3.725e-12, 58.515),
    (450, 1.585e-12, 60.828), (500, 6.967e-13, 63.822), (600, 1.454e-13, 71.835),
    (700, 3.614e-14, 88.667), (800, 1.170e-14, 124.64), (900, 5.245e-15, 181.05),
    (1000, 3.019e-15, 268.00),
]


def versions(*names):
    out = {}
    for n in names:
        try:
            out[n] = md.version(n)
        except md.PackageNotFoundError:
            out[n] = None
    out["python"] = platform.python_version()
    return out


# ----------------------------------------------------------------------------------------------
# (a) NRLMSISE-00
# ----------------------------------------------------------------------------------------------
def msis_rho(doy, sec, alt_km, lat_deg, lon_deg, lst, f107a, f107, ap):
    d, _t = msis_c.gtd7d(2000, doy, sec, alt_km, lat_deg, lon_deg, lst, f107a, f107, ap)
    return d[5] * 1000.0


def nrlmsise_section(rng):
    fixed_t = [
        dt.datetime(2000, 1, 1, 0, 0, 0), dt.datetime(2003, 10, 29, 6, 0, 0),
        dt.datetime(2008, 12, 31, 23, 59, 59), dt.datetime(2024, 12, 31, 12, 0, 0),
        dt.datetime(2015, 3, 20, 22, 45, 0), dt.datetime(2021, 6, 21, 11, 59, 30),
    ]
    cases_in = []
    n = 60
    t0 = dt.datetime(1998, 1, 1)
    span = int((dt.datetime(2027, 1, 1) - t0).total_seconds())
    for k in range(n):
        t = fixed_t[k] if k < len(fixed_t) else t0 + dt.timedelta(seconds=rng.randrange(span))
        # altitude: ends of the range, then uniform 100-1000 km (m, to the mm)
        if k == 0:
            alt = 100e3
        elif k == 1:
            alt = 1000e3
        else:
            alt = round(rng.uniform(100e3, 1000e3), 3)
        if k in (2, 3):
            lat = (math.pi / 2) * (1 if k == 2 else -1)
        elif k == 4:
            lat = 0.0
        else:
            lat = math.asin(rng.uniform(-1.0, 1.0))
        lon = 0.0 if k == 5 else rng.uniform(0.0, 2 * math.pi)
        f107 = round(rng.uniform(70.0, 250.0), 1)
        f107a = round(min(250.0, max(70.0, f107 + rng.uniform(-40.0, 40.0))), 1)
        ap = [0.0, 100.0][k % 2] if k < 4 else float(rng.choice([0, 2, 3, 4, 5, 7, 9, 12, 15, 18, 22, 27, 32, 39, 48, 56, 67, 80, 94, 100]))
        cases_in.append((t, lat, lon, alt, f107, f107a, ap))

    cases = []
    max_rel = 0.0
    max_rel_wrap = 0.0
    max_rel_noanom = 0.0
    for t, lat, lon, alt, f107, f107a, ap in cases_in:
        doy = t.timetuple().tm_yday
        sec = float(t.hour * 3600 + t.minute * 60 + t.second)
        lat_deg, lon_deg = math.degrees(lat), math.degrees(lon)
        lst = sec / 3600.0 + lon_deg / 15.0
        rho = msis_rho(doy, sec, alt / 1000.0, lat_deg, lon_deg, lst, f107a, f107, ap)
        # pymsis, NRLMSISE-00 (version 0)
        out = pymsis.calculate(
            np.array([np.datetime64(t)]), np.array([lon_deg]), np.array([lat_deg]),
            np.array([alt / 1000.0]), np.array([f107]), np.array([f107a]), np.array([[ap] * 7]),
            version=0,
        )
        rho_py = float(out[0, 0])
        max_rel = max(max_rel, abs(rho_py / rho - 1.0))
        # same place with lon - 360 deg and lst - 24 h: non-periodicity of the truncated constants
        rho_w = msis_rho(doy, sec, alt / 1000.0, lat_deg, lon_deg - 360.0, lst - 24.0, f107a, f107, ap)
        max_rel_wrap = max(max_rel_wrap, abs(rho_w / rho - 1.0))
        d7, _ = msis_c.gtd7(2000, doy, sec, alt / 1000.0, lat_deg, lon_deg, lst, f107a, f107, ap)
        max_rel_noanom = max(max_rel_noanom, abs(rho / (d7[5] * 1000.0) - 1.0))
        cases.append(
            {
                "epoch_utc": t.strftime("%Y-%m-%dT%H:%M:%S"),
                "latitude": lat,
                "longitude": lon,
                "altitude": alt,
                "f107": f107,
                "f107a": f107a,
                "ap": ap,
                "rho": rho,
                "doy": doy,
                "sec": sec,
                "lst_h": lst,
            }
        )
    v = versions("nrlmsise00", "pymsis")
    source = (
        f"NRLMSISE-00, C reference code (D. Brodowski) via nrlmsise00 {v['nrlmsise00']}: "
        "gtd7d(year, doy, sec, alt_km, glat_deg, glon_deg, lst_h, f107a, f107, ap), default flags (switches "
        "1-23 = 1, daily Ap; switch 0 = 0, CGS), rho = d[5] (total mass density INCLUDING anomalous oxygen) "
        "g/cm^3 x 1000 -> kg/m^3. alt_km = altitude/1000 (geodetic, WGS84), glat_deg = degrees(latitude) "
        "(geodetic), glon_deg = degrees(longitude), longitude in [0, 2 pi); doy = day of year of epoch_utc, "
        "sec = seconds of the UTC day, lst_h = sec/3600 + glon_deg/15 (not wrapped). f107 = previous-day "
        "F10.7, f107a = 81-day mean, ap = daily Ap. "
        f"Cross-check pymsis {v['pymsis']} calculate(version=0) (Fortran NRLMSISE-00, single precision, "
        f"float32 output): max |rel. diff| {max_rel:.2g} over {len(cases)} cases. "
        "The model is not periodic in longitude/local time at the round-off level: it uses dgtr = 1.74533e-2 "
        "and hr = 0.2618; giving the same place as glon_deg - 360 and lst_h - 24 changes rho by up to "
        f"{max_rel_wrap:.2g} (relative) over these cases, so pass glon_deg and lst_h as recorded. "
        f"Anomalous oxygen (gtd7d vs gtd7) changes rho by up to {max_rel_noanom:.2g} (relative) here."
    )
    print(source)
    return {"source": source, "cases": cases}


# ----------------------------------------------------------------------------------------------
# (b) Harris-Priester (Orekit)
# ----------------------------------------------------------------------------------------------
def orekit_setup():
    import orekit_jpype

    orekit_jpype.initVM()
    import jpype
    from jpype import JImplements, JOverride

    @JImplements("org.orekit.utils.ExtendedPositionProvider")
    class UnusedSun:
        @JOverride
        def getPosition(self, date, frame):  # never called by getDensity(Vector3D, Vector3D)
            raise RuntimeError("Sun provider must not be used")

    import zipfile, os

    jar_dir = os.path.join(os.path.dirname(orekit_jpype.__file__), "jars")
    jar = [j for j in os.listdir(jar_dir) if j.startswith("orekit-")][0]
    with zipfile.ZipFile(os.path.join(jar_dir, jar)) as z:
        props = z.read("META-INF/maven/org.orekit/orekit/pom.properties").decode()
    orekit_version = [l.split("=", 1)[1] for l in props.splitlines() if l.startswith("version=")][0]
    java_version = str(jpype.JClass("java.lang.System").getProperty("java.version"))
    return UnusedSun(), orekit_version, java_version


def orekit_height(r, a, f):
    e2 = f * (2.0 - f)
    rn = math.sqrt(r[0] ** 2 + r[1] ** 2 + r[2] ** 2)
    sl = r[2] / rn
    cl2 = 1.0 - sl * sl
    return rn - a * math.sqrt((1.0 - e2) / (1.0 - e2 * cl2))


def hp_own(tab, sun, r, n, h):
    """M&G (3.100)-(3.103) on the given table; height h supplied."""
    lag = math.radians(30.0)
    sn = math.sqrt(sum(x * x for x in sun))
    s = [x / sn for x in sun]
    b = [s[0] * math.cos(lag) - s[1] * math.sin(lag), s[0] * math.sin(lag) + s[1] * math.cos(lag), s[2]]
    bn = math.sqrt(sum(x * x for x in b))
    rn = math.sqrt(sum(x * x for x in r))
    cospsi = sum(b[i] * r[i] for i in range(3)) / (bn * rn)
    c2 = (1.0 + cospsi) / 2.0
    cosn = c2 ** (n / 2.0) if c2 > 0 else 0.0
    i = 0
    while i < len(tab) - 2 and h > tab[i + 1][0]:
        i += 1
    hm = (tab[i][0] - tab[i + 1][0]) / math.log(tab[i + 1][1] / tab[i][1])
    hM = (tab[i][0] - tab[i + 1][0]) / math.log(tab[i + 1][2] / tab[i][2])
    rmin = tab[i][1] * math.exp((tab[i][0] - h) / hm)
    rmax = tab[i][2] * math.exp((tab[i][0] - h) / hM)
    return rmin + (rmax - rmin) * cosn


def unit(rng):
    while True:
        v = [rng.uniform(-1, 1) for _ in range(3)]
        nn = math.sqrt(sum(x * x for x in v))
        if 0.1 < nn <= 1:
            return [x / nn for x in v]


def hp_section(rng):
    sun_stub, orekit_version, java_version = orekit_setup()
    from org.hipparchus.geometry.euclidean.threed import Vector3D
    from org.orekit.bodies import OneAxisEllipsoid
    from org.orekit.frames import FramesFactory
    from org.orekit.models.earth.atmosphere import HarrisPriester
    from org.orekit.time import AbsoluteDate

    frame = FramesFactory.getGCRF()
    earth = OneAxisEllipsoid(WGS84_A, WGS84_F, frame)
    models = {n: HarrisPriester(sun_stub, earth, float(n)) for n in (2, 4, 6)}
    tab = [list(map(float, row)) for row in models[4].getTabDensity()]
    date = AbsoluteDate.J2000_EPOCH
    e2 = WGS84_F * (2.0 - WGS84_F)
    lag = math.radians(30.0)

    heights = [100.5e3, 999.5e3, 120e3, 500e3, 800e3, 110e3, 1000e3 - 1.0, 100e3 + 1.0]
    cases = []
    max_own = 0.0
    max_geod = 0.0
    max_dh = 0.0
    for k in range(30):
        n = (2, 4, 6)[k % 3]
        s = [AU * x for x in unit(rng)]
        u = unit(rng)
        if k in (0, 1):
            # satellite at the bulge apex direction (k = 0) or exactly opposite (k = 1, cos psi = -1)
            sn = [x / AU for x in s]
            b = [sn[0] * math.cos(lag) - sn[1] * math.sin(lag), sn[0] * math.sin(lag) + sn[1] * math.cos(lag), sn[2]]
            bn = math.sqrt(sum(x * x for x in b))
            u = [(x / bn) * (1 if k == 0 else -1) for x in b]
        if k == 2:
            u = [0.0, 0.0, 1.0]  # north pole
        if k == 3:
            u = [math.cos(1.0), math.sin(1.0), 0.0]  # equator
        h = heights[k] if k < len(heights) else round(rng.uniform(100.5e3, 999.5e3), 3)
        # place r so that Orekit's height equals h (up to round-off)
        cl2 = 1.0 - u[2] * u[2]
        rmag = h + WGS84_A * math.sqrt((1.0 - e2) / (1.0 - e2 * cl2))
        r = [rmag * x for x in u]
        rho = float(models[n].getDensity(Vector3D(*s), Vector3D(*r)))
        h_ok = orekit_height(r, WGS84_A, WGS84_F)
        gp = earth.transform(Vector3D(*r), frame, date)
        h_geod = float(gp.getAltitude())
        own = hp_own(tab, s, r, n, h_ok)
        own_geod = hp_own(tab, s, r, n, h_geod)
        max_own = max(max_own, abs(own / rho - 1.0))
        max_geod = max(max_geod, abs(own_geod / rho - 1.0))
        max_dh = max(max_dh, abs(h_geod - h_ok))
        cases.append(
            {
                "r_ecef": r,
                "sun_ecef": s,
                "cosine_exponent": n,
                "rho": rho,
                "height_orekit": h_ok,
                "height_geodetic": h_geod,
            }
        )
    v = versions("orekit-jpype", "JPype1")
    source = (
        f"Orekit {orekit_version} (orekit-jpype {v['orekit-jpype']}, JPype1 {v['JPype1']}, Java {java_version}) "
        "HarrisPriester(sun, earth, n).getDensity(Vector3D sun_ecef, Vector3D r_ecef), built-in M&G Table 3.8 "
        "(mean solar activity; copied here as table: [h m, rho_min, rho_max kg/m^3]), earth = OneAxisEllipsoid("
        "a, f) with GCRF as a stand-in body frame (never used: both vectors are body-frame; ITRF would need EOP "
        "data, which Orekit cannot load offline here; no Orekit data bundle was used), Sun provider an unused "
        "stub. Lag 30 deg: bulge apex = Sun direction rotated +30 deg about body z. rho = rho_min + (rho_max - "
        "rho_min) cos^n(psi/2), rho_min/max interpolated exponentially between table rows "
        "(rho_i (rho_{i+1}/rho_i)^((h_i - h)/(h_i - h_{i+1}))). HEIGHT is Orekit's approximate height, "
        "not the geodetic altitude: h = |r| - a sqrt((1 - e^2)/(1 - e^2 cos^2 phi_gc)), sin phi_gc = z/|r| "
        "(recorded as height_orekit; height_geodetic is OneAxisEllipsoid.transform's altitude). "
        f"Own Python M&G implementation with Orekit's height: max |rel. diff| {max_own:.2g}; with the geodetic "
        f"height instead: {max_geod:.2g} (|h_geodetic - h_orekit| up to {max_dh:.3g} m)."
    )
    print(source)
    return {
        "source": source,
        "ellipsoid": {"a": WGS84_A, "f": WGS84_F},
        "table": tab,
        "cases": cases,
    }


# ----------------------------------------------------------------------------------------------
# (c) Vallado exponential
# ----------------------------------------------------------------------------------------------
def exp_rho(h_km):
    i = 0
    for k, row in enumerate(VALLADO_8_4):
        if h_km >= row[0]:
            i = k
    h0, rho0, H = VALLADO_8_4[i]
    return rho0 * math.exp(-(h_km - h0) / H), h0


def exponential_section(rng):
    # internal consistency of the table: H_i vs the band's end-point densities
    worst = 0.0
    for i in range(len(VALLADO_8_4) - 1):
        h0, r0, H = VALLADO_8_4[i]
        h1, r1, _ = VALLADO_8_4[i + 1]
        worst = max(worst, abs((h1 - h0) / math.log(r0 / r1) / H - 1.0))
    # pyatmos is NOT imported: its package __init__ downloads IERS files at import time. Its
    # standardatmos/expo.py is located and its three arrays are read from the source text.
    check = None
    import importlib.util
    import os
    import re

    spec = importlib.util.find_spec("pyatmos")
    if spec is None or not spec.submodule_search_locations:
        check = "pyatmos not installed: run-time table comparison skipped"
    else:
        with open(os.path.join(spec.submodule_search_locations[0], "standardatmos", "expo.py")) as f:
            src = f.read()

        def arr(name):
            m = re.search(name + r"\s*=\s*np\.array\(\[(.*?)\]\)", src, re.S)
            return [float(x) for x in m.group(1).replace("\n", " ").split(",")]

        zb, rhob, zs = arr("zb"), arr("rhob"), arr("ZS")
        same = (
            zb == [float(r[0]) for r in VALLADO_8_4]
            and rhob == [r[1] for r in VALLADO_8_4]
            and zs == [r[2] for r in VALLADO_8_4]
        )
        check = f"pyatmos {md.version('pyatmos')} expo table identical: {same}"
        assert same, check

    alts_km = [0.0, 25.0, 100.0, 150.0, 180.0, 350.0, 500.0, 1000.0,  # band edges
               99.999, 149.999, 499.999, 999.999,                     # just below edges
               12.5, 85.0, 123.456, 275.0, 420.0, 615.25, 777.0, 950.0, 1200.0, 1500.0]
    cases = []
    for h in alts_km:
        rho, h0 = exp_rho(h)
        cases.append({"altitude": h * 1000.0, "rho": rho, "band_h0_km": h0})
    source = (
        "Vallado, Fundamentals of Astrodynamics and Applications, 4th ed. (2013), Table 8-4: rows [h0 km, "
        "rho0 kg/m^3, H km]; rho = rho0 exp(-(h - h0)/H) in the band h0 <= h < next h0 (last band for "
        "h >= 1000 km; the upper band at an edge). Table typed in gen_atmosphere.py and cross-checked digit "
        f"for digit against pyatmos 1.2.7 standardatmos/expo.py ({check}) and JuliaSpace "
        "SatelliteToolboxAtmosphericModels.jl src/exponential/constants.jl (by hand: identical); NASA GMAT "
        "ExponentialAtmosphere.cpp has the same values and notes the 350 km rho0 9.518e-12 was corrected "
        "from 9.158e-12 printed in Vallado (a digit transposition); 9.518e-12 is the value consistent with "
        "the neighbouring scale heights. Consistency H_i vs (h_{i+1} - h_i)/ln(rho_i/rho_{i+1}): worst "
        f"relative mismatch {worst:.2g}. altitude in m; band_h0_km = h0 of the band used."
    )
    print(source)
    return {"source": source, "table": [[float(a), b, c] for a, b, c in VALLADO_8_4], "cases": cases}


def main():
    rng = random.Random(SEED)
    out = {
        "generator": "tools/reference/gen_atmosphere.py",
        "packages": versions("nrlmsise00", "pymsis", "orekit-jpype", "JPype1", "numpy", "pyatmos"),
        "nrlmsise00": nrlmsise_section(random.Random(rng.randrange(2**32))),
        "harris_priester": hp_section(random.Random(rng.randrange(2**32))),
        "exponential": exponential_section(random.Random(rng.randrange(2**32))),
    }
    with open(OUT, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(f"-> {OUT}")


if __name__ == "__main__":
    main()
