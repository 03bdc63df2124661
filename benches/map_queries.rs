//! Per-vehicle query cost on a four-goal crossroad: candidate lanes, projection, and the cached
//! route and path length to every goal (issue 3 target: < 5 µs per vehicle).
//! Run: `cargo bench --bench map_queries`.

#[path = "../tests/support/handmaps.rs"]
mod handmaps;

use grit_sumo::goals::reachable_goals;
use grit_sumo::map::{Point, PreparedMap};
use std::f64::consts::PI;

fn main() {
    divan::main();
}

fn prepared() -> PreparedMap {
    let (map, goals) = handmaps::crossroad();
    PreparedMap::new(map, &goals).unwrap()
}

/// Poses of vehicles on every approach (r = 45, 30, 15, 9) and inside the junction.
fn poses() -> Vec<(Point, f64)> {
    let mut v = Vec::new();
    for k in 0..4 {
        let a = k as f64 * PI / 2.0;
        for r in [45.0, 30.0, 15.0, 9.0] {
            v.push((
                Point::new(r * a.cos() - 1.6 * a.sin(), r * a.sin() + 1.6 * a.cos()),
                a + PI,
            ));
        }
        v.push((
            Point::new(5.0 * a.cos() - 1.6 * a.sin(), 5.0 * a.sin() + 1.6 * a.cos()),
            a + PI,
        ));
    }
    v
}

#[divan::bench]
fn prepare_map(b: divan::Bencher) {
    let (map, goals) = handmaps::crossroad();
    b.bench(|| PreparedMap::new(divan::black_box(map.clone()), &goals).unwrap());
}

#[divan::bench]
fn candidate_lanes(b: divan::Bencher) {
    let pm = prepared();
    let poses = poses();
    let mut out = Vec::new();
    b.counter(divan::counter::ItemsCount::new(poses.len()))
        .bench_local(|| {
            for (p, h) in &poses {
                pm.candidate_lanes_into(divan::black_box(p), *h, &mut out);
                divan::black_box(&out);
            }
        });
}

#[divan::bench]
fn projection(b: divan::Bencher) {
    let pm = prepared();
    let poses = poses();
    b.counter(divan::counter::ItemsCount::new(poses.len()))
        .bench_local(|| {
            for (p, _) in &poses {
                divan::black_box(pm.project(divan::black_box(3), p));
            }
        });
}

/// Everything GRIT asks of the map per vehicle and step: candidate lanes (with projections),
/// per goal the best candidate with a cached route, its path length and in-correct-lane.
#[divan::bench]
fn per_vehicle_all_goals(b: divan::Bencher) {
    let pm = prepared();
    let poses = poses();
    let mut out = Vec::new();
    b.counter(divan::counter::ItemsCount::new(poses.len()))
        .bench_local(|| {
            let mut acc = 0.0;
            for (p, h) in &poses {
                pm.candidate_lanes_into(divan::black_box(p), *h, &mut out);
                for g in 0..pm.num_goals() {
                    if let Some((c, gr)) = out.iter().find_map(|c| pm.route(c.lane, g).map(|gr| (c, gr))) {
                        acc += gr.path_length(c.projection.s);
                        acc += gr.in_correct_lane as u8 as f64;
                    }
                }
            }
            divan::black_box(acc)
        });
}

/// The same through the public `reachable_goals` (with goal types).
#[divan::bench]
fn reachable_goals_per_vehicle(b: divan::Bencher) {
    let pm = prepared();
    let states: Vec<_> = poses()
        .into_iter()
        .map(|(p, h)| grit_sumo::data::AgentState {
            frame: 0,
            x: p.x,
            y: p.y,
            heading: grit_sumo::map::query::wrap_angle(h),
            vx: 0.0,
            vy: 0.0,
            ax: 0.0,
            ay: 0.0,
            v_lon: 5.0,
            v_lat: 0.0,
            a_lon: 0.0,
            a_lat: 0.0,
        })
        .collect();
    b.counter(divan::counter::ItemsCount::new(states.len()))
        .bench_local(|| {
            for s in &states {
                divan::black_box(reachable_goals(&pm, divan::black_box(s), s));
            }
        });
}
