#!/usr/bin/env python3
"""Writes utm_pyproj.csv: reference UTM coordinates from pyproj (PROJ) for tests/map_lanelet2.rs.

Run by hand (CI never runs Python):
    pip install pyproj==3.7.2
    python3 tests/data/lanelet2/utm/gen_utm_fixture.py

Each row is a (lat, lon) <-> (x, y) pair in the given zone and hemisphere, computed with
EPSG:326zz (north) / EPSG:327zz (south). Rows of kind `fwd` start from (lat, lon); rows of kind
`inv` start from (x, y) (the inD/rounD recording-00 UTM origins of data-formats.md section 2).
Some points are projected in a zone that is not their own, as Lanelet2's UtmProjector does for a
map that crosses a zone border.
"""
import csv
import os

import pyproj

HERE = os.path.dirname(os.path.abspath(__file__))

# GRIT's scenario origins (data-formats.md section 2), the Lanelet2 example map origin, inD rec 00.
ZONE32_CENTRES = {
    "bendplatz": (50.78232949732791, 6.070376548435908),
    "frankenberg": (50.76862961985595, 6.101500257274488),
    "heckstrasse": (50.779082534311605, 6.16478330652822),
    "round": (50.89092570488992, 6.1735566304034055),
    "karlsruhe": (49.0, 8.4),
}
OTHER = [
    ("berlin_z33", 52.52, 13.405, 33, True),
    ("toronto_z17", 43.6532, -79.3832, 17, True),
    ("sydney_z56s", -33.8688, 151.2093, 56, False),
    ("tromso_z34", 69.6492, 18.9553, 34, True),
    ("quito_z17s", -0.1807, -78.4678, 17, False),
    # Out-of-zone projections (Lanelet2 keeps the origin's zone for the whole map).
    ("zone31_pt_in_z32", 50.9, 5.7, 32, True),
    ("zone33_pt_in_z32", 49.0, 12.5, 32, True),
]
INVERSE = [
    ("ind_rec00_origin", 297631.31870, 5629917.34465, 32, True),
    ("round_rec00_origin", 292669.4681, 5630731.7040, 32, True),
]


def crs(zone, north):
    return pyproj.CRS.from_epsg((32600 if north else 32700) + zone)


def main():
    rows = []
    for name, (lat0, lon0) in ZONE32_CENTRES.items():
        for i, dlat in enumerate((-0.005, 0.0, 0.005)):
            for j, dlon in enumerate((-0.008, 0.0, 0.008)):
                label = name if (dlat, dlon) == (0.0, 0.0) else f"{name}_{i}{j}"
                rows.append(("fwd", label, lat0 + dlat, lon0 + dlon, 32, True))
    for name, lat, lon, zone, north in OTHER:
        rows.append(("fwd", name, lat, lon, zone, north))
    out = []
    for kind, name, lat, lon, zone, north in rows:
        t = pyproj.Transformer.from_crs("EPSG:4326", crs(zone, north), always_xy=True)
        x, y = t.transform(lon, lat)
        out.append((kind, name, lat, lon, zone, int(north), x, y))
    for name, x, y, zone, north in INVERSE:
        t = pyproj.Transformer.from_crs(crs(zone, north), "EPSG:4326", always_xy=True)
        lon, lat = t.transform(x, y)
        out.append(("inv", name, lat, lon, zone, int(north), x, y))
    path = os.path.join(HERE, "utm_pyproj.csv")
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["kind", "name", "lat", "lon", "zone", "north", "x", "y"])
        for kind, name, lat, lon, zone, north, x, y in out:
            w.writerow([kind, name, repr(lat), repr(lon), zone, north, f"{x:.6f}", f"{y:.6f}"])
    print(f"wrote {len(out)} rows to {path} (pyproj {pyproj.__version__}, PROJ {pyproj.proj_version_str})")


if __name__ == "__main__":
    main()
