//! inD/rounD reader and writer on hand-written fixtures (tests/data/ind/).

use grit_sumo::data::ind::{heading_from_degrees, list_recordings, read_recording, write_recording};
use grit_sumo::data::{AgentClass, AgentState, DataError, Recording, RecordingMeta, Track};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ind")
}

fn ind_dir() -> PathBuf {
    fixtures().join("inD-dataset-v1.0/data")
}

fn round_dir() -> PathBuf {
    fixtures().join("rounD-dataset/data")
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn reads_ind_fixture_crlf_fixed_decimals() {
    let rec = read_recording(&ind_dir(), 30).unwrap();
    let m = &rec.meta;
    assert_eq!(m.id, 30);
    assert_eq!(m.location_id, 3);
    assert_eq!(m.frame_rate, 25.0);
    assert_eq!(m.speed_limit, 13.88889);
    assert_eq!(m.weekday, "thursday");
    assert_eq!(m.duration, 0.2);
    // Last column of a CRLF file: no '\r' left in the number.
    assert_eq!(m.ortho_px_to_meter, 0.0126999352667008);
    assert_eq!(m.x_utm_origin, 302237.09);

    let ids: Vec<u32> = rec.tracks.iter().map(|t| t.id).collect();
    assert_eq!(ids, vec![0, 1, 2, 3, 4]);
    let classes: Vec<AgentClass> = rec.tracks.iter().map(|t| t.class).collect();
    assert_eq!(
        classes,
        vec![
            AgentClass::Car,
            AgentClass::Car,
            AgentClass::Pedestrian,
            AgentClass::Bicycle,
            AgentClass::TruckBus
        ]
    );
    // Pedestrians and bicycles have zero size in inD.
    assert_eq!((rec.tracks[2].width, rec.tracks[2].length), (0.0, 0.0));
    assert_eq!((rec.tracks[3].width, rec.tracks[3].length), (0.0, 0.0));
    assert_eq!((rec.tracks[4].width, rec.tracks[4].length), (2.55, 11.2));

    // The parked car moves 1.4 mm; the moving car does not count as parked.
    assert!(rec.tracks[1].is_parked());
    assert!(!rec.tracks[0].is_parked());

    let t0 = &rec.tracks[0];
    assert_eq!(t0.initial_frame, 0);
    assert_eq!(t0.final_frame(), 3);
    assert_eq!(t0.states.len(), 4);
    let s = t0.at(1).unwrap();
    assert_eq!(s.frame, 1);
    assert_eq!((s.x, s.y), (10.4, -5.00349));
    assert_eq!((s.vx, s.vy, s.ax, s.ay), (10.02, -0.08744, 0.5, 0.0));
    assert_eq!((s.v_lon, s.v_lat, s.a_lon, s.a_lat), (10.02, 0.0, 0.5, 0.0));
    // 359.5° → −0.5° in radians; 0.5° stays; 180° → π (not −π).
    assert!(close(t0.states[0].heading, -0.5f64.to_radians(), 1e-12));
    assert!(close(t0.states[2].heading, 0.5f64.to_radians(), 1e-12));
    assert_eq!(t0.states[3].heading, PI);
    // Signed longitudinal speed and acceleration are kept (reversing).
    assert_eq!(t0.states[3].v_lon, -10.06);
    assert_eq!(t0.states[3].a_lon, -0.5);
    // 270° → −π/2, 225° → −3π/4.
    assert!(close(rec.tracks[1].states[0].heading, -PI / 2.0, 1e-12));
    assert!(close(rec.tracks[3].states[0].heading, -3.0 * PI / 4.0, 1e-12));
    // Pedestrian starting at frame 1.
    assert_eq!(rec.tracks[2].initial_frame, 1);
    assert!(rec.tracks[2].at(0).is_none());
    assert_eq!(rec.tracks[2].at(3).unwrap().y, -29.90384);
    // 25 Hz × 0.2 s → frames 0..=5.
    assert_eq!(rec.meta.num_frames(), 6);
    // A duration claiming more frames than a u32 counts saturates (no overflow).
    let mut huge = rec.meta.clone();
    huge.duration = 1e300;
    assert_eq!(huge.num_frames(), u32::MAX);
    assert_eq!(rec.track(3).unwrap().class, AgentClass::Bicycle);
    assert!(rec.track(5).is_none());
    assert_eq!(rec.last_frame(), Some(4));
}

#[test]
fn reads_round_fixture_variable_precision_reordered_columns() {
    let rec = read_recording(&round_dir(), 2).unwrap();
    assert_eq!(rec.meta.location_id, 0);
    assert_eq!(rec.meta.frame_rate, 25.0);
    assert_eq!(rec.meta.speed_limit, 13.8889);
    assert_eq!(rec.meta.start_time, 8.0);
    let classes: Vec<AgentClass> = rec.tracks.iter().map(|t| t.class).collect();
    assert_eq!(
        classes,
        vec![
            AgentClass::Van,
            AgentClass::Motorcycle,
            AgentClass::Pedestrian,
            AgentClass::Trailer
        ]
    );
    // rounD pedestrians have a size.
    assert_eq!(rec.tracks[2].width, 0.8158);
    // trackId is the first column here: the header is matched by name.
    assert_eq!(rec.tracks[0].states[1].y, -59.676);
    assert_eq!(rec.tracks[0].states[1].v_lon, 8.108);
    assert!(close(
        rec.tracks[0].states[1].heading,
        90.25f64.to_radians(),
        1e-12
    ));
    assert!(close(rec.tracks[1].states[0].heading, -PI / 3.0, 1e-12));
    assert_eq!(rec.tracks[3].states.len(), 4);
}

#[test]
fn heading_wrap_is_in_half_open_interval() {
    for i in 0..36000 {
        let d = i as f64 / 100.0;
        let h = heading_from_degrees(d);
        assert!(h > -PI && h <= PI, "{d} → {h}");
        // Same direction as the input.
        let r = d.to_radians();
        assert!(close(h.cos(), r.cos(), 1e-12) && close(h.sin(), r.sin(), 1e-12));
    }
}

#[test]
fn lists_recordings() {
    assert_eq!(list_recordings(&ind_dir()).unwrap(), vec![30]);
    assert_eq!(list_recordings(&round_dir()).unwrap(), vec![2]);
}

/// Copies the inD fixture to a temporary directory, applying `edit(file name, text)`.
fn edited(edit: impl Fn(&str, String) -> String) -> tempfile::TempDir {
    let tmp = tempfile::tempdir().unwrap();
    for name in ["30_tracks.csv", "30_tracksMeta.csv", "30_recordingMeta.csv"] {
        let text = std::fs::read_to_string(ind_dir().join(name)).unwrap();
        std::fs::write(tmp.path().join(name), edit(name, text)).unwrap();
    }
    tmp
}

/// Replaces line `line` (1-based) of file `file`.
fn replace_line(file: &'static str, line: usize, f: impl Fn(&str) -> String) -> tempfile::TempDir {
    edited(move |name, text| {
        if name != file {
            return text;
        }
        text.split_inclusive('\n')
            .enumerate()
            .map(|(i, l)| {
                if i + 1 == line {
                    let body = l.trim_end_matches(['\r', '\n']);
                    format!("{}\r\n", f(body))
                } else {
                    l.to_string()
                }
            })
            .collect()
    })
}

fn delete_line(file: &'static str, line: usize) -> tempfile::TempDir {
    edited(move |name, text| {
        if name != file {
            return text;
        }
        text.split_inclusive('\n')
            .enumerate()
            .filter(|(i, _)| i + 1 != line)
            .map(|(_, l)| l.to_string())
            .collect()
    })
}

fn set_field(row: &str, idx: usize, value: &str) -> String {
    let mut f: Vec<&str> = row.split(',').collect();
    f[idx] = value;
    f.join(",")
}

/// Asserts a row error in `file` at `line` whose message contains every needle.
fn assert_row_err(err: DataError, file: &str, line: u64, needles: &[&str]) {
    let text = err.to_string();
    match err {
        DataError::Row {
            path,
            line: l,
            message,
            ..
        } => {
            assert!(path.ends_with(file), "{text}");
            assert_eq!(l, line, "{text}");
            for n in needles {
                assert!(message.contains(n), "'{n}' not in: {text}");
            }
        }
        other => panic!("expected a row error, got {other:?}"),
    }
}

#[test]
fn nan_value_is_an_error_with_file_and_line() {
    let d = replace_line("30_tracks.csv", 3, |l| set_field(l, 4, "NaN"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 3, &["xCenter", "non-finite", "NaN"]);
    let d = replace_line("30_tracks.csv", 7, |l| set_field(l, 15, "inf"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 7, &["lonAcceleration", "non-finite"]);
}

#[test]
fn unparsable_number_is_an_error() {
    let d = replace_line("30_tracks.csv", 5, |l| set_field(l, 6, "12,5"));
    // A comma inside a number gives the row an extra field.
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 5, &["row has 18 fields, header has 17"]);
    let d = replace_line("30_tracksMeta.csv", 3, |l| set_field(l, 2, "zero"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracksMeta.csv", 3, &["initialFrame", "'zero'"]);
    let d = replace_line("30_tracksMeta.csv", 3, |l| set_field(l, 2, "0.5"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(
        e,
        "30_tracksMeta.csv",
        3,
        &["initialFrame", "not a non-negative integer"],
    );
}

#[test]
fn integers_accept_both_number_formats() {
    // `initialFrame` written as 0.00000 and `trackId` as 1.00000 (inD fixed format) still parse.
    let d = replace_line("30_tracksMeta.csv", 3, |l| {
        set_field(&set_field(l, 2, "0.00000"), 1, "1.00000")
    });
    let rec = read_recording(d.path(), 30).unwrap();
    assert_eq!(rec.tracks[1].initial_frame, 0);
}

#[test]
fn missing_column_is_an_error_on_the_header() {
    let d = edited(|name, text| {
        if name != "30_tracks.csv" {
            return text;
        }
        // Drop the heading column from every line.
        text.split_inclusive('\n')
            .map(|l| {
                let body = l.trim_end_matches(['\r', '\n']);
                let mut f: Vec<&str> = body.split(',').collect();
                f.remove(6);
                format!("{}\r\n", f.join(","))
            })
            .collect()
    });
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 1, &["missing column 'heading'"]);
}

#[test]
fn missing_value_is_an_error() {
    let d = replace_line("30_tracks.csv", 4, |l| {
        let f: Vec<&str> = l.split(',').collect();
        f[..10].join(",")
    });
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(
        e,
        "30_tracks.csv",
        4,
        &[
            "missing value for column 'yVelocity'",
            "row has 10 fields, header has 17",
        ],
    );
}

#[test]
fn track_absent_from_tracks_meta_is_an_error() {
    let d = replace_line("30_tracks.csv", 17, |l| set_field(l, 1, "9"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 17, &["trackId 9", "30_tracksMeta.csv"]);
}

#[test]
fn inconsistent_num_frames_is_an_error() {
    // numFrames != finalFrame − initialFrame + 1.
    let d = replace_line("30_tracksMeta.csv", 2, |l| set_field(l, 4, "5"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracksMeta.csv", 2, &["numFrames 5", "= 4"]);
}

#[test]
fn rows_per_track_must_equal_num_frames() {
    // Drop the last row of track 1 (line 10): it has 4 rows but numFrames 5.
    let d = delete_line("30_tracks.csv", 10);
    let e = read_recording(d.path(), 30).unwrap_err();
    match e {
        DataError::Inconsistent { path, message } => {
            assert!(path.ends_with("30_tracks.csv"));
            assert!(message.contains("track 1 has 4 rows"), "{message}");
            assert!(message.contains("line 3 says numFrames 5"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // A track in tracksMeta without rows.
    let d = edited(|name, text| {
        if name == "30_tracksMeta.csv" {
            format!("{text}30,5,0,1,2,1.80000,4.30000,car\r\n")
        } else if name == "30_recordingMeta.csv" {
            text.replace(",5,3,2,", ",6,4,2,")
        } else {
            text
        }
    });
    let e = read_recording(d.path(), 30).unwrap_err();
    assert!(e.to_string().contains("track 5 has 0 rows"), "{e}");
}

#[test]
fn a_huge_num_frames_is_an_error_not_an_allocation() {
    // Track 0 claims 2^32 − 1 frames, which a duration of 10^300 s allows: the reader must
    // not reserve room for them (hundreds of gigabytes) but say that the rows are missing.
    let d = edited(|name, text| match name {
        "30_tracksMeta.csv" => text.replace("30,0,0,3,4,", "30,0,0,4294967294,4294967295,"),
        "30_recordingMeta.csv" => text.replace(",0.20000,", ",1e300,"),
        _ => text,
    });
    let e = read_recording(d.path(), 30).unwrap_err();
    match e {
        DataError::Inconsistent { path, message } => {
            assert!(path.ends_with("30_tracks.csv"));
            assert!(message.contains("track 0 has 4 rows"), "{message}");
            assert!(message.contains("line 2 says numFrames 4294967295"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn frames_must_be_contiguous() {
    // Drop the middle row of track 0 (line 3, frame 1).
    let d = delete_line("30_tracks.csv", 3);
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 3, &["track 0", "frame 2, expected 1"]);
}

#[test]
fn track_lifetime_must_match() {
    let d = replace_line("30_tracks.csv", 12, |l| set_field(l, 3, "2"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 12, &["trackLifetime 2", "= 1"]);
}

#[test]
fn interleaved_tracks_are_an_error() {
    // Move track 3's last row after track 4's rows: track 3 resumes after track 4.
    let d = edited(|name, text| {
        if name != "30_tracks.csv" {
            return text;
        }
        let mut lines: Vec<&str> = text.split_inclusive('\n').collect();
        let l = lines.remove(15); // line 16: track 3, frame 4 (its last row)
        lines.push(l);
        lines.concat()
    });
    let e = read_recording(d.path(), 30).unwrap_err();
    assert!(e.to_string().contains("not contiguous"), "{e}");
}

#[test]
fn num_tracks_and_recording_id_are_checked() {
    let d = replace_line("30_recordingMeta.csv", 2, |l| set_field(l, 7, "6"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert!(matches!(e, DataError::Inconsistent { .. }), "{e}");
    assert!(e.to_string().contains("numTracks is 6"), "{e}");
    let d = replace_line("30_tracks.csv", 2, |l| set_field(l, 0, "31"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 2, &["recordingId 31"]);
}

#[test]
fn values_that_do_not_print_are_shown_escaped() {
    // A byte order mark before a number, a NUL inside a class: the message shows them.
    let d = replace_line("30_tracks.csv", 5, |l| set_field(l, 6, "\u{feff}12.5"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(
        e,
        "30_tracks.csv",
        5,
        &["cannot parse '\\u{feff}12.5' as a number"],
    );
    let d = replace_line("30_tracksMeta.csv", 3, |l| set_field(l, 2, "1\u{200b}"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracksMeta.csv", 3, &["'1\\u{200b}' as a number"]);
    let d = replace_line("30_tracksMeta.csv", 4, |l| set_field(l, 7, "car\0"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracksMeta.csv", 4, &["unknown class 'car\\0'"]);
}

#[test]
fn unknown_class_is_an_error() {
    let d = replace_line("30_tracksMeta.csv", 4, |l| set_field(l, 7, "tram"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracksMeta.csv", 4, &["unknown class 'tram'"]);
}

#[test]
fn missing_file_names_the_path() {
    let tmp = tempfile::tempdir().unwrap();
    let e = read_recording(tmp.path(), 7).unwrap_err();
    match e {
        DataError::Io { path, .. } => assert!(path.ends_with("07_recordingMeta.csv")),
        other => panic!("{other:?}"),
    }
}

fn assert_round_trip(a: &Recording, b: &Recording) {
    assert_eq!(a.meta.id, b.meta.id);
    assert_eq!(a.meta.location_id, b.meta.location_id);
    assert!(close(a.meta.frame_rate, b.meta.frame_rate, 5e-6));
    assert!(close(a.meta.duration, b.meta.duration, 5e-6));
    assert_eq!(a.meta.ortho_px_to_meter, b.meta.ortho_px_to_meter);
    assert_eq!(a.tracks.len(), b.tracks.len());
    for (ta, tb) in a.tracks.iter().zip(&b.tracks) {
        assert_eq!(
            (ta.id, ta.class, ta.initial_frame),
            (tb.id, tb.class, tb.initial_frame)
        );
        assert!(close(ta.width, tb.width, 5e-6) && close(ta.length, tb.length, 5e-6));
        assert_eq!(ta.states.len(), tb.states.len());
        for (sa, sb) in ta.states.iter().zip(&tb.states) {
            assert_eq!(sa.frame, sb.frame);
            let pairs = [
                (sa.x, sb.x),
                (sa.y, sb.y),
                (sa.vx, sb.vx),
                (sa.vy, sb.vy),
                (sa.ax, sb.ax),
                (sa.ay, sb.ay),
                (sa.v_lon, sb.v_lon),
                (sa.v_lat, sb.v_lat),
                (sa.a_lon, sb.a_lon),
                (sa.a_lat, sb.a_lat),
            ];
            for (p, q) in pairs {
                assert!(close(p, q, 5e-6 + 1e-12), "{p} vs {q}");
            }
            // Heading printed in degrees with 5 decimals: within 5e-6° after wrapping.
            let dh = (sa.heading - sb.heading + PI).rem_euclid(2.0 * PI) - PI;
            assert!(
                dh.abs() <= 5e-6f64.to_radians() + 1e-12,
                "{} vs {}",
                sa.heading,
                sb.heading
            );
            assert!(sb.heading > -PI && sb.heading <= PI);
        }
    }
}

#[test]
fn fixture_round_trip_and_ind_layout() {
    let rec = read_recording(&ind_dir(), 30).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    write_recording(tmp.path(), &rec).unwrap();
    let back = read_recording(tmp.path(), 30).unwrap();
    assert_round_trip(&rec, &back);
    // The fixture is already at printed precision: the round trip is exact except heading.
    for (ta, tb) in rec.tracks.iter().zip(&back.tracks) {
        for (sa, sb) in ta.states.iter().zip(&tb.states) {
            assert_eq!((sa.x, sa.y, sa.v_lon), (sb.x, sb.y, sb.v_lon));
        }
    }
    let tracks = std::fs::read_to_string(tmp.path().join("30_tracks.csv")).unwrap();
    assert!(!tracks.contains('\r'), "LF line endings");
    let mut lines = tracks.lines();
    assert_eq!(
        lines.next().unwrap(),
        "recordingId,trackId,frame,trackLifetime,xCenter,yCenter,heading,width,length,xVelocity,yVelocity,xAcceleration,yAcceleration,lonVelocity,latVelocity,lonAcceleration,latAcceleration"
    );
    assert_eq!(
        lines.next().unwrap(),
        "30,0,0,0,10.00000,-5.00000,359.50000,1.87000,4.52000,10.00000,-0.08726,0.50000,0.00000,10.00000,0.00000,0.50000,0.00000"
    );
    let meta = std::fs::read_to_string(tmp.path().join("30_tracksMeta.csv")).unwrap();
    assert_eq!(
        meta.lines().nth(3).unwrap(),
        "30,2,1,3,3,0.00000,0.00000,pedestrian"
    );
    let rmeta = std::fs::read_to_string(tmp.path().join("30_recordingMeta.csv")).unwrap();
    assert_eq!(
        rmeta.lines().nth(1).unwrap(),
        "30,3,25.00000,13.88889,thursday,10.00000,0.20000,5,3,2,50.77954,6.16523,302237.09000,5629488.49800,0.0126999352667008"
    );
    // No temporary files left behind.
    let n = std::fs::read_dir(tmp.path()).unwrap().count();
    assert_eq!(n, 3);
}

/// A deterministic synthetic recording with unrounded values and headings all round the circle.
fn synthetic() -> Recording {
    let mut tracks = Vec::new();
    let classes = [
        AgentClass::Car,
        AgentClass::TruckBus,
        AgentClass::Bicycle,
        AgentClass::Pedestrian,
    ];
    for id in 0..12u32 {
        let initial = id * 7;
        let n = 40 + id * 3;
        let states = (0..n)
            .map(|k| {
                let t = k as f64 * 0.04;
                let h = -PI + 1e-9 + (id as f64 * 0.51 + t * 1.37) % (2.0 * PI);
                let h = if h > PI { h - 2.0 * PI } else { h };
                AgentState {
                    frame: initial + k,
                    x: 12.345678 * id as f64 + 8.1234567 * t,
                    y: -50.0 + 3.3333333 * t * t - id as f64 / 3.0,
                    heading: h,
                    vx: 8.1234567 * h.cos(),
                    vy: 8.1234567 * h.sin(),
                    ax: 0.123456789,
                    ay: -0.987654321,
                    v_lon: 8.1234567 - t / 7.0,
                    v_lat: 0.0000049,
                    a_lon: -1.0 / 3.0,
                    a_lat: 2.0 / 3.0,
                }
            })
            .collect();
        tracks.push(Track {
            id,
            class: classes[id as usize % 4],
            width: if id % 4 >= 2 { 0.0 } else { 1.8123456 },
            length: if id % 4 >= 2 { 0.0 } else { 4.6543219 },
            initial_frame: initial,
            states,
        });
    }
    Recording {
        meta: RecordingMeta {
            id: 3,
            location_id: 101,
            frame_rate: 25.0,
            speed_limit: 13.8888889,
            weekday: "monday".into(),
            start_time: 0.0,
            // Frames 0 ..= 150: the last track ends at frame 77 + 72 = 149.
            duration: 6.0,
            lat_location: 50.0,
            lon_location: 6.0,
            x_utm_origin: 0.0,
            y_utm_origin: 0.0,
            ortho_px_to_meter: 0.1,
        },
        tracks,
    }
}

#[test]
fn synthetic_round_trip_within_printed_precision_and_deterministic() {
    let rec = synthetic();
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    write_recording(a.path(), &rec).unwrap();
    write_recording(b.path(), &rec).unwrap();
    for name in ["03_tracks.csv", "03_tracksMeta.csv", "03_recordingMeta.csv"] {
        let x = std::fs::read(a.path().join(name)).unwrap();
        let y = std::fs::read(b.path().join(name)).unwrap();
        assert_eq!(x, y, "{name} differs between two writes");
    }
    let back = read_recording(a.path(), 3).unwrap();
    assert_round_trip(&rec, &back);
    // VRU counts: bicycles and pedestrians.
    let rmeta = std::fs::read_to_string(a.path().join("03_recordingMeta.csv")).unwrap();
    assert!(rmeta.lines().nth(1).unwrap().contains(",12,6,6,"), "{rmeta}");
}

#[test]
fn writer_rejects_inconsistent_recordings() {
    let mut rec = synthetic();
    rec.tracks[2].states[5].frame += 1;
    let tmp = tempfile::tempdir().unwrap();
    let e = write_recording(tmp.path(), &rec).unwrap_err();
    assert!(e.to_string().contains("track 2"), "{e}");
    let mut rec = synthetic();
    rec.tracks[1].states[0].x = f64::NAN;
    assert!(write_recording(tmp.path(), &rec).is_err());
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);
}

#[test]
fn reads_ind_fixture_with_lf_endings() {
    let d = edited(|_, text| text.replace("\r\n", "\n"));
    let a = read_recording(d.path(), 30).unwrap();
    let b = read_recording(&ind_dir(), 30).unwrap();
    assert_eq!(a, b);
}

#[test]
fn utf8_bom_before_the_header_is_accepted() {
    let d = edited(|_, text| format!("\u{feff}{text}"));
    let a = read_recording(d.path(), 30).unwrap();
    assert_eq!(a, read_recording(&ind_dir(), 30).unwrap());
}

#[test]
fn positions_beyond_any_map_and_negative_sizes_are_errors() {
    let d = replace_line("30_tracks.csv", 5, |l| set_field(l, 4, "1e300"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 5, &["column 'xCenter'", "beyond any map"]);
    let d = replace_line("30_tracksMeta.csv", 2, |l| set_field(l, 6, "-4.6"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracksMeta.csv", 2, &["length -4.6 is negative"]);
}

#[test]
fn a_duration_shorter_than_the_tracks_is_an_error() {
    // The fixture: duration 0.2 s at 25 Hz is frames 0 ..= 5, and its tracks end by frame 4.
    // 0.04 s is frames 0 ..= 1: tracks 1 and 3 run to frame 4, past the recording's end.
    let d = replace_line("30_recordingMeta.csv", 2, |l| set_field(l, 6, "0.04000"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(
        e,
        "30_recordingMeta.csv",
        2,
        &[
            "column 'duration': 0.04 s at frameRate 25 is frames 0 ..= 1, but track 3 runs to frame 4 (0.16 s; finalFrame on ",
            "30_tracksMeta.csv:5)",
        ],
    );
    // 0.16 s (frames 0 ..= 4) holds every frame exactly; a negative duration is no duration.
    let d = replace_line("30_recordingMeta.csv", 2, |l| set_field(l, 6, "0.16000"));
    read_recording(d.path(), 30).unwrap();
    let d = replace_line("30_recordingMeta.csv", 2, |l| set_field(l, 6, "-1"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(
        e,
        "30_recordingMeta.csv",
        2,
        &["column 'duration': must not be negative"],
    );
    // The writer refuses what the reader would.
    let mut rec = synthetic();
    rec.meta.duration = 2.0;
    let tmp = tempfile::tempdir().unwrap();
    let e = write_recording(tmp.path(), &rec).unwrap_err().to_string();
    assert!(e.contains("past the last frame 50 of duration 2 s"), "{e}");
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);
}

#[test]
fn a_recording_at_a_frame_rate_five_decimals_do_not_hold_reads_back() {
    // A step length of 0.03 s writes frameRate 33.33333: over 10⁶ s that product is 3 frames
    // short of the frames the simulator recorded (round(10⁶ / 0.03) = 33333333), within the
    // printed precision the reader allows.
    let mut rec = synthetic();
    rec.meta.frame_rate = 1.0 / 0.03;
    rec.meta.duration = 1e6;
    let last = (rec.meta.frame_rate * rec.meta.duration).round() as u32;
    assert_eq!(last, 33_333_333);
    rec.tracks.truncate(1);
    rec.tracks[0].states.truncate(2);
    rec.tracks[0].initial_frame = last - 1;
    for (k, st) in rec.tracks[0].states.iter_mut().enumerate() {
        st.frame = last - 1 + k as u32;
    }
    let tmp = tempfile::tempdir().unwrap();
    write_recording(tmp.path(), &rec).unwrap();
    let back = read_recording(tmp.path(), rec.meta.id).unwrap();
    assert_eq!(back.tracks[0].final_frame(), last);
}

#[test]
fn headings_outside_0_to_360_degrees_are_wrapped_as_the_reference_does() {
    let read = |h: &str| {
        let d = replace_line("30_tracks.csv", 3, |l| set_field(l, 6, h));
        read_recording(d.path(), 30).unwrap_or_else(|e| panic!("{h}: {e}"))
    };
    let headings = |r: &grit_sumo::data::Recording| -> Vec<f64> {
        r.tracks
            .iter()
            .flat_map(|t| t.states.iter().map(|s| s.heading))
            .collect()
    };
    let close =
        |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
    let other = headings(&read("12.5"));
    for (odd, same) in [("720.00000", "0"), ("-90.00000", "270.00000"), ("360.5", "0.5")] {
        let (a, b) = (headings(&read(odd)), headings(&read(same)));
        assert!(close(&a, &b), "{odd} does not read as {same}");
        // The row edited is one that is read: another heading there reads differently.
        assert!(!close(&a, &other), "{odd}");
    }
    // The edited row is read: a heading that is not a number is still an error there.
    let d = replace_line("30_tracks.csv", 3, |l| set_field(l, 6, "north"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert!(
        e.to_string().contains("30_tracks.csv") && e.to_string().contains("heading"),
        "{e}"
    );
}

/// Writes recording 07 to a temporary directory: `rate` Hz for `duration` s, and one car with
/// a single row, at `frame` (inD headers, without the optional columns).
fn one_row_recording(rate: &str, duration: &str, frame: u32) -> tempfile::TempDir {
    let tmp = tempfile::tempdir().unwrap();
    let write = |name: &str, text: String| std::fs::write(tmp.path().join(name), text).unwrap();
    write(
        "07_recordingMeta.csv",
        format!(
            "recordingId,locationId,frameRate,speedLimit,weekday,startTime,duration,latLocation,lonLocation,xUtmOrigin,yUtmOrigin,orthoPxToMeter\n\
             7,1,{rate},13.9,monday,8,{duration},50.7,6.1,0,0,0.01\n"
        ),
    );
    write(
        "07_tracksMeta.csv",
        format!(
            "recordingId,trackId,initialFrame,finalFrame,numFrames,width,length,class\n\
             7,0,{frame},{frame},1,1.8,4.5,car\n"
        ),
    );
    write(
        "07_tracks.csv",
        format!(
            "recordingId,trackId,frame,trackLifetime,xCenter,yCenter,heading,xVelocity,yVelocity,xAcceleration,yAcceleration,lonVelocity,latVelocity,lonAcceleration,latAcceleration\n\
             7,0,{frame},0,1.5,-2.5,90,0,1,0,0,1,0,0,0\n"
        ),
    );
    tmp
}

/// A recording of duration 0 is frame 0 alone, and a track of one frame has
/// `finalFrame = initialFrame`: both are valid.
#[test]
fn a_zero_duration_and_a_one_frame_track_are_valid() {
    let d = one_row_recording("25", "0", 0);
    let rec = read_recording(d.path(), 7).unwrap();
    assert_eq!(rec.meta.duration, 0.0);
    assert_eq!(rec.meta.num_frames(), 1);
    assert_eq!(rec.tracks.len(), 1);
    let t = &rec.tracks[0];
    assert_eq!((t.initial_frame, t.final_frame(), t.states.len()), (0, 0, 1));
    assert_eq!((t.states[0].x, t.states[0].y), (1.5, -2.5));
    // Frame 1 is past the recording's only frame.
    let d = one_row_recording("25", "0", 1);
    let e = read_recording(d.path(), 7).unwrap_err();
    assert_row_err(
        e,
        "07_recordingMeta.csv",
        2,
        &["column 'duration'", "frames 0 ..= 0"],
    );
}

/// The frames a recording read from files may hold: up to round(frameRate · duration +
/// 10⁻⁴ · (frameRate + duration)), the printing tolerance the reader documents.
#[test]
fn the_last_frame_allowed_is_the_documented_printing_tolerance() {
    // 33.33333 Hz × 10⁶ s = 33333330 frames, + 10⁻⁴ · 1000033.33333 ≈ 100.0033: 33333430.
    let d = one_row_recording("33.33333", "1000000", 33_333_430);
    let rec = read_recording(d.path(), 7).unwrap();
    assert_eq!(rec.tracks[0].final_frame(), 33_333_430);
    let d = one_row_recording("33.33333", "1000000", 33_333_431);
    let e = read_recording(d.path(), 7).unwrap_err();
    assert_row_err(
        e,
        "07_recordingMeta.csv",
        2,
        &["column 'duration'", "runs to frame 33333431"],
    );
}

/// An integer column holds a u32: 2³² − 1 in inD's fixed format reads, 2³² and −1 do not.
#[test]
fn integers_up_to_u32_max_in_either_format() {
    let d = replace_line("30_recordingMeta.csv", 2, |l| set_field(l, 1, "4294967295.00000"));
    assert_eq!(read_recording(d.path(), 30).unwrap().meta.location_id, u32::MAX);
    for v in ["4294967296", "4294967296.00000", "-1", "-1.00000"] {
        let d = replace_line("30_recordingMeta.csv", 2, |l| set_field(l, 1, v));
        let e = read_recording(d.path(), 30).unwrap_err();
        assert_row_err(
            e,
            "30_recordingMeta.csv",
            2,
            &["locationId", "not a non-negative integer"],
        );
    }
}

/// Only a blank line is skipped: a row with one field, or with an empty first field, is an
/// error on its line.
#[test]
fn rows_with_one_field_or_an_empty_first_field_are_errors() {
    let d = replace_line("30_tracks.csv", 3, |l| set_field(l, 0, ""));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 3, &["column 'recordingId': empty value"]);
    let d = replace_line("30_tracks.csv", 3, |_| "30".to_string());
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 3, &["row has 1 fields, header has 17"]);
}

/// GRIT's parked rule is a first-to-last displacement *below* 1 m, measured as a distance:
/// exactly 1 m is not parked, nor is 0.8 m along each axis (1.13 m).
#[test]
fn parked_is_a_displacement_below_one_metre() {
    let track = |dx: f64, dy: f64| {
        let state = |frame: u32, x: f64, y: f64| AgentState {
            frame,
            x,
            y,
            heading: 0.0,
            vx: 0.0,
            vy: 0.0,
            ax: 0.0,
            ay: 0.0,
            v_lon: 0.0,
            v_lat: 0.0,
            a_lon: 0.0,
            a_lat: 0.0,
        };
        Track {
            id: 0,
            class: AgentClass::Car,
            width: 1.8,
            length: 4.5,
            initial_frame: 0,
            states: vec![
                state(0, 10.0, -3.0),
                state(1, 14.0, 2.0),
                state(2, 10.0 + dx, -3.0 + dy),
            ],
        }
    };
    assert!(!track(1.0, 0.0).is_parked());
    assert!(!track(0.8, 0.8).is_parked());
    // Only the first and last states count: the middle one is 6.4 m away.
    assert!(track(0.75, 0.0).is_parked());
    assert!(track(0.5, -0.5).is_parked());
}

/// Positions are allowed up to ±10⁸ m inclusive (`MAX_COORDINATE`), not beyond.
#[test]
fn positions_of_exactly_the_largest_coordinate_are_accepted() {
    let d = replace_line("30_tracks.csv", 5, |l| {
        set_field(&set_field(l, 4, "100000000"), 5, "-1e8")
    });
    let rec = read_recording(d.path(), 30).unwrap();
    // Line 5 is track 0's frame 3.
    assert_eq!(
        (rec.tracks[0].states[3].x, rec.tracks[0].states[3].y),
        (1e8, -1e8)
    );
    let d = replace_line("30_tracks.csv", 5, |l| set_field(l, 5, "-100000000.001"));
    let e = read_recording(d.path(), 30).unwrap_err();
    assert_row_err(e, "30_tracks.csv", 5, &["column 'yCenter'", "beyond any map"]);
}

/// An empty file, or one whose first line is blank, has no header: said so on line 1.
#[test]
fn an_empty_file_is_an_error_on_line_1() {
    for empty in ["", "\r\n"] {
        let d = edited(|name, text| {
            if name == "30_tracksMeta.csv" {
                empty.to_string()
            } else {
                text
            }
        });
        let e = read_recording(d.path(), 30).unwrap_err();
        assert_row_err(e, "30_tracksMeta.csv", 1, &["empty file: expected a header line"]);
    }
}

/// A leading unnamed column (the index pandas' `to_csv` writes) is an extra column like any
/// other: the recording reads as without it.
#[test]
fn a_leading_unnamed_index_column_is_ignored() {
    let d = edited(|_, text| {
        text.split_inclusive('\n')
            .enumerate()
            .map(|(i, l)| {
                if i == 0 {
                    format!(",{l}")
                } else {
                    format!("{},{l}", i - 1)
                }
            })
            .collect()
    });
    let a = read_recording(d.path(), 30).unwrap();
    assert_eq!(a, read_recording(&ind_dir(), 30).unwrap());
}

/// A recording id in a file name is digits only: `+6_tracks.csv` (which `u32`'s parser would
/// read as 6) and `_tracks.csv` are not recordings.
#[test]
fn only_digit_prefixes_name_recordings() {
    let tmp = tempfile::tempdir().unwrap();
    for name in [
        "+6_tracks.csv",
        "_tracks.csv",
        "07_tracks.csv",
        "x8_tracks.csv",
        "09_tracksMeta.csv",
    ] {
        std::fs::write(tmp.path().join(name), "").unwrap();
    }
    assert_eq!(list_recordings(tmp.path()).unwrap(), vec![7]);
}
