#!/usr/bin/env python3
"""Writes example_reference.json: what Lanelet2 itself computes on its example map
(../shared/fixtures/lanelet2/mapping_example.osm, BSD-3-Clause), for tests/map_lanelet2.rs.

Run by hand (CI never runs Python):
    pip install lanelet2==1.2.3
    python3 tests/data/lanelet2/example/gen_example_reference.py [path/to/mapping_example.osm]

Lanelet2 loads the map with UtmProjector(Origin(49, 8.4)) and builds a RoutingGraph under the
Germany/vehicle traffic rules (what GRIT uses). For every lanelet passable in a direction
(forward, and inverted when the rules allow it) the file records: the first point of its left
and right bound and its centreline ends (local metres), the centreline's 2-D length, the routing
graph's successors (`following`, without lane changes), its left/right neighbours with and
without lane-change permission (`left`/`adjacentLeft`, `right`/`adjacentRight`), and whether it
is a yield lanelet of a right_of_way element. Lanelets are named `<id>` and `<id>:inv`.
"""
import json
import os
import sys

import lanelet2
from lanelet2.io import Origin
from lanelet2.projection import UtmProjector

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT = os.path.join(HERE, "../../../../../shared/fixtures/lanelet2/mapping_example.osm")


def lanelet2_version():
    from importlib.metadata import version

    return version("lanelet2")


def name(ll):
    return f"{ll.id}:inv" if ll.inverted() else str(ll.id)


def xy(p):
    return [round(p.x, 6), round(p.y, 6)]


def main():
    path = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else DEFAULT)
    proj = UtmProjector(Origin(49.0, 8.4))
    lmap, errors = lanelet2.io.loadRobust(path, proj)
    rules = lanelet2.traffic_rules.create(
        lanelet2.traffic_rules.Locations.Germany, lanelet2.traffic_rules.Participants.Vehicle
    )
    graph = lanelet2.routing.RoutingGraph(lmap, rules)
    yields = set()
    for reg in lmap.regulatoryElementLayer:
        if reg.attributes["subtype"] == "right_of_way":
            for ll in reg.yieldLanelets():
                yields.add(ll.id)
    lanes = {}
    for ll in sorted(lmap.laneletLayer, key=lambda l: l.id):
        for cand in (ll, ll.invert()):
            if not rules.canPass(cand):
                continue
            c = cand.centerline
            entry = {
                "left0": xy(cand.leftBound[0]),
                "right0": xy(cand.rightBound[0]),
                "centre0": xy(c[0]),
                "centre1": xy(c[len(c) - 1]),
                "length": round(lanelet2.geometry.length2d(cand), 6),
                "following": sorted(name(f) for f in graph.following(cand, False)),
                "yield": cand.id in yields,
            }
            for side in ("left", "right"):
                change = getattr(graph, side)(cand)
                adjacent = getattr(graph, "adjacent" + side.capitalize())(cand)
                entry[side] = [name(change), True] if change else (
                    [name(adjacent), False] if adjacent else None)
            lanes[name(cand)] = entry
    out = {
        "lanelet2_version": lanelet2_version(),
        "origin": [49.0, 8.4],
        "lanelets": len(lmap.laneletLayer),
        "load_errors": len(errors),
        "lanes": lanes,
    }
    dest = os.path.join(HERE, "example_reference.json")
    with open(dest, "w") as f:
        json.dump(out, f, indent=0, sort_keys=True)
        f.write("\n")
    print(f"wrote {dest}: {len(lanes)} passable directed lanelets, {len(errors)} load errors")


if __name__ == "__main__":
    main()
