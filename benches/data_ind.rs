//! Reading and writing an inD recording of real size (400 tracks × 500 frames = 200 000 rows,
//! about the size of inD recording 00), against reading the same bytes from disk as a baseline.
//!
//! Run: `cargo bench --bench data_ind`.

use grit_sumo::data::ind::{file_names, read_recording, write_recording};
use grit_sumo::data::{AgentClass, AgentState, Recording, RecordingMeta, Track};
use std::path::PathBuf;
use std::sync::OnceLock;

const TRACKS: u32 = 400;
const FRAMES: u32 = 500;

fn recording() -> Recording {
    let tracks = (0..TRACKS)
        .map(|id| {
            let initial = id * 40;
            Track {
                id,
                class: if id % 10 == 0 {
                    AgentClass::Pedestrian
                } else {
                    AgentClass::Car
                },
                width: 1.8,
                length: 4.6,
                initial_frame: initial,
                states: (0..FRAMES)
                    .map(|k| {
                        let t = k as f64 * 0.04;
                        let h = ((id as f64 * 0.37 + t * 0.2) % 6.0) - 3.0;
                        AgentState {
                            frame: initial + k,
                            x: 20.0 + id as f64 * 0.1 + 8.3 * t,
                            y: -60.0 + 1.7 * t,
                            heading: h,
                            vx: 8.3 * h.cos(),
                            vy: 8.3 * h.sin(),
                            ax: 0.12345,
                            ay: -0.54321,
                            v_lon: 8.3,
                            v_lat: 0.01,
                            a_lon: 0.2,
                            a_lat: -0.03,
                        }
                    })
                    .collect(),
            }
        })
        .collect();
    Recording {
        meta: RecordingMeta {
            id: 0,
            location_id: 4,
            frame_rate: 25.0,
            speed_limit: 13.88889,
            weekday: "wednesday".into(),
            start_time: 16.0,
            duration: (TRACKS * 40 + FRAMES) as f64 / 25.0,
            lat_location: 50.78505,
            lon_location: 6.1307,
            x_utm_origin: 297631.3187,
            y_utm_origin: 5629917.34465,
            ortho_px_to_meter: 0.0126999352667008,
        },
        tracks,
    }
}

fn dir() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("data_ind_bench");
        write_recording(&p, &recording()).unwrap();
        let bytes = std::fs::metadata(p.join(&file_names(0)[0])).unwrap().len();
        println!(
            "00_tracks.csv: {} rows, {:.1} MB",
            TRACKS * FRAMES,
            bytes as f64 / 1e6
        );
        p
    })
}

fn main() {
    divan::main();
}

/// Baseline: the three files' bytes read from disk (page cache), no parsing.
#[divan::bench(sample_count = 10)]
fn read_bytes_baseline() -> usize {
    file_names(0)
        .iter()
        .map(|n| std::fs::read(dir().join(n)).unwrap().len())
        .sum()
}

/// Baseline: the `csv` crate iterating the tracks file and parsing every field as f64 (what
/// any reader must do at least), without checks or conversion.
#[divan::bench(sample_count = 10)]
fn csv_parse_only_baseline() -> f64 {
    let bytes = std::fs::read(dir().join(&file_names(0)[0])).unwrap();
    let mut r = csv::Reader::from_reader(&bytes[..]);
    let mut rec = csv::ByteRecord::new();
    let mut sum = 0.0;
    while r.read_byte_record(&mut rec).unwrap() {
        for f in rec.iter() {
            sum += std::str::from_utf8(f).unwrap().parse::<f64>().unwrap();
        }
    }
    sum
}

/// Full read with parsing, heading conversion and consistency checks.
#[divan::bench(sample_count = 10)]
fn read_recording_200k_rows() -> usize {
    read_recording(dir(), 0).unwrap().tracks.len()
}

/// Full write (formatting, three atomic files).
#[divan::bench(sample_count = 10)]
fn write_recording_200k_rows(bencher: divan::Bencher) {
    let rec = recording();
    let out = tempfile::tempdir().unwrap();
    bencher.bench_local(|| write_recording(out.path(), &rec).unwrap());
}
