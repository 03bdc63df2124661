#!/usr/bin/env python3
"""Turns the hand-written map sources `*.osm.in` (nodes given in local metres as x='..' y='..')
into the `.osm` fixtures next to this directory, with WGS84 lat/lon such that Lanelet2's
UtmProjector with origin (49.0, 8.4) maps each node back to its (x, y).

Run by hand (CI never runs Python):  pip install pyproj==3.7.2; python3 local_to_osm.py
Everything in the source except the x/y of <node> elements is copied verbatim, so quote
styles, element order, ids and tags are exactly as written by hand.
"""
import glob
import os
import re

import pyproj

ORIGIN = (49.0, 8.4)  # lat, lon; UTM zone 32N
HERE = os.path.dirname(os.path.abspath(__file__))
fwd = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:32632", always_xy=True)
inv = pyproj.Transformer.from_crs("EPSG:32632", "EPSG:4326", always_xy=True)
X0, Y0 = fwd.transform(ORIGIN[1], ORIGIN[0])
NODE = re.compile(r"""x=(['"])(-?[0-9.]+)\1\s+y=(['"])(-?[0-9.]+)\3""")


def convert(m):
    q = m.group(1)
    lon, lat = inv.transform(X0 + float(m.group(2)), Y0 + float(m.group(4)))
    return f"lat={q}{lat:.11f}{q} lon={q}{lon:.11f}{q}"


for src in sorted(glob.glob(os.path.join(HERE, "*.osm.in"))):
    out = os.path.join(os.path.dirname(HERE), os.path.basename(src)[: -len(".in")])
    with open(src) as f:
        text = f.read()
    with open(out, "w") as f:
        f.write(NODE.sub(convert, text))
    print("wrote", out)
