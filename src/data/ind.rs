//! The inD/rounD recording format: `XX_tracks.csv`, `XX_tracksMeta.csv`, `XX_recordingMeta.csv`.
//!
//! The reader accepts the files as the real datasets ship them (see `data-formats.md` §1):
//! CRLF or LF line endings, inD's fixed 5-decimal numbers (`25.00000`) and rounD's variable
//! precision (`25`, `13.8889`), integers written either way, headers matched by name (extra
//! columns ignored), and the class vocabularies of both datasets. It checks the recording's own
//! consistency (meta against rows) and reports every problem with the file and line.
//!
//! Headings are stored in degrees in the files and converted to radians in (−π, π] exactly as the
//! GRIT reference does (`deg2rad`, then `numpy.unwrap([0, h])[1]`), see [`heading_from_degrees`].
//!
//! The writer produces the inD layout (LF line endings, fixed 5 decimals, heading in degrees in
//! [0, 360)), atomically, so that synthetic recordings go through the same reader as real ones.

use super::{AgentClass, AgentState, DataError, Recording, RecordingMeta, Track};
use crate::util::{escape_unprintable, write_atomic, CsvLineCounter};
use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};
use std::path::{Path, PathBuf};

/// The columns of `XX_tracks.csv` written by [`write_recording`], in inD order.
pub const TRACKS_COLUMNS: [&str; 17] = [
    "recordingId",
    "trackId",
    "frame",
    "trackLifetime",
    "xCenter",
    "yCenter",
    "heading",
    "width",
    "length",
    "xVelocity",
    "yVelocity",
    "xAcceleration",
    "yAcceleration",
    "lonVelocity",
    "latVelocity",
    "lonAcceleration",
    "latAcceleration",
];

/// The columns of `XX_tracksMeta.csv`, in inD order.
pub const TRACKS_META_COLUMNS: [&str; 8] = [
    "recordingId",
    "trackId",
    "initialFrame",
    "finalFrame",
    "numFrames",
    "width",
    "length",
    "class",
];

/// The columns of `XX_recordingMeta.csv`, in inD order.
pub const RECORDING_META_COLUMNS: [&str; 15] = [
    "recordingId",
    "locationId",
    "frameRate",
    "speedLimit",
    "weekday",
    "startTime",
    "duration",
    "numTracks",
    "numVehicles",
    "numVRUs",
    "latLocation",
    "lonLocation",
    "xUtmOrigin",
    "yUtmOrigin",
    "orthoPxToMeter",
];

/// The three file names of recording `id` (`XX_tracks.csv`, `XX_tracksMeta.csv`,
/// `XX_recordingMeta.csv`, with `XX` the id in at least two digits).
pub fn file_names(id: u32) -> [String; 3] {
    [
        format!("{id:02}_tracks.csv"),
        format!("{id:02}_tracksMeta.csv"),
        format!("{id:02}_recordingMeta.csv"),
    ]
}

/// Converts an inD heading (degrees, counter-clockwise from +x) to radians in (−π, π], with
/// the same floating-point operations as the reference: `h = deg2rad(d)` (`d · (π/180)`), then
/// `numpy.unwrap([0, h])[1]`, i.e. `h + (mod(h + π, 2π) − π − h)` unless `|h| < π`, with the
/// value −π mapped to π when `h > 0`.
pub fn heading_from_degrees(degrees: f64) -> f64 {
    let h = degrees * (PI / 180.0);
    // numpy.unwrap with the default discont = π and period = 2π on [0, h]: dd = h − 0.
    let dd = h;
    // numpy's float mod: fmod, then shifted into the divisor's sign.
    let mut ddmod = (dd + PI) % TAU;
    if ddmod != 0.0 && ddmod < 0.0 {
        ddmod += TAU;
    }
    ddmod -= PI;
    if ddmod == -PI && dd > 0.0 {
        ddmod = PI;
    }
    let mut correction = ddmod - dd;
    if dd.abs() < PI {
        correction = 0.0;
    }
    h + correction
}

/// Converts a heading in radians to inD degrees in [0, 360).
pub fn heading_to_degrees(radians: f64) -> f64 {
    let d = radians.to_degrees().rem_euclid(360.0);
    if d >= 360.0 {
        0.0
    } else {
        d
    }
}

/// Formats a heading in degrees with 5 decimals, never printing `360.00000`.
fn format_heading(radians: f64) -> String {
    let s = format!("{:.5}", heading_to_degrees(radians));
    if s == "360.00000" {
        "0.00000".to_string()
    } else {
        s
    }
}

/// One CSV file opened for reading, with its header index.
struct CsvFile {
    path: PathBuf,
    /// The whole file (line numbers are computed from byte offsets: the `csv` crate's own line
    /// count is one short in CRLF files).
    bytes: std::sync::Arc<[u8]>,
    reader: csv::Reader<std::io::Cursor<std::sync::Arc<[u8]>>>,
    /// Column name → index.
    columns: BTreeMap<String, usize>,
    /// Column names in file order.
    names: Vec<String>,
}

impl CsvFile {
    fn open(path: &Path) -> Result<Self, DataError> {
        let bytes: std::sync::Arc<[u8]> = std::fs::read(path)
            .map_err(|e| DataError::Io {
                path: path.to_path_buf(),
                source: e,
            })?
            .into();
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .from_reader(std::io::Cursor::new(bytes.clone()));
        let headers = reader
            .byte_headers()
            .map_err(|e| csv_error(path, &bytes, &e))?
            .clone();
        if headers.is_empty() || (headers.len() == 1 && headers[0].is_empty()) {
            return Err(DataError::Row {
                path: path.to_path_buf(),
                line: 1,
                message: "empty file: expected a header line".into(),
            });
        }
        let mut columns = BTreeMap::new();
        let mut names = Vec::with_capacity(headers.len());
        for (i, h) in headers.iter().enumerate() {
            let name = String::from_utf8_lossy(h)
                .trim_start_matches('\u{feff}')
                .trim()
                .to_string();
            columns.entry(name.clone()).or_insert(i);
            names.push(name);
        }
        Ok(Self {
            path: path.to_path_buf(),
            bytes,
            reader,
            columns,
            names,
        })
    }

    /// Indices of the required columns, in the order asked; a missing one is an error on line 1.
    fn require<const N: usize>(&self, names: [&str; N]) -> Result<[usize; N], DataError> {
        let mut out = [0usize; N];
        let mut missing = Vec::new();
        for (o, name) in out.iter_mut().zip(names) {
            match self.columns.get(name) {
                Some(&i) => *o = i,
                None => missing.push(name),
            }
        }
        if missing.is_empty() {
            Ok(out)
        } else {
            Err(DataError::Row {
                path: self.path.clone(),
                line: 1,
                message: format!(
                    "missing column{} {} in the header",
                    if missing.len() > 1 { "s" } else { "" },
                    missing
                        .iter()
                        .map(|m| format!("'{m}'"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            })
        }
    }
}

fn csv_error(path: &Path, bytes: &[u8], e: &csv::Error) -> DataError {
    match e.kind() {
        csv::ErrorKind::Io(io) => DataError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(io.kind(), io.to_string()),
        },
        _ => DataError::Row {
            path: path.to_path_buf(),
            line: e
                .position()
                .map(|p| CsvLineCounter::new().line_at(bytes, p.byte() as usize))
                .unwrap_or(0),
            message: e.to_string(),
        },
    }
}

/// A field accessor for one record, producing errors with file, line and column name.
struct Fields<'a> {
    path: &'a Path,
    line: u64,
    record: &'a csv::ByteRecord,
}

impl Fields<'_> {
    fn err(&self, message: String) -> DataError {
        DataError::Row {
            path: self.path.to_path_buf(),
            line: self.line,
            message,
        }
    }

    fn text(&self, idx: usize, name: &str) -> Result<&str, DataError> {
        let raw = self
            .record
            .get(idx)
            .ok_or_else(|| self.err(format!("missing value for column '{name}'")))?;
        let s = std::str::from_utf8(raw)
            .map_err(|_| self.err(format!("column '{name}': not UTF-8")))?
            .trim();
        if s.is_empty() {
            return Err(self.err(format!("column '{name}': empty value")));
        }
        Ok(s)
    }

    /// A finite f64.
    fn f64(&self, idx: usize, name: &str) -> Result<f64, DataError> {
        let s = self.text(idx, name)?;
        let v: f64 = s.parse().map_err(|_| {
            self.err(format!(
                "column '{name}': cannot parse '{}' as a number",
                escape_unprintable(s)
            ))
        })?;
        if !v.is_finite() {
            return Err(self.err(format!(
                "column '{name}': non-finite value '{}'",
                escape_unprintable(s)
            )));
        }
        Ok(v)
    }

    /// A position (metres): finite and within ±[`crate::util::MAX_COORDINATE`].
    fn coord(&self, idx: usize, name: &str) -> Result<f64, DataError> {
        let v = self.f64(idx, name)?;
        if v.abs() > crate::util::MAX_COORDINATE {
            return Err(self.err(format!(
                "column '{name}': {v} m is beyond any map (at most ±{:e} m)",
                crate::util::MAX_COORDINATE
            )));
        }
        Ok(v)
    }

    /// A non-negative integer, written as `25` or `25.00000`.
    fn u32(&self, idx: usize, name: &str) -> Result<u32, DataError> {
        let s = self.text(idx, name)?;
        if let Ok(v) = s.parse::<u32>() {
            return Ok(v);
        }
        let v = self.f64(idx, name)?;
        if v < 0.0 || v > u32::MAX as f64 || v.fract() != 0.0 {
            return Err(self.err(format!(
                "column '{name}': '{}' is not a non-negative integer",
                escape_unprintable(s)
            )));
        }
        Ok(v as u32)
    }
}

/// The recording's last frame, `round(frameRate · duration)` (GRIT's frame array has
/// [`RecordingMeta::num_frames`] entries), as a float: a `duration` beyond any frame count does
/// not overflow.
fn last_frame(meta: &RecordingMeta) -> f64 {
    (meta.frame_rate * meta.duration).round()
}

/// The relative precision [`last_frame_read`] allows `frameRate` and `duration` as printed in
/// a file: 10⁻⁴, twice the rounding of rounD's four decimals (`1028.6400`); inD and our writer
/// print five.
const PRINTED_PRECISION: f64 = 1e-4;

/// [`last_frame`] of a recording read from files, whose `frameRate` and `duration` are rounded
/// decimals: the largest frame their true values could give (`frameRate · duration` is off by at
/// most [`PRINTED_PRECISION`] · (frameRate + duration) frames). A recording our simulator writes
/// at a step length whose rate 5 decimals do not hold (0.03 s: 33.33333 Hz) then still reads.
fn last_frame_read(meta: &RecordingMeta) -> f64 {
    (meta.frame_rate * meta.duration + PRINTED_PRECISION * (meta.frame_rate + meta.duration)).round()
}

/// Iterates the records of a CSV file, calling `f` with field access for each line.
fn for_each_record(
    file: &mut CsvFile,
    mut f: impl FnMut(&Fields<'_>) -> Result<(), DataError>,
) -> Result<(), DataError> {
    let mut record = csv::ByteRecord::new();
    let path = file.path.clone();
    let bytes = file.bytes.clone();
    let mut lines = CsvLineCounter::new();
    loop {
        match file.reader.read_byte_record(&mut record) {
            Ok(true) => {}
            Ok(false) => return Ok(()),
            Err(e) => return Err(csv_error(&path, &bytes, &e)),
        }
        // A blank line (e.g. a trailing "\r\n") yields one empty field: skip it.
        if record.len() == 1 && record[0].is_empty() {
            continue;
        }
        let line = record
            .position()
            .map(|p| lines.line_at(&bytes, p.byte() as usize))
            .unwrap_or(0);
        let fields = Fields {
            path: &path,
            line,
            record: &record,
        };
        let n = file.names.len();
        if record.len() != n {
            let message = if record.len() < n {
                format!(
                    "row has {} fields, header has {n}: missing value for column '{}'",
                    record.len(),
                    file.names[record.len()]
                )
            } else {
                format!(
                    "row has {} fields, header has {n} (a stray separator?)",
                    record.len()
                )
            };
            return Err(fields.err(message));
        }
        f(&fields)?;
    }
}

/// Reads `XX_recordingMeta.csv` (one data row).
pub fn read_recording_meta(path: &Path) -> Result<(RecordingMeta, Option<u32>), DataError> {
    read_recording_meta_at(path).map(|(meta, num_tracks, _)| (meta, num_tracks))
}

/// [`read_recording_meta`], with the line of the data row (for later messages about it).
fn read_recording_meta_at(path: &Path) -> Result<(RecordingMeta, Option<u32>, u64), DataError> {
    let mut file = CsvFile::open(path)?;
    let [c_id, c_loc, c_rate, c_speed, c_week, c_start, c_dur, c_lat, c_lon, c_xo, c_yo, c_px] = file
        .require([
            "recordingId",
            "locationId",
            "frameRate",
            "speedLimit",
            "weekday",
            "startTime",
            "duration",
            "latLocation",
            "lonLocation",
            "xUtmOrigin",
            "yUtmOrigin",
            "orthoPxToMeter",
        ])?;
    let c_num_tracks = file.columns.get("numTracks").copied();
    let mut out: Option<(RecordingMeta, Option<u32>, u64)> = None;
    for_each_record(&mut file, |r| {
        if out.is_some() {
            return Err(r.err("more than one data row in a recordingMeta file".into()));
        }
        let meta = RecordingMeta {
            id: r.u32(c_id, "recordingId")?,
            location_id: r.u32(c_loc, "locationId")?,
            frame_rate: r.f64(c_rate, "frameRate")?,
            speed_limit: r.f64(c_speed, "speedLimit")?,
            weekday: r.text(c_week, "weekday")?.to_string(),
            start_time: r.f64(c_start, "startTime")?,
            duration: r.f64(c_dur, "duration")?,
            lat_location: r.f64(c_lat, "latLocation")?,
            lon_location: r.f64(c_lon, "lonLocation")?,
            x_utm_origin: r.f64(c_xo, "xUtmOrigin")?,
            y_utm_origin: r.f64(c_yo, "yUtmOrigin")?,
            ortho_px_to_meter: r.f64(c_px, "orthoPxToMeter")?,
        };
        if meta.frame_rate <= 0.0 {
            return Err(r.err(format!(
                "column 'frameRate': must be positive, got {}",
                meta.frame_rate
            )));
        }
        if meta.duration < 0.0 {
            return Err(r.err(format!(
                "column 'duration': must not be negative, got {} s",
                meta.duration
            )));
        }
        let num_tracks = match c_num_tracks {
            Some(c) => Some(r.u32(c, "numTracks")?),
            None => None,
        };
        out = Some((meta, num_tracks, r.line));
        Ok(())
    })?;
    out.ok_or_else(|| DataError::Row {
        path: path.to_path_buf(),
        line: 2,
        message: "no data row after the header".into(),
    })
}

/// One row of `XX_tracksMeta.csv`, with the line it came from.
struct TrackMetaRow {
    line: u64,
    initial_frame: u32,
    final_frame: u32,
    num_frames: u32,
    width: f64,
    length: f64,
    class: AgentClass,
}

fn read_tracks_meta(path: &Path, recording_id: u32) -> Result<BTreeMap<u32, TrackMetaRow>, DataError> {
    let mut file = CsvFile::open(path)?;
    let [c_rec, c_track, c_init, c_final, c_num, c_w, c_l, c_class] = file.require(TRACKS_META_COLUMNS)?;
    let mut out: BTreeMap<u32, TrackMetaRow> = BTreeMap::new();
    for_each_record(&mut file, |r| {
        let rec = r.u32(c_rec, "recordingId")?;
        if rec != recording_id {
            return Err(r.err(format!(
                "recordingId {rec} differs from the recording's id {recording_id}"
            )));
        }
        let id = r.u32(c_track, "trackId")?;
        let initial_frame = r.u32(c_init, "initialFrame")?;
        let final_frame = r.u32(c_final, "finalFrame")?;
        let num_frames = r.u32(c_num, "numFrames")?;
        if final_frame < initial_frame {
            return Err(r.err(format!(
                "track {id}: finalFrame {final_frame} < initialFrame {initial_frame}"
            )));
        }
        if num_frames as u64 != (final_frame - initial_frame) as u64 + 1 {
            return Err(r.err(format!(
                "track {id}: numFrames {num_frames} != finalFrame − initialFrame + 1 = {}",
                final_frame as u64 - initial_frame as u64 + 1
            )));
        }
        let width = r.f64(c_w, "width")?;
        let length = r.f64(c_l, "length")?;
        for (name, v) in [("width", width), ("length", length)] {
            if v < 0.0 {
                return Err(r.err(format!("track {id}: {name} {v} is negative")));
            }
        }
        let class_s = r.text(c_class, "class")?;
        let class = AgentClass::parse(class_s).ok_or_else(|| {
            r.err(format!(
                "track {id}: unknown class '{}' (expected car, truck_bus, van, truck, bus, trailer, motorcycle, bicycle or pedestrian)",
                escape_unprintable(class_s)
            ))
        })?;
        if let Some(prev) = out.get(&id) {
            return Err(r.err(format!("track {id} listed twice (first on line {})", prev.line)));
        }
        out.insert(
            id,
            TrackMetaRow {
                line: r.line,
                initial_frame,
                final_frame,
                num_frames,
                width,
                length,
                class,
            },
        );
        Ok(())
    })?;
    Ok(out)
}

/// Reads recording `id` from `dir` (the dataset's `data/` directory, or any directory holding
/// the three files), checking its consistency:
/// `numFrames = finalFrame − initialFrame + 1`; each track's rows have contiguous frames from
/// `initialFrame` to `finalFrame` (rows per track = `numFrames`); `trackLifetime = frame −
/// initialFrame`; every `trackId` of the tracks file is in tracksMeta and vice versa;
/// `recordingId` matches; `numTracks` (when present) matches; every track ends within the
/// recording's frames `0 ..= round(frameRate · duration)`; all numbers finite (headings
/// outside [0, 360) degrees are wrapped).
/// Tracks are returned ordered by id.
pub fn read_recording(dir: &Path, id: u32) -> Result<Recording, DataError> {
    let [tracks_name, tracks_meta_name, rec_meta_name] = file_names(id);
    let rec_meta_path = dir.join(rec_meta_name);
    let tracks_meta_path = dir.join(tracks_meta_name);
    let tracks_path = dir.join(tracks_name);

    let (meta, num_tracks, meta_line) = read_recording_meta_at(&rec_meta_path)?;
    if meta.id != id {
        return Err(DataError::Inconsistent {
            path: rec_meta_path,
            message: format!("recordingId is {}, expected {id} from the file name", meta.id),
        });
    }
    let tmeta = read_tracks_meta(&tracks_meta_path, id)?;
    if let Some(n) = num_tracks {
        if n as usize != tmeta.len() {
            return Err(DataError::Inconsistent {
                path: rec_meta_path,
                message: format!(
                    "numTracks is {n} but {} lists {} tracks",
                    tracks_meta_path.display(),
                    tmeta.len()
                ),
            });
        }
    }

    // The recording's frames are 0 ..= round(frameRate · duration) (GRIT's frame array,
    // `RecordingMeta::num_frames`): a track running past them contradicts `duration`.
    let allowed = last_frame_read(&meta);
    if let Some((tid, tm)) = tmeta
        .iter()
        .filter(|(_, tm)| f64::from(tm.final_frame) > allowed)
        .max_by_key(|(_, tm)| tm.final_frame)
    {
        return Err(DataError::Row {
            path: rec_meta_path,
            line: meta_line,
            message: format!(
                "column 'duration': {} s at frameRate {} is frames 0 ..= {}, but track {tid} runs to \
                 frame {} ({:.2} s; finalFrame on {}:{})",
                meta.duration,
                meta.frame_rate,
                last_frame(&meta),
                tm.final_frame,
                f64::from(tm.final_frame) / meta.frame_rate,
                tracks_meta_path.display(),
                tm.line,
            ),
        });
    }

    let mut file = CsvFile::open(&tracks_path)?;
    // Per-row `width`/`length` are not needed (tracksMeta has them) and not required.
    let [c_rec, c_track, c_frame, c_life, c_x, c_y, c_h, c_vx, c_vy, c_ax, c_ay, c_vlon, c_vlat, c_alon, c_alat] =
        file.require([
            "recordingId",
            "trackId",
            "frame",
            "trackLifetime",
            "xCenter",
            "yCenter",
            "heading",
            "xVelocity",
            "yVelocity",
            "xAcceleration",
            "yAcceleration",
            "lonVelocity",
            "latVelocity",
            "lonAcceleration",
            "latAcceleration",
        ])?;
    // The most rows the file can hold (each has every column, a value of at least one byte
    // and its separator): a track's rows are reserved up to its `numFrames`, but never beyond
    // that, so a `numFrames` of billions in tracksMeta gets its error below (too few rows)
    // instead of an allocation of hundreds of gigabytes.
    let max_rows = file.bytes.len() / (2 * file.names.len()).max(1) + 1;
    let mut states: BTreeMap<u32, Vec<AgentState>> = BTreeMap::new();
    let mut first_line: BTreeMap<u32, u64> = BTreeMap::new();
    // The track of the previous row and its states, kept out of the map for speed (rows are
    // grouped by track in the real files).
    let mut current: Option<(u32, Vec<AgentState>)> = None;
    for_each_record(&mut file, |r| {
        let rec = r.u32(c_rec, "recordingId")?;
        if rec != id {
            return Err(r.err(format!("recordingId {rec} differs from the recording's id {id}")));
        }
        let track = r.u32(c_track, "trackId")?;
        let tm = tmeta.get(&track).ok_or_else(|| {
            r.err(format!(
                "trackId {track} is not in {}",
                tracks_meta_path.display()
            ))
        })?;
        let frame = r.u32(c_frame, "frame")?;
        let life = r.u32(c_life, "trackLifetime")?;
        if current.as_ref().map(|c| c.0) != Some(track) {
            if let Some((tid, v)) = current.take() {
                states.insert(tid, v);
            }
            if states.contains_key(&track) {
                return Err(r.err(format!(
                    "rows of track {track} are not contiguous (track started on line {})",
                    first_line[&track]
                )));
            }
            first_line.insert(track, r.line);
            current = Some((track, Vec::with_capacity((tm.num_frames as usize).min(max_rows))));
        }
        let v = &mut current.as_mut().expect("set above").1;
        let expected = tm.initial_frame as u64 + v.len() as u64;
        if frame as u64 != expected {
            return Err(r.err(format!(
                "track {track}: frame {frame}, expected {expected} (frames must be contiguous from initialFrame {})",
                tm.initial_frame
            )));
        }
        if frame > tm.final_frame {
            return Err(r.err(format!(
                "track {track}: frame {frame} after finalFrame {} (more rows than numFrames {})",
                tm.final_frame, tm.num_frames
            )));
        }
        if life != frame - tm.initial_frame {
            return Err(r.err(format!(
                "track {track}: trackLifetime {life} != frame − initialFrame = {}",
                frame - tm.initial_frame
            )));
        }
        v.push(AgentState {
            frame,
            x: r.coord(c_x, "xCenter")?,
            y: r.coord(c_y, "yCenter")?,
            // inD and rounD write [0, 360); any other finite value is wrapped, as the
            // reference's `deg2rad` + unwrap does (720 is the direction of 0).
            heading: heading_from_degrees(r.f64(c_h, "heading")?),
            vx: r.f64(c_vx, "xVelocity")?,
            vy: r.f64(c_vy, "yVelocity")?,
            ax: r.f64(c_ax, "xAcceleration")?,
            ay: r.f64(c_ay, "yAcceleration")?,
            v_lon: r.f64(c_vlon, "lonVelocity")?,
            v_lat: r.f64(c_vlat, "latVelocity")?,
            a_lon: r.f64(c_alon, "lonAcceleration")?,
            a_lat: r.f64(c_alat, "latAcceleration")?,
        });
        Ok(())
    })?;
    if let Some((tid, v)) = current.take() {
        states.insert(tid, v);
    }

    let mut tracks = Vec::with_capacity(tmeta.len());
    for (tid, tm) in tmeta {
        let s = states.remove(&tid).unwrap_or_default();
        if s.len() as u64 != tm.num_frames as u64 {
            return Err(DataError::Inconsistent {
                path: tracks_path.clone(),
                message: format!(
                    "track {tid} has {} rows but {} line {} says numFrames {}",
                    s.len(),
                    tracks_meta_path.display(),
                    tm.line,
                    tm.num_frames
                ),
            });
        }
        tracks.push(Track {
            id: tid,
            class: tm.class,
            width: tm.width,
            length: tm.length,
            initial_frame: tm.initial_frame,
            states: s,
        });
    }
    Ok(Recording { meta, tracks })
}

/// The ids of all recordings in `dir` (files named `NN_tracks.csv`), sorted.
pub fn list_recordings(dir: &Path) -> Result<Vec<u32>, DataError> {
    let entries = std::fs::read_dir(dir).map_err(|e| DataError::Io {
        path: dir.to_path_buf(),
        source: e,
    })?;
    let mut ids = Vec::new();
    for e in entries {
        let e = e.map_err(|err| DataError::Io {
            path: dir.to_path_buf(),
            source: err,
        })?;
        let name = e.file_name();
        let name = name.to_string_lossy();
        if let Some(num) = name.strip_suffix("_tracks.csv") {
            if !num.is_empty() && num.bytes().all(|b| b.is_ascii_digit()) {
                if let Ok(id) = num.parse::<u32>() {
                    ids.push(id);
                }
            }
        }
    }
    ids.sort_unstable();
    ids.dedup();
    Ok(ids)
}

fn f5(v: f64) -> String {
    let mut s = String::with_capacity(16);
    push_f5(&mut s, v);
    s
}

/// Appends `v` with 5 decimals, writing a rounded negative zero as `0.00000` so that the
/// output does not depend on the sign of values that round to zero.
fn push_f5(out: &mut String, v: f64) {
    use std::fmt::Write as _;
    let start = out.len();
    let _ = write!(out, "{v:.5}");
    if out[start..].starts_with('-') && out[start + 1..].bytes().all(|b| b == b'0' || b == b'.') {
        out.remove(start);
    }
}

/// Is this class a vulnerable road user in the sense of `numVRUs` (pedestrians, bicycles,
/// motorcycles; measured on inD/rounD recording 00)?
fn is_vru(c: AgentClass) -> bool {
    matches!(
        c,
        AgentClass::Pedestrian | AgentClass::Bicycle | AgentClass::Motorcycle
    )
}

fn check_recording(dir: &Path, rec: &Recording) -> Result<(), DataError> {
    let bad = |message: String| DataError::Inconsistent {
        path: dir.to_path_buf(),
        message,
    };
    let mut prev: Option<u32> = None;
    for t in &rec.tracks {
        if prev.is_some_and(|p| p >= t.id) {
            return Err(bad(format!(
                "tracks not strictly ordered by id at track {}",
                t.id
            )));
        }
        prev = Some(t.id);
        if t.states.is_empty() {
            return Err(bad(format!("track {} has no states", t.id)));
        }
        for (i, s) in t.states.iter().enumerate() {
            if s.frame as u64 != t.initial_frame as u64 + i as u64 {
                return Err(bad(format!(
                    "track {}: state {i} has frame {}, expected {}",
                    t.id,
                    s.frame,
                    t.initial_frame as u64 + i as u64
                )));
            }
            let vals = [
                s.x, s.y, s.heading, s.vx, s.vy, s.ax, s.ay, s.v_lon, s.v_lat, s.a_lon, s.a_lat,
            ];
            if vals.iter().any(|v| !v.is_finite()) {
                return Err(bad(format!(
                    "track {}: non-finite value at frame {}",
                    t.id, s.frame
                )));
            }
        }
        if !t.width.is_finite() || !t.length.is_finite() {
            return Err(bad(format!("track {}: non-finite width or length", t.id)));
        }
    }
    // What the reader checks of the meta: the tracks within 0 ..= round(frameRate · duration).
    let m = &rec.meta;
    if !(m.frame_rate.is_finite() && m.frame_rate > 0.0) {
        return Err(bad(format!(
            "frameRate {} is not a positive number",
            m.frame_rate
        )));
    }
    if !(m.duration.is_finite() && m.duration >= 0.0) {
        return Err(bad(format!(
            "duration {} s is not a non-negative number",
            m.duration
        )));
    }
    let last_frame = last_frame(m);
    if let Some(t) = rec
        .tracks
        .iter()
        .find(|t| f64::from(t.final_frame()) > last_frame)
    {
        return Err(bad(format!(
            "track {} runs to frame {}, past the last frame {last_frame} of duration {} s at \
             frameRate {}",
            t.id,
            t.final_frame(),
            m.duration,
            m.frame_rate
        )));
    }
    Ok(())
}

/// Writes `rec` to `dir` as `XX_tracks.csv`, `XX_tracksMeta.csv` and `XX_recordingMeta.csv`
/// in inD columns and units: LF line endings, integers as integers, reals with 5 decimals,
/// heading in degrees in [0, 360). `numVehicles`/`numVRUs` count pedestrians, bicycles and
/// motorcycles as VRUs. Each file is written atomically; `dir` is created if needed.
/// The recording must be consistent (tracks ordered by id, contiguous frames, finite values,
/// every frame within `0 ..= round(frameRate · duration)`).
pub fn write_recording(dir: &Path, rec: &Recording) -> Result<(), DataError> {
    check_recording(dir, rec)?;
    let id = rec.meta.id;
    let [tracks_name, tracks_meta_name, rec_meta_name] = file_names(id);
    let io = |e: crate::util::IoError| DataError::Io {
        path: e.path,
        source: e.source,
    };

    write_atomic(&dir.join(&tracks_name), |w| {
        writeln!(w, "{}", TRACKS_COLUMNS.join(","))?;
        let mut line = String::with_capacity(256);
        for t in &rec.tracks {
            let (width, length) = (f5(t.width), f5(t.length));
            for s in &t.states {
                use std::fmt::Write as _;
                line.clear();
                let _ = write!(line, "{id},{},{},{},", t.id, s.frame, s.frame - t.initial_frame);
                push_f5(&mut line, s.x);
                line.push(',');
                push_f5(&mut line, s.y);
                line.push(',');
                line.push_str(&format_heading(s.heading));
                line.push(',');
                line.push_str(&width);
                line.push(',');
                line.push_str(&length);
                for v in [s.vx, s.vy, s.ax, s.ay, s.v_lon, s.v_lat, s.a_lon, s.a_lat] {
                    line.push(',');
                    push_f5(&mut line, v);
                }
                line.push('\n');
                w.write_all(line.as_bytes())?;
            }
        }
        Ok(())
    })
    .map_err(io)?;

    write_atomic(&dir.join(&tracks_meta_name), |w| {
        writeln!(w, "{}", TRACKS_META_COLUMNS.join(","))?;
        for t in &rec.tracks {
            writeln!(
                w,
                "{id},{},{},{},{},{},{},{}",
                t.id,
                t.initial_frame,
                t.final_frame(),
                t.states.len(),
                f5(t.width),
                f5(t.length),
                t.class.as_str()
            )?;
        }
        Ok(())
    })
    .map_err(io)?;

    let m = &rec.meta;
    let n_vru = rec.tracks.iter().filter(|t| is_vru(t.class)).count();
    write_atomic(&dir.join(&rec_meta_name), |w| {
        writeln!(w, "{}", RECORDING_META_COLUMNS.join(","))?;
        writeln!(
            w,
            "{id},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            m.location_id,
            f5(m.frame_rate),
            f5(m.speed_limit),
            m.weekday,
            f5(m.start_time),
            f5(m.duration),
            rec.tracks.len(),
            rec.tracks.len() - n_vru,
            n_vru,
            f5(m.lat_location),
            f5(m.lon_location),
            f5(m.x_utm_origin),
            f5(m.y_utm_origin),
            // The pixel scale needs more than 5 decimals (inD prints it in full).
            m.ortho_px_to_meter,
        )?;
        Ok(())
    })
    .map_err(io)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heading_matches_numpy_unwrap() {
        // Values computed with numpy.unwrap([0, numpy.deg2rad(d)])[1].
        assert_eq!(heading_from_degrees(0.0), 0.0);
        assert_eq!(heading_from_degrees(90.0), 90.0 * (PI / 180.0));
        assert_eq!(heading_from_degrees(180.0), PI);
        let h = heading_from_degrees(270.0);
        assert!((h + PI / 2.0).abs() < 1e-15, "{h}");
        let h = heading_from_degrees(359.99999);
        assert!(h < 0.0 && h > -1e-6, "{h}");
        let h = heading_from_degrees(-90.0);
        assert!((h + PI / 2.0).abs() < 1e-15);
        // Above 360 wraps back into (−π, π].
        let h = heading_from_degrees(450.0);
        assert!((h - PI / 2.0).abs() < 1e-12, "{h}");
    }

    #[test]
    fn heading_to_degrees_range() {
        assert_eq!(format_heading(0.0), "0.00000");
        assert_eq!(format_heading(-1e-12), "0.00000");
        assert_eq!(format_heading(PI), "180.00000");
        assert_eq!(format_heading(-PI / 2.0), "270.00000");
    }

    #[test]
    fn f5_has_no_negative_zero() {
        assert_eq!(f5(-0.000001), "0.00000");
        assert_eq!(f5(-1.5), "-1.50000");
        assert_eq!(f5(25.0), "25.00000");
    }
}
