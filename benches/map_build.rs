//! Cost of building lane maps from SUMO nets: parsing plus the per-map precomputation
//! (conflicts), on the test fixtures and, when the SUMO wheel is present, on one of its larger
//! example nets. Run with `cargo bench --bench map_build`.

use grit_sumo::map::{conflicts, load_sumo_net};
use std::path::{Path, PathBuf};

fn main() {
    divan::main();
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/map")
        .join(name)
        .join(format!("{name}.net.xml"))
}

/// Load (parse + `LaneMap::new`, conflicts included) of each fixture.
#[divan::bench(args = ["t_junction", "crossroad", "roundabout", "lefthand"])]
fn load_fixture(bencher: divan::Bencher, name: &str) {
    let path = fixture(name);
    bencher.bench(|| load_sumo_net(divan::black_box(&path)).unwrap());
}

/// Conflicts alone on the crossroad.
#[divan::bench]
fn conflicts_crossroad(bencher: divan::Bencher) {
    let map = load_sumo_net(&fixture("crossroad")).unwrap();
    bencher.bench(|| conflicts::compute(divan::black_box(&map.lanes)));
}

/// A city-sized net from the SUMO wheel (6148 lanes), if present.
#[divan::bench(sample_count = 5)]
fn load_city_net(bencher: divan::Bencher) {
    let path = std::env::var("HOME")
        .map(|h| {
            PathBuf::from(h).join(".cache/grit-sumo/eclipse-sumo-1.28.0/sumo/tools/game/DRT/osm.net.xml")
        })
        .ok()
        .filter(|p| p.is_file());
    let Some(path) = path else {
        eprintln!("SKIP load_city_net: SUMO wheel example net not found");
        return;
    };
    bencher.bench(|| load_sumo_net(divan::black_box(&path)).unwrap());
}
