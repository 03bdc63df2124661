//! Lanelet2 loader and UTM projection tests (issue 3, item 3).
//!
//! Fixtures: `tests/data/lanelet2/*.osm` (hand-written; sources with local-metre coordinates in
//! `tests/data/lanelet2/src/`), `tests/data/lanelet2/bad/*.osm`, the pyproj reference values in
//! `tests/data/lanelet2/utm/utm_pyproj.csv`, and the Lanelet2 example map in
//! `../shared/fixtures/lanelet2/` when present.

use std::path::{Path, PathBuf};

use grit_sumo::map::lanelet2::{
    lanelet_id, lanes_of_lanelet, parse_lanelet2, BorderNote, Side, INVERTED_SUFFIX,
};
use grit_sumo::map::utm::{self, UtmProjector};
use grit_sumo::map::{
    load_lanelet2, load_lanelet2_with, LaneIdx, LaneMap, Lanelet2Options, MapError, Marking, Point,
};

/// The origin all hand-written fixtures use.
const ORIGIN: [f64; 2] = [49.0, 8.4];

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/lanelet2")
        .join(name)
}

fn idx(map: &LaneMap, name: &str) -> LaneIdx {
    map.lanes
        .iter()
        .position(|l| l.name == name)
        .unwrap_or_else(|| panic!("no lane {name}")) as LaneIdx
}

fn names(map: &LaneMap, lanes: &[LaneIdx]) -> Vec<String> {
    lanes
        .iter()
        .map(|&i| map.lanes[i as usize].name.clone())
        .collect()
}

/// Signed area of the polygon left border → right border reversed (negative = clockwise).
fn polygon_area(lane: &grit_sumo::map::Lane) -> f64 {
    let mut poly = lane.left_border.clone();
    poly.extend(lane.right_border.iter().rev().copied());
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        / 2.0
}

fn close(a: Point, b: (f64, f64), tol: f64) -> bool {
    (a.x - b.0).abs() < tol && (a.y - b.1).abs() < tol
}

/// The hand-written sources were converted with pyproj to 11 decimals of a degree (< 1 mm).
const GEO_TOL: f64 = 1e-3;

// ---------------------------------------------------------------------------------------------
// UTM

struct Row {
    kind: String,
    name: String,
    lat: f64,
    lon: f64,
    zone: u8,
    north: bool,
    x: f64,
    y: f64,
}

fn utm_rows() -> Vec<Row> {
    let text = std::fs::read_to_string(data("utm/utm_pyproj.csv")).unwrap();
    let mut rows = Vec::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 8, "{line}");
        rows.push(Row {
            kind: f[0].into(),
            name: f[1].into(),
            lat: f[2].parse().unwrap(),
            lon: f[3].parse().unwrap(),
            zone: f[4].parse().unwrap(),
            north: f[5] == "1",
            x: f[6].parse().unwrap(),
            y: f[7].parse().unwrap(),
        });
    }
    rows
}

#[test]
fn utm_matches_pyproj_to_a_millimetre() {
    let rows = utm_rows();
    assert!(rows.len() >= 50);
    let zones: std::collections::BTreeSet<u8> = rows.iter().map(|r| r.zone).collect();
    assert!(zones.len() >= 4, "zone 32 and others: {zones:?}");
    assert!(rows.iter().any(|r| !r.north), "a southern-hemisphere row");
    let mut worst: f64 = 0.0;
    for r in &rows {
        let (x, y) = utm::forward(r.lat, r.lon, r.zone, r.north).unwrap();
        let err = (x - r.x).hypot(y - r.y);
        worst = worst.max(err);
        // The fixture prints 1 µm; the series is good to nanometres. 1 mm is far inside the
        // 1 cm the issue asks for.
        assert!(err < 1e-3, "{}: forward off by {err} m", r.name);
        let (lat, lon) = utm::inverse(r.x, r.y, r.zone, r.north).unwrap();
        // 1e-8 degrees is about 1 mm.
        assert!(
            (lat - r.lat).abs() < 1e-8 && (lon - r.lon).abs() < 1e-8,
            "{}: inverse ({lat}, {lon}) vs ({}, {})",
            r.name,
            r.lat,
            r.lon
        );
    }
    println!("worst forward difference against pyproj: {worst:.2e} m");
}

#[test]
fn grit_origins_forward_project_as_stated() {
    // data-formats.md §2: bendplatz origin → UTM (293487.12, 5629711.59).
    let (x, y) = utm::forward(50.78232949732791, 6.070376548435908, 32, true).unwrap();
    assert!((x - 293487.12).abs() < 0.005, "{x}");
    assert!((y - 5629711.59).abs() < 0.005, "{y}");
    assert_eq!(utm::standard_zone(50.78232949732791, 6.070376548435908), Ok(32));
    // Inverse of inD recording 00's UTM origin → (50.785638, 6.128974).
    let (lat, lon) = utm::inverse(297631.31870, 5629917.34465, 32, true).unwrap();
    assert!((lat - 50.785638).abs() < 5e-7 && (lon - 6.128974).abs() < 5e-7);
}

#[test]
fn projector_is_utm_of_point_minus_utm_of_origin() {
    let rows = utm_rows();
    for centre in ["bendplatz", "frankenberg", "heckstrasse", "round", "karlsruhe"] {
        let o = rows.iter().find(|r| r.name == centre).unwrap();
        let proj = UtmProjector::new([o.lat, o.lon]).unwrap();
        assert_eq!(proj.zone, 32);
        let around: Vec<&Row> = rows
            .iter()
            .filter(|r| r.kind == "fwd" && r.name.starts_with(&format!("{centre}_")))
            .collect();
        assert_eq!(around.len(), 8);
        for r in around {
            let [x, y] = proj.forward(r.lat, r.lon).unwrap();
            let (ex, ey) = (r.x - o.x, r.y - o.y);
            assert!(
                (x - ex).hypot(y - ey) < 1e-3,
                "{}: ({x}, {y}) vs ({ex}, {ey})",
                r.name
            );
            let [lat, lon] = proj.reverse(x, y).unwrap();
            assert!((lat - r.lat).abs() < 1e-9 && (lon - r.lon).abs() < 1e-9);
        }
    }
    // A point of zone 31 is projected in the origin's zone 32, as Lanelet2 does.
    let r = rows.iter().find(|r| r.name == "zone31_pt_in_z32").unwrap();
    assert_eq!(utm::standard_zone(r.lat, r.lon), Ok(31));
    let o = rows.iter().find(|r| r.name == "bendplatz").unwrap();
    let proj = UtmProjector::new([o.lat, o.lon]).unwrap();
    let [x, y] = proj.forward(r.lat, r.lon).unwrap();
    assert!((x - (r.x - o.x)).hypot(y - (r.y - o.y)) < 1e-3);
}

// ---------------------------------------------------------------------------------------------
// Hand-written maps

#[test]
fn multi_way_borders_are_chained_in_member_order() {
    let path = data("multiway.osm");
    let (map, report) = load_lanelet2_with(&path, ORIGIN, &Lanelet2Options::default()).unwrap();
    assert_eq!(map.lanes.len(), 3);
    let l100 = &map.lanes[idx(&map, "100") as usize];
    let left = [(0.0, 3.5), (10.0, 3.5), (20.0, 3.5), (30.0, 3.5)];
    let right = [(0.0, 0.0), (12.0, 0.0), (22.0, 0.0), (30.0, 0.0)];
    assert_eq!(l100.left_border.len(), 4);
    for (p, e) in l100.left_border.iter().zip(left) {
        assert!(close(*p, e, GEO_TOL), "{p:?} vs {e:?}");
    }
    for (p, e) in l100.right_border.iter().zip(right) {
        assert!(close(*p, e, GEO_TOL), "{p:?} vs {e:?}");
    }
    // Centreline as Lanelet2 builds it: midpoints of vertex pairs, advancing the border whose
    // next vertex is nearer (worked out by hand for these vertices).
    let c = &l100.centreline;
    let expect = [0.0, 5.0, 11.0, 16.0, 21.0, 26.0, 30.0];
    assert_eq!(c.points.len(), expect.len(), "{:?}", c.points);
    for (p, x) in c.points.iter().zip(expect) {
        assert!(close(*p, (x, 1.75), GEO_TOL), "{p:?}");
    }
    assert!((l100.length() - 30.0).abs() < GEO_TOL);
    assert!((c.arc[2] - 11.0).abs() < GEO_TOL);
    assert!((l100.width - 3.5).abs() < GEO_TOL);
    assert_eq!(l100.left_marking, Marking::Kerb);
    assert_eq!(l100.right_marking, Marking::Dashed);

    // 101's right way is stored against the driving direction: align flips it, and only then
    // does 101 follow 100.
    let l101 = &map.lanes[idx(&map, "101") as usize];
    assert!(close(l101.right_border[0], (30.0, 0.0), GEO_TOL));
    assert!(close(*l101.right_border.last().unwrap(), (50.0, 0.0), GEO_TOL));
    assert_eq!(names(&map, &l100.successors), ["101"]);
    assert_eq!(names(&map, &l101.predecessors), ["100"]);
    assert_eq!(l101.right_marking, Marking::Solid);

    // 102 shares 100's (two-way, dashed) right border as its left border.
    let l102 = &map.lanes[idx(&map, "102") as usize];
    assert!(close(l102.right_border[0], (0.0, -3.5), GEO_TOL));
    assert!(close(l102.right_border[1], (12.0, -3.5), GEO_TOL));
    assert!(close(l102.right_border[2], (30.0, -3.5), GEO_TOL));
    let nb = l102.left.expect("102 has 100 on its left");
    assert_eq!(map.lanes[nb.lane as usize].name, "100");
    assert!(nb.change_allowed);
    let nb = l100.right.expect("100 has 102 on its right");
    assert_eq!(map.lanes[nb.lane as usize].name, "102");
    assert!(nb.change_allowed);
    assert!(l100.left.is_none() && l102.right.is_none());

    // The report.
    let note = |l: &str, side, ways| BorderNote {
        lanelet: l.into(),
        side,
        ways,
    };
    assert_eq!(
        report.chained_borders,
        vec![
            note("100", Side::Left, 3),
            note("100", Side::Right, 2),
            note("102", Side::Left, 2),
            note("102", Side::Right, 2)
        ]
    );
    assert_eq!(report.reversed_ways, 2, "way 201 in 100, way 230 in 102");
    assert_eq!(report.aligned_borders, vec![note("101", Side::Right, 1)]);
    assert!(report.unreferenced_ways.is_empty());
    assert!(report.problems.is_empty(), "{:?}", report.problems);
    assert_eq!(report.unusable_in_lanelet2, ["100", "102"]);
    assert_eq!(map.meta.origin, Some(ORIGIN));
    assert!(map.lanes.iter().all(|l| l.drivable));
    assert!(map.lanes.iter().all(|l| polygon_area(l) < 0.0));
}

#[test]
fn lanelet2_border_mode_makes_multi_way_lanelets_unusable() {
    // Lanelet2 1.2.3 loads multiway.osm with "Lanelet has not exactly one left/right border"
    // for 100 and 102 and leaves them without bounds.
    let opts = Lanelet2Options {
        lanelet2_borders: true,
        ..Default::default()
    };
    let (map, report) = load_lanelet2_with(&data("multiway.osm"), ORIGIN, &opts).unwrap();
    assert_eq!(report.unusable_in_lanelet2, ["100", "102"]);
    let lane = |n: &str| &map.lanes[idx(&map, n) as usize];
    assert!(!lane("100").drivable && !lane("102").drivable && lane("101").drivable);
    assert!(lane("100").successors.is_empty() && lane("101").predecessors.is_empty());
    assert!(lane("100").right.is_none() && lane("102").left.is_none());
    assert!(lane("100").centreline.points.len() >= 2, "geometry is kept");
}

#[test]
fn lane_change_across_dashed_not_across_solid() {
    let path = data("lane_change.osm");
    let map = load_lanelet2(&path, ORIGIN).unwrap();
    assert_eq!(map.lanes.len(), 6);
    let lane = |n: &str| &map.lanes[idx(&map, n) as usize];
    let nb = |n: &str, left: bool| {
        let l = lane(n);
        let nb = if left { l.left } else { l.right };
        nb.map(|nb| (map.lanes[nb.lane as usize].name.as_str(), nb.change_allowed))
    };
    // Dashed between -1 and -2: both ways.
    assert_eq!(nb("-1", true), Some(("-2", true)));
    assert_eq!(nb("-2", false), Some(("-1", true)));
    // Solid between -2 and -3: neighbours, no change.
    assert_eq!(nb("-2", true), Some(("-3", false)));
    assert_eq!(nb("-3", false), Some(("-2", false)));
    // solid_dashed stored eastwards: dashed on its right (south), so -3 may go left, -4 may
    // not go right.
    assert_eq!(nb("-3", true), Some(("-4", true)));
    assert_eq!(nb("-4", false), Some(("-3", false)));
    // Virtual between -5 and -1: allowed by default.
    assert_eq!(nb("-1", false), Some(("-5", true)));
    assert_eq!(nb("-5", true), Some(("-1", true)));
    // Kerbs: no neighbour.
    assert_eq!(nb("-5", false), None);
    assert_eq!(nb("-4", true), None);
    // Markings.
    assert_eq!(lane("-1").left_marking, Marking::Dashed);
    assert_eq!(lane("-1").right_marking, Marking::Virtual);
    assert_eq!(lane("-2").left_marking, Marking::Solid);
    assert_eq!(lane("-3").left_marking, Marking::Dashed);
    assert_eq!(lane("-4").right_marking, Marking::Solid);
    assert_eq!(lane("-4").left_marking, Marking::Kerb);
    assert_eq!(lane("-5").right_marking, Marking::Kerb);
    // Successor by shared end points; unknown tags (`foo`, `mystery`, `color`) are harmless.
    assert_eq!(names(&map, &lane("-1").successors), ["-6"]);
    assert_eq!(names(&map, &lane("-6").predecessors), ["-1"]);
    assert!(map
        .lanes
        .iter()
        .filter(|l| l.name != "-1")
        .all(|l| l.successors.is_empty()));
    assert!(map.lanes.iter().all(|l| !l.in_junction && l.drivable));
    // Speed limits: urban road 50 km/h, nonurban highway 130 km/h.
    assert!((lane("-1").speed_limit.unwrap() - 50.0 / 3.6).abs() < 1e-9);
    assert!((lane("-4").speed_limit.unwrap() - 130.0 / 3.6).abs() < 1e-9);

    // Lanelet2's own vehicle rules: no lane change across a virtual line.
    let strict = Lanelet2Options {
        virtual_lane_change: false,
        ..Default::default()
    };
    let (map2, _) = load_lanelet2_with(&path, ORIGIN, &strict).unwrap();
    let l1 = &map2.lanes[idx(&map2, "-1") as usize];
    assert_eq!(l1.right.map(|n| n.change_allowed), Some(false));
    assert_eq!(l1.left.map(|n| n.change_allowed), Some(true));
}

#[test]
fn solid_dashed_direction_follows_the_way() {
    // The same map with the solid_dashed way stored westwards: now its dashed half faces north,
    // so -4 may change right and -3 may not change left.
    let path = data("lane_change.osm");
    let text = std::fs::read_to_string(&path).unwrap();
    let from = "<nd ref='-1041'/><nd ref='-1042'/>";
    assert!(text.contains(from));
    let text = text.replace(from, "<nd ref='-1042'/><nd ref='-1041'/>");
    let (map, report) = parse_lanelet2(&text, &path, ORIGIN, &Lanelet2Options::default()).unwrap();
    let lane = |n: &str| &map.lanes[idx(&map, n) as usize];
    assert_eq!(lane("-3").left.map(|n| n.change_allowed), Some(false));
    assert_eq!(lane("-4").right.map(|n| n.change_allowed), Some(true));
    assert_eq!(lane("-3").left_marking, Marking::Solid);
    assert_eq!(lane("-4").right_marking, Marking::Dashed);
    // Both lanelets had to flip that border into their driving direction.
    assert_eq!(report.aligned_borders.len(), 2, "{:?}", report.aligned_borders);
}

#[test]
fn junction_with_right_of_way_and_two_way_lanelet() {
    let path = data("junction.osm");
    let (map, report) = load_lanelet2_with(&path, ORIGIN, &Lanelet2Options::default()).unwrap();
    let order: Vec<&str> = map.lanes.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(
        order,
        [
            "-10", "-11", "-12", "-40", "-40:inv", "-20", "-21", "-22", "-30", "-31", "-32", "-50", "-51",
            "-52"
        ]
    );
    let lane = |n: &str| &map.lanes[idx(&map, n) as usize];
    let succ = |n: &str| names(&map, &lane(n).successors);
    let pred = |n: &str| names(&map, &lane(n).predecessors);
    assert_eq!(succ("-10"), ["-11"]);
    assert_eq!(succ("-11"), ["-12"]);
    assert_eq!(succ("-12"), ["-40"]);
    assert_eq!(succ("-20"), ["-21"]);
    assert_eq!(succ("-21"), ["-22"], "westbound borders flipped by align");
    assert_eq!(succ("-30"), ["-31", "-32"]);
    assert_eq!(succ("-31"), ["-12"]);
    assert_eq!(succ("-32"), ["-22"]);
    assert_eq!(pred("-12"), ["-11", "-31"]);
    assert_eq!(pred("-22"), ["-21", "-32"]);
    assert!(succ("-40").is_empty() && succ("-40:inv").is_empty() && pred("-40:inv").is_empty());

    // The inverted lane of the two-way lanelet runs west: start at x = 60, end at x = 40.
    let inv = lane("-40:inv");
    assert!(close(inv.centreline.points[0], (60.0, -1.75), GEO_TOL));
    assert!(close(
        *inv.centreline.points.last().unwrap(),
        (40.0, -1.75),
        GEO_TOL
    ));
    assert!(close(inv.left_border[0], (60.0, -3.5), GEO_TOL));
    assert_eq!(inv.left_marking, Marking::Kerb);
    assert_eq!(inv.right_marking, Marking::Dashed);
    assert_eq!(lanelet_id("-40:inv"), "-40");
    assert_eq!(format!("-40{INVERTED_SUFFIX}"), "-40:inv");
    assert_eq!(lanes_of_lanelet(&map, "-40"), vec![3, 4]);
    // The two lanes of the two-way lanelet are one strip of road: no conflict between them
    // (their centrelines coincide, so they "crossed" at an arbitrary point).
    let (a, b) = (idx(&map, "-40"), idx(&map, "-40:inv"));
    for (x, y) in [(a, b), (b, a)] {
        let cs = &map.conflicts[x as usize];
        assert!(cs.iter().all(|c| c.other != y), "{cs:?}");
    }

    // Drivability: walkways, bus lanes and unknown subtypes are not for vehicles; the
    // two-way walkway gets no inverted lane.
    for n in ["-50", "-51", "-52"] {
        let l = lane(n);
        assert!(
            !l.drivable && l.successors.is_empty() && l.predecessors.is_empty(),
            "{n}"
        );
        assert!(l.left.is_none() && l.right.is_none() && !l.in_junction, "{n}");
    }
    assert!(map
        .lanes
        .iter()
        .filter(|l| l.name != "-50" && l.name != "-51" && l.name != "-52")
        .all(|l| l.drivable));

    // Right of way: -31 and -32 yield to -11 and -21.
    assert_eq!(map.meta.right_of_way.len(), 1);
    let row = &map.meta.right_of_way[0];
    assert_eq!(row.id, "-200");
    assert_eq!(names(&map, &row.priority), ["-11", "-21"]);
    assert_eq!(names(&map, &row.yielding), ["-31", "-32"]);
    // -32 and -30 reference the element with an empty role, -11 and -31 with
    // `regulatory_element`.
    assert_eq!(names(&map, &row.referenced_by), ["-11", "-30", "-31", "-32"]);
    assert_eq!(row.ref_lines.len(), 1);
    assert!(close(row.ref_lines[0][0], (0.0, -10.0), GEO_TOL));
    let yielding: Vec<&str> = map
        .lanes
        .iter()
        .filter(|l| l.yields)
        .map(|l| l.name.as_str())
        .collect();
    assert_eq!(yielding, ["-31", "-32"]);
    let junction: Vec<&str> = map
        .lanes
        .iter()
        .filter(|l| l.in_junction)
        .map(|l| l.name.as_str())
        .collect();
    assert_eq!(junction, ["-11", "-21", "-31", "-32"]);

    // Speed limits: sign de274-30 on -30; missing location = urban (50); location=city: none.
    assert!((lane("-30").speed_limit.unwrap() - 30.0 / 3.6).abs() < 1e-9);
    assert!((lane("-10").speed_limit.unwrap() - 50.0 / 3.6).abs() < 1e-9);
    assert_eq!(lane("-20").speed_limit, None);

    // The turn geometry: the right turn starts at the stop line and ends on the eastbound exit.
    let rt = lane("-31");
    assert!(close(rt.centreline.points[0], (1.75, -10.0), GEO_TOL));
    assert!(close(
        *rt.centreline.points.last().unwrap(),
        (10.0, -1.75),
        GEO_TOL
    ));
    // Centreline lengths of the turns as Lanelet2 1.2.3 computes them on this file.
    assert!((rt.length() - 12.333).abs() < 1e-3, "{}", rt.length());
    assert!(
        (lane("-32").length() - 20.340).abs() < 1e-3,
        "{}",
        lane("-32").length()
    );
    assert_eq!(lane("-11").left_marking, Marking::Virtual);
    assert_eq!(lane("-10").left_marking, Marking::Solid);

    // What was tolerated.
    assert_eq!(report.lanelets, 13);
    assert_eq!(report.lanelets_by_subtype["road"], 10);
    assert_eq!(report.lanelets_by_subtype["hover_lane"], 1);
    assert_eq!(report.drivable_lanelets, 10);
    assert_eq!(report.two_way_lanelets, 1);
    assert_eq!(report.lanes, 14);
    assert_eq!(report.unreferenced_ways, vec![-999]);
    assert_eq!(report.deleted_elements, 1);
    assert_eq!(report.empty_role_members, 3);
    assert_eq!(report.regulatory_elements["right_of_way"], 1);
    assert_eq!(report.regulatory_elements["speed_limit"], 1);
    let aligned: Vec<(String, Side)> = report
        .aligned_borders
        .iter()
        .map(|n| (n.lanelet.clone(), n.side))
        .collect();
    assert_eq!(
        aligned,
        [
            ("-20".to_string(), Side::Left),
            ("-21".to_string(), Side::Left),
            ("-22".to_string(), Side::Left),
            ("-22".to_string(), Side::Right)
        ]
    );
    assert!(report.chained_borders.is_empty());
    assert!(map.lanes.iter().all(|l| polygon_area(l) < 0.0));
    let printed = report.to_string();
    assert!(printed.contains("  lanelets:       13 ("), "{printed}");
}

// ---------------------------------------------------------------------------------------------
// Bad input

fn load_err(name: &str) -> (PathBuf, MapError) {
    let path = data(&format!("bad/{name}"));
    let err = load_lanelet2(&path, ORIGIN).expect_err(name);
    (path, err)
}

#[test]
fn malformed_xml_names_file_line_and_column() {
    let (path, err) = load_err("malformed.osm");
    let msg = err.to_string();
    assert!(matches!(err, MapError::Xml { .. }), "{err:?}");
    assert!(msg.starts_with(&path.display().to_string()), "{msg}");
    assert!(msg.contains("line 9"), "{msg}");
}

#[test]
fn missing_way_names_the_lanelet_and_the_way() {
    let (path, err) = load_err("missing_way.osm");
    match &err {
        MapError::Dangling {
            path: p,
            element,
            id,
            missing,
        } => {
            assert_eq!(p, &path);
            assert_eq!(*element, "lanelet");
            assert_eq!(id, "10");
            assert!(missing.starts_with("way 6"), "{missing}");
            assert!(missing.contains("line 8"), "the relation's line: {missing}");
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("lanelet 10 refers to missing way 6"));
}

#[test]
fn missing_node_names_the_way_and_the_node() {
    let (path, err) = load_err("missing_node.osm");
    match &err {
        MapError::Dangling {
            path: p,
            element,
            id,
            missing,
        } => {
            assert_eq!(p, &path);
            assert_eq!((*element, id.as_str()), ("way", "6"));
            assert!(missing.starts_with("node 99"), "{missing}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn lanelet_without_a_border_is_refused() {
    for (file, needle) in [
        ("no_border.osm", "has no `right` member way"),
        ("no_shape.osm", "right border has fewer than two distinct points"),
        ("gap.osm", "left border: way 11 does not connect to way 5"),
    ] {
        let (path, err) = load_err(file);
        match &err {
            MapError::Invalid {
                path: p,
                element,
                id,
                message,
            } => {
                assert_eq!(p, &path);
                assert_eq!((*element, id.as_str()), ("lanelet", "10"), "{file}");
                assert!(message.contains(needle), "{file}: {message}");
            }
            other => panic!("{file}: {other:?}"),
        }
    }
}

#[test]
fn other_bad_references_and_values() {
    let (_, err) = load_err("bad_coordinate.osm");
    assert!(
        matches!(&err, MapError::Invalid { element: "node", id, .. } if id == "2"),
        "{err:?}"
    );
    let (_, err) = load_err("missing_lanelet.osm");
    assert!(
        matches!(&err, MapError::Dangling { element: "regulatory_element", id, missing, .. }
            if id == "20" && missing.starts_with("lanelet 77")),
        "{err:?}"
    );
    let err = load_lanelet2(&data("bad/does_not_exist.osm"), ORIGIN).unwrap_err();
    assert!(matches!(err, MapError::Io { .. }), "{err:?}");
    // A longitude outside [-180, 180] (it was wrapped round and projected far away).
    let text = std::fs::read_to_string(data("multiway.osm")).unwrap();
    let first_lon = text.find("lon=\"").unwrap() + 5;
    let end = first_lon + text[first_lon..].find('"').unwrap();
    let bad = format!("{}500{}", &text[..first_lon], &text[end..]);
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("lon.osm");
    std::fs::write(&p, bad).unwrap();
    let err = load_lanelet2(&p, ORIGIN).unwrap_err();
    let msg = err.to_string();
    assert!(
        matches!(&err, MapError::Invalid { element: "node", .. }) && msg.contains("longitude 500"),
        "{msg}"
    );
    assert!(msg.contains("line "), "{msg}");
    // A way's node reference without `ref`, or not an integer: the message names the way
    // and the line of the <nd>.
    let way = text.find("<way id=\"").unwrap() + 9;
    let way_id = &text[way..way + text[way..].find('"').unwrap()];
    let nd = text.find("<nd ref=\"").unwrap();
    let nd_end = nd + text[nd..].find("/>").unwrap() + 2;
    let nd_line = text[..nd].matches('\n').count() + 1;
    for (with, want) in [
        (
            "<nd/>",
            format!("way {way_id}: <nd> (line {nd_line}) has no `ref` attribute"),
        ),
        (
            "<nd ref=\"x\"/>",
            format!("way {way_id}: <nd ref=\"x\"> (line {nd_line}): ref is not an integer"),
        ),
    ] {
        std::fs::write(&p, format!("{}{with}{}", &text[..nd], &text[nd_end..])).unwrap();
        let msg = load_lanelet2(&p, ORIGIN).unwrap_err().to_string();
        assert!(msg.contains(&want), "'{want}' not in {msg}");
    }
    let err = load_lanelet2(&data("multiway.osm"), [91.0, 0.0]).unwrap_err();
    assert!(
        matches!(
            err,
            MapError::Invalid {
                element: "origin",
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn a_repeated_node_id_is_an_error_or_in_tolerant_mode_a_problem() {
    let text = std::fs::read_to_string(data("junction.osm")).unwrap();
    let node = "<node id='-2' lat='48.99999928898' lon='8.39986328814'/>";
    let twice = text.replacen(
        node,
        &format!("{node}\n  <node id='-2' lat='48.9999' lon='8.3998'/>"),
        1,
    );
    assert_ne!(twice, text);
    let path = Path::new("twice.osm");
    let err = grit_sumo::map::lanelet2::parse_lanelet2(&twice, path, ORIGIN, &Lanelet2Options::default())
        .unwrap_err();
    assert!(
        matches!(&err, MapError::Invalid { element: "node", id, message, .. }
            if id == "-2" && message.contains("duplicate id") && message.contains("line 17")),
        "{err:?}"
    );
    let opts = Lanelet2Options {
        tolerant: true,
        ..Default::default()
    };
    let (_, report) = grit_sumo::map::lanelet2::parse_lanelet2(&twice, path, ORIGIN, &opts).unwrap();
    assert!(
        report
            .problems
            .iter()
            .any(|p| p.contains("node -2: duplicate id")),
        "{:?}",
        report.problems
    );
}

#[test]
fn a_repeated_way_or_relation_id_or_a_one_way_that_is_no_boolean_is_an_error_or_a_problem() {
    let text = std::fs::read_to_string(data("junction.osm")).unwrap();
    let way = "<way id='-102'><nd ref='-2'/><nd ref='-3'/><tag k='type' v='virtual'/></way>";
    let rel = "<relation id='-10'>";
    // The line of the last occurrence (preceded by its indent, so `lines` counts its own line).
    let line_of = |t: &str, needle: &str| t[..t.rfind(needle).unwrap()].lines().count();
    let way_twice = text.replacen(way, &format!("{way}\n  {}", way.replace("-3'", "-4'")), 1);
    let rel_twice = text.replacen(
        rel,
        "<relation id='-10'><tag k='type' v='regulatory_element'/></relation>\n  <relation id='-10'>",
        1,
    );
    let maybe = text.replacen("<tag k='one_way' v='yes'/>", "<tag k='one_way' v='maybe'/>", 1);
    let override_bad = text.replacen(
        "<tag k='one_way' v='yes'/>",
        "<tag k='one_way:vehicle' v='si'/>",
        1,
    );
    let path = Path::new("edited.osm");
    let strict = Lanelet2Options::default();
    let tolerant = Lanelet2Options {
        tolerant: true,
        ..Default::default()
    };
    let cases = [
        (
            &way_twice,
            "way",
            "-102",
            format!("duplicate id (line {})", line_of(&way_twice, "<way id='-102'>")),
            "way -102: duplicate id",
        ),
        (
            &rel_twice,
            "relation",
            "-10",
            format!("duplicate id (line {})", line_of(&rel_twice, rel)),
            "relation -10: duplicate id",
        ),
        (
            &maybe,
            "relation",
            "-10",
            "tag one_way=\"maybe\" is not a boolean".to_string(),
            "read as one-way, as Lanelet2 does",
        ),
        (
            &override_bad,
            "relation",
            "-10",
            "tag one_way:vehicle=\"si\" is not a boolean".to_string(),
            "read as one-way, as Lanelet2 does",
        ),
    ];
    for (t, element, want_id, want, problem) in cases {
        assert_ne!(t, &text);
        let err = grit_sumo::map::lanelet2::parse_lanelet2(t, path, ORIGIN, &strict).unwrap_err();
        assert!(
            matches!(&err, MapError::Invalid { element: e, id, message, .. }
                if *e == element && id == want_id && message.contains(&want)),
            "want {element} {want_id}: {want}; got {err:?}"
        );
        let (_, report) = grit_sumo::map::lanelet2::parse_lanelet2(t, path, ORIGIN, &tolerant).unwrap();
        assert!(
            report.problems.iter().any(|p| p.contains(problem)),
            "{problem}: {:?}",
            report.problems
        );
    }
}

#[test]
fn tolerant_mode_reports_instead_of_failing() {
    let opts = Lanelet2Options {
        tolerant: true,
        ..Default::default()
    };
    for file in [
        "missing_way.osm",
        "missing_node.osm",
        "no_border.osm",
        "no_shape.osm",
        "bad_coordinate.osm",
        "missing_lanelet.osm",
    ] {
        let (map, report) = load_lanelet2_with(&data(&format!("bad/{file}")), ORIGIN, &opts)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(!report.problems.is_empty(), "{file}");
        let dropped = report.lanelets - map.lanes.len();
        match file {
            "bad_coordinate.osm" | "missing_lanelet.osm" => assert_eq!(dropped, 0, "{file}"),
            _ => assert_eq!(dropped, 1, "{file}: {:?}", report.problems),
        }
    }
    let (_, report) = load_lanelet2_with(&data("bad/no_shape.osm"), ORIGIN, &opts).unwrap();
    assert_eq!(report.empty_borders.len(), 1);
    let (map, report) = load_lanelet2_with(&data("bad/gap.osm"), ORIGIN, &opts).unwrap();
    assert_eq!(map.lanes.len(), 1, "joined anyway");
    assert!(
        report.problems[0].contains("does not connect"),
        "{:?}",
        report.problems
    );
    // Malformed XML stays an error.
    assert!(load_lanelet2_with(&data("bad/malformed.osm"), ORIGIN, &opts).is_err());
}

// ---------------------------------------------------------------------------------------------
// The Lanelet2 example map

#[test]
fn lanelet2_example_map() {
    let Some(shared) = grit_sumo::util::shared_dir() else {
        println!("SKIPPED: ../shared is not present (Lanelet2 example map)");
        return;
    };
    let path = shared.join("fixtures/lanelet2/mapping_example.osm");
    if !path.exists() {
        println!("SKIPPED: {} is not present", path.display());
        return;
    }
    // Lanelet2's examples project this map with Origin(49, 8.4).
    let (map, report) = load_lanelet2_with(&path, ORIGIN, &Lanelet2Options::default()).unwrap();
    print!("{report}");
    // 371 = every relation with type=lanelet, all subtypes (road 337, bicycle_lane 14,
    // crosswalk 8, highway 8, rail 2, walkway 2), counted independently with Python's
    // ElementTree.
    assert_eq!(report.lanelets, 371);
    assert_eq!(report.lanelets_by_subtype["road"], 337);
    assert_eq!(report.lanelets_by_subtype["highway"], 8);
    assert_eq!(report.lanelets_by_subtype["bicycle_lane"], 14);
    // The other relations, counted the same way: 76 multipolygons (areas) and 9 regulatory
    // elements.
    assert_eq!(report.areas, 76);
    assert_eq!(report.regulatory_elements.values().sum::<usize>(), 9);
    assert_eq!(report.nodes, 2258);
    assert_eq!(report.deleted_elements, 1, "way 44218 has action='delete'");
    // Drivable for Germany/vehicle: road lanelets without participant overrides (337 − 17 that
    // allow only bicycles and pedestrians) + 8 highways (6 with participant:vehicle=yes) = 328.
    assert_eq!(report.drivable_lanelets, 328);
    // Two-way: the 77 road lanelets with one_way=no, minus the 17 not for vehicles.
    assert_eq!(report.two_way_lanelets, 60);
    assert_eq!(map.lanes.len(), 371 + 60);
    // The one speed-limit element refers to a sign `de274_1`, which Lanelet2 cannot read
    // either (it throws); no lanelet references it.
    assert_eq!(report.problems.len(), 1, "{:?}", report.problems);
    assert!(report.problems[0].starts_with("regulatory_element 45390: speed_limit"));
    assert_eq!(report.chained_borders.len(), 0, "this map has one way per border");
    for lane in &map.lanes {
        // After align, the left border is on the left: the polygon left border → right border
        // reversed runs clockwise (negative area).
        assert!(
            polygon_area(lane) < 0.0,
            "{} area {}",
            lane.name,
            polygon_area(lane)
        );
        assert!(
            lane.left_border.len() >= 2 && lane.right_border.len() >= 2,
            "{}",
            lane.name
        );
        assert!(lane.centreline.points.len() >= 2, "{}", lane.name);
        assert!(lane.length() > 0.1, "{} has length {}", lane.name, lane.length());
        assert!(lane.width.is_finite() && lane.width > 0.0, "{}", lane.name);
        assert!(
            lane.centreline
                .points
                .iter()
                .all(|p| p.x.is_finite() && p.y.is_finite() && p.coords.norm() < 5000.0),
            "{}",
            lane.name
        );
        // The centreline starts and ends between the borders' ends.
        let mid0 = nalgebra::center(&lane.left_border[0], &lane.right_border[0]);
        assert!((lane.centreline.points[0] - mid0).norm() < 1e-9);
    }
    // Routing structure exists: most drivable lanes are connected.
    let drivable = map.lanes.iter().filter(|l| l.drivable).count();
    let connected = map
        .lanes
        .iter()
        .filter(|l| l.drivable && (!l.successors.is_empty() || !l.predecessors.is_empty()))
        .count();
    assert!(connected * 10 >= drivable * 9, "{connected} of {drivable}");
    assert!(map.lanes.iter().any(|l| l.left.is_some_and(|n| n.change_allowed)));
    assert!(map
        .lanes
        .iter()
        .any(|l| l.left.is_some_and(|n| !n.change_allowed)));
    assert_eq!(map.meta.right_of_way.len(), 2);
    assert!(map.lanes.iter().any(|l| l.yields));
    assert!(map.lanes.iter().any(|l| l.in_junction));
    let edges: usize = map.lanes.iter().map(|l| l.successors.len()).sum();
    let count = |f: &dyn Fn(&grit_sumo::map::Lane) -> bool| map.lanes.iter().filter(|l| f(l)).count();
    println!(
        "{edges} successor edges; {} left neighbours ({} changeable); {} in junction; {} yield",
        count(&|l| l.left.is_some()),
        count(&|l| l.left.is_some_and(|n| n.change_allowed)),
        count(&|l| l.in_junction),
        count(&|l| l.yields)
    );
}

/// Compares the loader with what Lanelet2 1.2.3 itself computes on its example map
/// (`tests/data/lanelet2/example/example_reference.json`, written by the generator next to it
/// with Lanelet2's Python bindings): the set of passable directed lanelets, projected bound
/// points, centreline ends and length, routing-graph successors, neighbours with lane-change
/// permission, yield lanelets.
#[test]
fn lanelet2_example_map_matches_lanelet2_itself() {
    let Some(shared) = grit_sumo::util::shared_dir() else {
        println!("SKIPPED: ../shared is not present (Lanelet2 example map)");
        return;
    };
    let path = shared.join("fixtures/lanelet2/mapping_example.osm");
    if !path.exists() {
        println!("SKIPPED: {} is not present", path.display());
        return;
    }
    let text = std::fs::read_to_string(data("example/example_reference.json")).unwrap();
    let reference: serde_json::Value = serde_json::from_str(&text).unwrap();
    let lanes = reference["lanes"].as_object().unwrap();
    // Lanelet2's own rules: no lane change across virtual lines.
    let opts = Lanelet2Options {
        virtual_lane_change: false,
        ..Default::default()
    };
    let (map, _) = load_lanelet2_with(&path, ORIGIN, &opts).unwrap();
    let ours: std::collections::BTreeSet<&str> = map
        .lanes
        .iter()
        .filter(|l| l.drivable)
        .map(|l| l.name.as_str())
        .collect();
    let theirs: std::collections::BTreeSet<&str> = lanes.keys().map(String::as_str).collect();
    assert_eq!(ours, theirs, "passable directed lanelets");
    let pt = |v: &serde_json::Value| (v[0].as_f64().unwrap(), v[1].as_f64().unwrap());
    let mut worst_len: f64 = 0.0;
    for (name, r) in lanes {
        let l = &map.lanes[idx(&map, name) as usize];
        assert!(close(l.left_border[0], pt(&r["left0"]), 1e-3), "{name} left0");
        assert!(close(l.right_border[0], pt(&r["right0"]), 1e-3), "{name} right0");
        assert!(
            close(l.centreline.points[0], pt(&r["centre0"]), 1e-3),
            "{name} centre0"
        );
        let end = *l.centreline.points.last().unwrap();
        assert!(close(end, pt(&r["centre1"]), 1e-3), "{name} centre1");
        let len = r["length"].as_f64().unwrap();
        let rel = (l.length() - len).abs() / len;
        worst_len = worst_len.max(rel);
        let mut following: Vec<String> = names(&map, &l.successors);
        following.sort();
        let expect: Vec<String> = r["following"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap().to_string())
            .collect();
        assert_eq!(following, expect, "{name} following");
        for (side, nb) in [("left", l.left), ("right", l.right)] {
            let ours = nb.map(|n| (map.lanes[n.lane as usize].name.clone(), n.change_allowed));
            let theirs = r[side]
                .as_array()
                .map(|a| (a[0].as_str().unwrap().to_string(), a[1].as_bool().unwrap()));
            assert_eq!(ours, theirs, "{name} {side}");
        }
        assert_eq!(l.yields, r["yield"].as_bool().unwrap(), "{name} yield");
    }
    println!("worst relative centreline length difference to Lanelet2: {worst_len:.2e}");
    // Same algorithm; what is left is rounding (the reference prints 1 µm).
    assert!(worst_len < 1e-6, "{worst_len}");
}

/// Removing any single line of a fixture gives a map or a typed error, never a panic, in both
/// strict and tolerant mode; strict errors name the file.
#[test]
fn every_one_line_deletion_is_handled() {
    for file in ["junction.osm", "multiway.osm"] {
        let path = data(file);
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let mut errors = 0;
        for i in 0..lines.len() {
            let cut: String = lines
                .iter()
                .enumerate()
                .filter(|&(k, _)| k != i)
                .map(|(_, l)| format!("{l}\n"))
                .collect();
            for tolerant in [false, true] {
                let opts = Lanelet2Options {
                    tolerant,
                    ..Default::default()
                };
                match parse_lanelet2(&cut, &path, ORIGIN, &opts) {
                    Ok((map, _)) => assert!(map.lanes.iter().all(|l| l.centreline.points.len() >= 2)),
                    Err(e) => {
                        errors += 1;
                        assert!(e.to_string().starts_with(&path.display().to_string()), "{e}");
                    }
                }
            }
        }
        assert!(errors > 0, "{file}: some deletions must break the file");
    }
}

#[test]
fn an_origin_far_from_the_map_is_a_problem_with_a_hint() {
    let path = data("junction.osm");
    let (_, report) = load_lanelet2_with(&path, ORIGIN, &Lanelet2Options::default()).unwrap();
    assert!(
        !report.problems.iter().any(|p| p.contains("from the origin")),
        "{:?}",
        report.problems
    );
    // The origin with lat and lon swapped: thousands of km away.
    let swapped = [ORIGIN[1], ORIGIN[0]];
    let (_, report) = load_lanelet2_with(&path, swapped, &Lanelet2Options::default()).unwrap();
    let p = report
        .problems
        .iter()
        .find(|p| p.contains("from the origin"))
        .unwrap_or_else(|| panic!("{:?}", report.problems));
    assert!(
        p.contains("km (median) from the origin 8.4, 49") && p.contains("lat,lon in that order"),
        "{p}"
    );
    // 0.3° away (about 33 km): still a problem; 0.1° (11 km): not.
    let (_, report) =
        load_lanelet2_with(&path, [ORIGIN[0] + 0.3, ORIGIN[1]], &Lanelet2Options::default()).unwrap();
    assert!(report.problems.iter().any(|p| p.contains("from the origin")));
    let (_, report) =
        load_lanelet2_with(&path, [ORIGIN[0] + 0.1, ORIGIN[1]], &Lanelet2Options::default()).unwrap();
    assert!(!report.problems.iter().any(|p| p.contains("from the origin")));
}

#[test]
fn map_info_lists_the_loaders_problems_with_the_maps() {
    let Some(shared) = grit_sumo::util::shared_dir() else {
        println!("SKIPPED: ../shared is not present (Lanelet2 example map)");
        return;
    };
    let path = shared.join("fixtures/lanelet2/mapping_example.osm");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["map", "info"])
        .arg(&path)
        .args(["--origin", "49,8.4"])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}{}", String::from_utf8_lossy(&o.stderr));
    // One problem of the loader (the speed limit without a sign) and six disconnected lanes,
    // in one list after the loader's facts.
    let problems = out.find("problems:         7\n").expect("7 problems");
    assert!(
        out.find("Lanelet2:         UTM zone 32").unwrap() < problems,
        "{out}"
    );
    let list = &out[problems..];
    assert!(
        list.contains("\n  regulatory_element 45390: speed_limit"),
        "{out}"
    );
    assert_eq!(list.matches("\n  disconnected: ").count(), 6, "{out}");
}

#[test]
fn a_lanelet_whose_borders_coincide_is_named_as_degenerate() {
    // Lanelet -10 with its left border also as its right one (the same way, another way
    // through the same nodes, or another way through other nodes at the same places): zero
    // width, named with its line among the loader's problems; the map still loads.
    let text = std::fs::read_to_string(data("junction.osm")).unwrap();
    let member = "<member type='way' ref='-111' role='right'/>";
    assert!(text.contains(member));
    let right = |way: &str| member.replace("-111", way);
    let extra = "  <node id='-1001' lat='48.99999715495' lon='8.39945315258'/>\n  \
                 <node id='-1002' lat='48.99999928898' lon='8.39986328814'/>\n  \
                 <way id='-1101'><nd ref='-1'/><nd ref='-2'/><tag k='type' v='line_thin'/></way>\n  \
                 <way id='-1102'><nd ref='-1001'/><nd ref='-1002'/><tag k='type' v='line_thin'/></way>\n  \
                 <relation id='-10'>";
    let with_ways = text.replacen("  <relation id='-10'>", extra, 1);
    let cases = [
        (
            text.replacen(member, &right("-101"), 1),
            "lanelet -10 (line 77): degenerate: its left and right borders are the same (way \
             -101), so it has zero width",
        ),
        (
            with_ways.replacen(member, &right("-1101"), 1),
            "lanelet -10 (line 81): degenerate: its left border (way -101) and its right border \
             (way -1101) run through the same nodes, so it has zero width",
        ),
        (
            with_ways.replacen(member, &right("-1102"), 1),
            "lanelet -10 (line 81): degenerate: narrower than 0.01 m (0.0000 m): its left and \
             right borders coincide",
        ),
    ];
    for (osm, want) in cases {
        let (map, report) = grit_sumo::map::lanelet2::parse_lanelet2(
            &osm,
            Path::new("s.osm"),
            ORIGIN,
            &Lanelet2Options::default(),
        )
        .unwrap();
        assert!(map.lanes[idx(&map, "-10") as usize].width < 0.01);
        let found: Vec<&String> = report
            .problems
            .iter()
            .filter(|p| p.contains("degenerate"))
            .collect();
        assert_eq!(found.len(), 1, "{:?}", report.problems);
        assert!(found[0].starts_with(want), "{want}\nnot in {:?}", report.problems);
    }
    // The map as it is has none.
    let (_, report) = grit_sumo::map::lanelet2::parse_lanelet2(
        &text,
        Path::new("j.osm"),
        ORIGIN,
        &Lanelet2Options::default(),
    )
    .unwrap();
    assert!(
        !report.problems.iter().any(|p| p.contains("degenerate")),
        "{:?}",
        report.problems
    );
    // `grit map info` lists it with the map's own problems.
    let dir = tempfile::tempdir().unwrap();
    let s = dir.path().join("s.osm");
    std::fs::write(&s, text.replacen(member, &right("-101"), 1)).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["map", "info"])
        .arg(&s)
        .args(["--origin", "49,8.4"])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let list = &out[out.find("problems:         3\n").expect("3 problems")..];
    assert!(
        list.contains("\n  lanelet -10 (line 77): degenerate: its left and right borders are the same")
            && list.contains("\n  disconnected: lane -10:"),
        "{out}"
    );
}

/// A node, way or relation without an `id`, or with one that is no integer, is an error
/// naming the element's kind and line; the text may begin with a blank line (line 1).
#[test]
fn elements_without_a_valid_id_are_named_by_kind_and_line() {
    let text = std::fs::read_to_string(data("junction.osm")).unwrap();
    // Without the XML declaration (which must come first), behind a blank line: every element
    // stays on its line.
    let text = format!("\n{}", &text[text.find('\n').unwrap() + 1..]);
    let path = Path::new("ids.osm");
    let line_of = |needle: &str| text[..text.find(needle).unwrap()].matches('\n').count() + 1;
    for (start, element) in [
        ("<node id='-2' ", "node"),
        ("<way id='-102'>", "way"),
        ("<relation id='-10'>", "relation"),
    ] {
        let line = line_of(start);
        let without = start.replace(
            &start[start.find(" id=").unwrap()..start.rfind('\'').unwrap() + 1],
            "",
        );
        let not_int = start.replace(start.split('\'').nth(1).unwrap(), "x1");
        for (edited, id, message) in [
            (
                without,
                format!("(line {line})"),
                "has no `id` attribute".to_string(),
            ),
            (
                not_int,
                "x1".to_string(),
                format!("id is not an integer (line {line})"),
            ),
        ] {
            let t = text.replacen(start, &edited, 1);
            assert_ne!(t, text);
            let err = parse_lanelet2(&t, path, ORIGIN, &Lanelet2Options::default()).unwrap_err();
            match &err {
                MapError::Invalid {
                    element: e,
                    id: i,
                    message: m,
                    ..
                } => assert_eq!(
                    (*e, i.as_str(), m.as_str()),
                    (element, id.as_str(), message.as_str())
                ),
                other => panic!("{start} → {edited}: {other:?}"),
            }
        }
    }
    // The text itself loads: the blank line is no fault.
    parse_lanelet2(&text, path, ORIGIN, &Lanelet2Options::default()).unwrap();
}

/// The report counts the `<node>`, `<way>` and `<relation>` elements that are not deleted,
/// and names the file, the origin and the origin's UTM zone (8.4° E is in zone 32: 6° zones
/// from 180° W).
#[test]
fn the_report_counts_the_elements_read() {
    let text = std::fs::read_to_string(data("junction.osm")).unwrap();
    let (_, report) = parse_lanelet2(
        &text,
        Path::new("junction.osm"),
        ORIGIN,
        &Lanelet2Options::default(),
    )
    .unwrap();
    // The file has 37 <node>s, one of them action='delete', 25 <way>s and 15 <relation>s.
    assert_eq!(
        (
            report.nodes,
            report.ways,
            report.relations,
            report.deleted_elements
        ),
        (36, 25, 15, 1)
    );
    assert_eq!(report.utm_zone, 32);
    assert_eq!(
        (report.path.as_path(), report.origin),
        (Path::new("junction.osm"), ORIGIN)
    );
}

/// The far-origin hint gives the median distance in km: an origin 0.3° of latitude north of
/// the map (0.3 · 111.2 km ≈ 33.4 km along the meridian at 49° N) says 33 km.
#[test]
fn the_far_origin_hint_gives_the_distance_in_km() {
    let (_, report) = load_lanelet2_with(
        &data("junction.osm"),
        [ORIGIN[0] + 0.3, ORIGIN[1]],
        &Lanelet2Options::default(),
    )
    .unwrap();
    assert!(
        report
            .problems
            .iter()
            .any(|p| p.contains("lie 33 km (median) from the origin 49.3, 8.4")),
        "{:?}",
        report.problems
    );
}

/// A Lanelet2 map in local metres (east, north from [`ORIGIN`], converted with the local
/// degree lengths): `nodes` (id, x, y), `ways` (id, node ids, `line_thin` solid) and one-way
/// road lanelets (id, left way, right way).
fn metric_osm(nodes: &[(i64, f64, f64)], ways: &[(i64, &[i64])], lanelets: &[(i64, i64, i64)]) -> String {
    let lat_m = 111_229.0;
    let lon_m = 111_229.0 * ORIGIN[0].to_radians().cos();
    let mut t = String::from("<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6'>\n");
    for &(id, x, y) in nodes {
        t += &format!(
            "  <node id='{id}' lat='{:.11}' lon='{:.11}'/>\n",
            ORIGIN[0] + y / lat_m,
            ORIGIN[1] + x / lon_m
        );
    }
    for (id, nds) in ways {
        t += &format!("  <way id='{id}'>");
        for n in *nds {
            t += &format!("<nd ref='{n}'/>");
        }
        t += "<tag k='type' v='line_thin'/><tag k='subtype' v='solid'/></way>\n";
    }
    for &(id, left, right) in lanelets {
        t += &format!(
            "  <relation id='{id}'><member type='way' ref='{left}' role='left'/>\
             <member type='way' ref='{right}' role='right'/><tag k='type' v='lanelet'/>\
             <tag k='subtype' v='road'/><tag k='location' v='urban'/><tag k='one_way' v='yes'/></relation>\n"
        );
    }
    t + "</osm>\n"
}

/// Without virtual lines or a right-of-way element, a lanelet is in the junction when it
/// starts at a split *and* ends at a merge: the two branches after a split are not, until
/// they merge again.
#[test]
fn a_lanelet_is_in_the_junction_when_it_starts_at_a_split_and_ends_at_a_merge() {
    // -1 runs east (x 0..20, y 0..3.5) and splits into -2 (straight on to x 40) and -3
    // (bending south of it to x 40 again); with -4 (x 40..60) both end at a merge.
    let nodes = [
        (-11, 0.0, 0.0),
        (-12, 20.0, 0.0),
        (-13, 40.0, 0.0),
        (-14, 60.0, 0.0),
        (-21, 0.0, 3.5),
        (-22, 20.0, 3.5),
        (-23, 40.0, 3.5),
        (-24, 60.0, 3.5),
        (-31, 30.0, -8.0),
        (-32, 30.0, -4.5),
    ];
    let ways: [(i64, &[i64]); 8] = [
        (-101, &[-21, -22]),
        (-102, &[-11, -12]),
        (-103, &[-22, -23]),
        (-104, &[-12, -13]),
        (-105, &[-22, -32, -23]),
        (-106, &[-12, -31, -13]),
        (-107, &[-23, -24]),
        (-108, &[-13, -14]),
    ];
    let branches = [(-1, -101, -102), (-2, -103, -104), (-3, -105, -106)];
    let load = |lanelets: &[(i64, i64, i64)]| {
        let text = metric_osm(&nodes, &ways, lanelets);
        parse_lanelet2(&text, Path::new("split.osm"), ORIGIN, &Lanelet2Options::default())
            .unwrap()
            .0
    };
    let in_junction = |map: &LaneMap| -> Vec<(String, bool)> {
        let mut v: Vec<(String, bool)> = map
            .lanes
            .iter()
            .map(|l| (l.name.clone(), l.in_junction))
            .collect();
        v.sort();
        v
    };
    let split = load(&branches);
    assert_eq!(
        names(&split, &split.lanes[idx(&split, "-1") as usize].successors),
        ["-2", "-3"]
    );
    assert_eq!(
        in_junction(&split),
        [("-1", false), ("-2", false), ("-3", false)].map(|(n, j)| (n.to_string(), j))
    );
    let merged = load(&[branches[0], branches[1], branches[2], (-4, -107, -108)]);
    assert_eq!(merged.lanes[idx(&merged, "-4") as usize].predecessors.len(), 2);
    assert_eq!(
        in_junction(&merged),
        [("-1", false), ("-2", true), ("-3", true), ("-4", false)].map(|(n, j)| (n.to_string(), j))
    );
}

/// A speed-limit element reads its sign from the ways it `refers` to, and only from those: the
/// same sign way as its `ref_line` gives no limit (the lanelet keeps its default, and the
/// element is named as unreadable).
#[test]
fn a_speed_limit_reads_only_the_ways_it_refers_to() {
    let text = std::fs::read_to_string(data("junction.osm")).unwrap();
    let refers = "<member type='way' ref='-171' role='refers'/>";
    assert_eq!(text.matches(refers).count(), 1);
    let load =
        |t: &str| parse_lanelet2(t, Path::new("junction.osm"), ORIGIN, &Lanelet2Options::default()).unwrap();
    let speed = |map: &LaneMap| map.lanes[idx(map, "-30") as usize].speed_limit.unwrap();
    let (map, report) = load(&text);
    assert!((speed(&map) - 30.0 / 3.6).abs() < 1e-9);
    assert!(!report.problems.iter().any(|p| p.contains("speed_limit")));
    let (map, report) = load(&text.replace(refers, "<member type='way' ref='-171' role='ref_line'/>"));
    assert!((speed(&map) - 50.0 / 3.6).abs() < 1e-9, "the urban default");
    assert!(
        report
            .problems
            .iter()
            .any(|p| p.contains("regulatory_element -201: speed_limit without a readable traffic sign")),
        "{:?}",
        report.problems
    );
}

/// [`metric_osm`] with way `way` tagged `type=ty`, `subtype=sub` instead of a thin solid line.
fn retag(text: &str, way: i64, ty: &str, sub: &str) -> String {
    let start = format!("  <way id='{way}'>");
    let solid = "<tag k='type' v='line_thin'/><tag k='subtype' v='solid'/>";
    let new = format!("<tag k='type' v='{ty}'/><tag k='subtype' v='{sub}'/>");
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with(&start) {
                l.replace(solid, &new)
            } else {
                l.to_string()
            }
        })
        .collect();
    assert_ne!(out.join("\n"), text.trim_end(), "way {way} not found");
    out.join("\n") + "\n"
}

/// A border of several ways has the marking that covers most of its length (summed over its
/// ways), and a lanelet with more than one way on either side is one Lanelet2's loader cannot
/// use.
#[test]
fn a_multi_way_border_has_the_marking_of_most_of_its_length() {
    // Four separate lanelets along x, 3.5 m wide, each at its own y (0, 20, 40, 60).
    let mut nodes = Vec::new();
    let mut ways: Vec<(i64, Vec<i64>)> = Vec::new();
    // Lanelet k: the left border's way lengths and the right border's.
    let plans: [(&[f64], &[f64]); 4] = [
        (&[1.5, 2.5, 1.5], &[5.5]),
        (&[1.0, 3.0], &[3.0, 1.0]),
        (&[4.0], &[4.0]),
        (&[4.0], &[1.0, 3.0]),
    ];
    let mut lanelets = Vec::new();
    for (k, (left, right)) in plans.iter().enumerate() {
        let y0 = 20.0 * k as f64;
        let mut border = |pieces: &[f64], y: f64, base: i64| -> Vec<i64> {
            let mut x = 0.0;
            let mut ids = vec![base];
            nodes.push((base, x, y));
            for (i, len) in pieces.iter().enumerate() {
                x += len;
                let id = base + 1 + i as i64;
                nodes.push((id, x, y));
                ids.push(id);
            }
            let mut way_ids = Vec::new();
            for i in 0..pieces.len() {
                let w = base * 10 + i as i64;
                ways.push((w, vec![ids[i], ids[i + 1]]));
                way_ids.push(w);
            }
            way_ids
        };
        let l = border(left, y0 + 3.5, -(1000 + 100 * k as i64));
        let r = border(right, y0, -(1050 + 100 * k as i64));
        lanelets.push((l, r));
    }
    // Solid and dashed alternate along every border, starting with solid.
    let way_refs: Vec<(i64, &[i64])> = ways.iter().map(|(w, n)| (*w, &n[..])).collect();
    let mut rels = String::new();
    for (k, (l, r)) in lanelets.iter().enumerate() {
        let id = -(k as i64 + 1);
        rels += &format!("  <relation id='{id}'>");
        for w in l {
            rels += &format!("<member type='way' ref='{w}' role='left'/>");
        }
        for w in r {
            rels += &format!("<member type='way' ref='{w}' role='right'/>");
        }
        rels += "<tag k='type' v='lanelet'/><tag k='subtype' v='road'/><tag k='location' v='urban'/>\
                 <tag k='one_way' v='yes'/></relation>\n";
    }
    let mut text = metric_osm(&nodes, &way_refs, &[]).replace("</osm>\n", &(rels + "</osm>\n"));
    for (l, r) in &lanelets {
        for side in [l, r] {
            for (i, w) in side.iter().enumerate() {
                if i % 2 == 1 {
                    text = retag(&text, *w, "line_thin", "dashed");
                }
            }
        }
    }
    let (map, report) = parse_lanelet2(
        &text,
        Path::new("markings.osm"),
        ORIGIN,
        &Lanelet2Options::default(),
    )
    .unwrap();
    let marks = |n: &str| {
        let l = &map.lanes[idx(&map, n) as usize];
        (l.left_marking, l.right_marking)
    };
    // Left: solid 1.5 + 1.5 = 3 m against dashed 2.5 m: solid (by the sum: neither solid way
    // alone is longer than the dashed one). Right: one solid way.
    assert_eq!(marks("-1"), (Marking::Solid, Marking::Solid));
    // Left: solid 1 m then dashed 3 m: dashed, though solid comes first. Right: solid 3 m then
    // dashed 1 m: solid, though dashed comes last.
    assert_eq!(marks("-2"), (Marking::Dashed, Marking::Solid));
    // One solid way a side.
    assert_eq!(marks("-3"), (Marking::Solid, Marking::Solid));
    // Right: solid 1 m then dashed 3 m.
    assert_eq!(marks("-4"), (Marking::Solid, Marking::Dashed));
    // More than one way on the left only (-1), on both sides (-2), on the right only (-4).
    assert_eq!(report.unusable_in_lanelet2, ["-1", "-2", "-4"]);
}

/// A lanelet between two virtual lines is in the junction, even with no right-of-way element
/// and no split or merge around it; one virtual line is not enough.
#[test]
fn a_lanelet_between_virtual_lines_is_in_the_junction() {
    // -1, -2, -3 in a row along x (10 m each); -2's borders are virtual, and -3's left one.
    let nodes = [
        (-11, 0.0, 0.0),
        (-12, 10.0, 0.0),
        (-13, 20.0, 0.0),
        (-14, 30.0, 0.0),
        (-21, 0.0, 3.5),
        (-22, 10.0, 3.5),
        (-23, 20.0, 3.5),
        (-24, 30.0, 3.5),
    ];
    let ways: [(i64, &[i64]); 6] = [
        (-101, &[-21, -22]),
        (-102, &[-11, -12]),
        (-103, &[-22, -23]),
        (-104, &[-12, -13]),
        (-105, &[-23, -24]),
        (-106, &[-13, -14]),
    ];
    let text = metric_osm(
        &nodes,
        &ways,
        &[(-1, -101, -102), (-2, -103, -104), (-3, -105, -106)],
    );
    let text = retag(&text, -103, "virtual", "");
    let text = retag(&text, -104, "virtual", "");
    let text = retag(&text, -105, "virtual", "");
    let (map, _) = parse_lanelet2(
        &text,
        Path::new("virtual.osm"),
        ORIGIN,
        &Lanelet2Options::default(),
    )
    .unwrap();
    let lane = |n: &str| &map.lanes[idx(&map, n) as usize];
    assert_eq!(names(&map, &lane("-2").successors), ["-3"]);
    assert!(map.meta.right_of_way.is_empty());
    assert_eq!(
        (lane("-2").left_marking, lane("-2").right_marking),
        (Marking::Virtual, Marking::Virtual)
    );
    assert!(lane("-2").in_junction);
    assert_eq!(lane("-3").left_marking, Marking::Virtual);
    assert!(!lane("-1").in_junction && !lane("-3").in_junction);
}
