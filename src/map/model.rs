//! The lane-map data model shared by both sources (SUMO `.net.xml`, Lanelet2 `.osm`).
//!
//! Plain data: lanes in a `Vec`, referenced by index ([`LaneIdx`]). Everything derived from
//! the map alone (arc lengths, spatial index, conflicts, route caches) is computed once per map.

use serde::{Deserialize, Serialize};

/// A 2-D point in the map's local frame, metres.
pub type Point = nalgebra::Point2<f64>;
/// A 2-D vector, metres.
pub type Vector = nalgebra::Vector2<f64>;
/// Index of a lane in [`LaneMap::lanes`].
pub type LaneIdx = u32;

/// Where a map came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapSource {
    /// A SUMO `.net.xml` network.
    SumoNet,
    /// A Lanelet2 `.osm` map.
    Lanelet2,
}

/// A polyline with its cumulative arc length (`arc[0] == 0`, `arc.last() == length`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Polyline {
    /// The vertices, in driving direction.
    pub points: Vec<Point>,
    /// Cumulative 2-D arc length at each vertex.
    pub arc: Vec<f64>,
}

/// A lateral neighbour of a lane (same driving direction).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Neighbour {
    /// The neighbouring lane.
    pub lane: LaneIdx,
    /// Whether a lane change onto it is allowed (dashed/virtual line, or SUMO permissions).
    pub change_allowed: bool,
}

/// One lane (a SUMO lane, or a Lanelet2 lanelet).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Lane {
    /// The id in the source file (SUMO lane id such as `E0_1`, or a lanelet id such as `-1234`).
    pub name: String,
    /// The SUMO edge id, or `None` for Lanelet2.
    pub edge: Option<String>,
    /// The centreline in driving direction.
    pub centreline: Polyline,
    /// Left border in driving direction (Lanelet2 left bound; for SUMO, the centreline offset by
    /// half the width).
    pub left_border: Vec<Point>,
    /// Right border in driving direction.
    pub right_border: Vec<Point>,
    /// Width in metres (mean width for Lanelet2).
    pub width: f64,
    /// Speed limit in m/s, if the source gives one.
    pub speed_limit: Option<f64>,
    /// Lanes reachable by driving on, in the order the source lists them.
    pub successors: Vec<LaneIdx>,
    /// Lanes that lead into this one.
    pub predecessors: Vec<LaneIdx>,
    /// Left neighbour in the same direction.
    pub left: Option<Neighbour>,
    /// Right neighbour in the same direction.
    pub right: Option<Neighbour>,
    /// Whether the lane lies inside a junction (SUMO internal lane; Lanelet2 lanelet whose
    /// borders are virtual on both sides or that is part of a junction area).
    pub in_junction: bool,
    /// Whether the lane belongs to a roundabout ring.
    pub roundabout: bool,
    /// Whether traffic on this lane must yield (Lanelet2 `yield` member of a `right_of_way`
    /// element; SUMO lane whose connection is minor).
    pub yields: bool,
    /// Whether vehicles may use it (road-like subtype / SUMO permission for passenger cars).
    pub drivable: bool,
    /// The marking of the left border.
    pub left_marking: Marking,
    /// The marking of the right border.
    pub right_marking: Marking,
}

impl Lane {
    /// A drivable lane with a centreline and a width and nothing else: no edge, borders,
    /// speed limit, topology or neighbours, not in a junction or roundabout, not yielding,
    /// unknown markings. For hand-built maps (tests, examples); set the other fields with
    /// struct update syntax.
    pub fn new(name: &str, centreline: Polyline, width: f64) -> Lane {
        Lane {
            name: name.into(),
            edge: None,
            centreline,
            left_border: Vec::new(),
            right_border: Vec::new(),
            width,
            speed_limit: None,
            successors: Vec::new(),
            predecessors: Vec::new(),
            left: None,
            right: None,
            in_junction: false,
            roundabout: false,
            yields: false,
            drivable: true,
            left_marking: Marking::Unknown,
            right_marking: Marking::Unknown,
        }
    }
}

/// The kind of line a lane border is (decides lane-change permission and GRIT's crossing test).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Marking {
    /// A solid painted line: no lane change.
    Solid,
    /// A dashed line: lane change allowed.
    Dashed,
    /// No paint (Lanelet2 `virtual`), e.g. inside junctions.
    Virtual,
    /// A kerb or road border.
    Kerb,
    /// Unknown or not given.
    #[default]
    Unknown,
}

impl Lane {
    /// Centreline length in metres (2-D).
    pub fn length(&self) -> f64 {
        self.centreline.arc.last().copied().unwrap_or(0.0)
    }
}

/// How two lanes conflict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConflictKind {
    /// The centrelines cross.
    Crossing,
    /// The lanes end in the same successor (merge).
    Merge,
    /// The lane polygons overlap (Lanelet2 overlap > 1 m²) without crossing centrelines.
    Overlap,
}

/// A conflict of a lane with another lane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Conflict {
    /// The other lane.
    pub other: LaneIdx,
    /// Kind of conflict.
    pub kind: ConflictKind,
    /// The crossing point (crossing: the intersection; overlap: the overlap centroid; merge:
    /// the merge point).
    pub point: Point,
    /// Arc length of the point along this lane.
    pub s_self: f64,
    /// Arc length of the point along the other lane.
    pub s_other: f64,
}

/// Facts about the map as a whole.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MapMeta {
    /// The file it was read from.
    pub path: std::path::PathBuf,
    /// SUMO `lefthand="true"` networks drive on the left.
    pub lefthand: bool,
    /// SUMO `netOffset`: original frame = local − offset.
    pub net_offset: [f64; 2],
    /// Lanelet2 projection origin (lat, lon) in degrees.
    pub origin: Option<[f64; 2]>,
    /// Lanelet2 `right_of_way` regulatory elements, in file order (empty for SUMO networks).
    #[serde(default)]
    pub right_of_way: Vec<RightOfWay>,
}

/// A Lanelet2 `right_of_way` regulatory element, with its lanelets resolved to lanes (a
/// two-way lanelet contributes both of its lanes).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RightOfWay {
    /// The relation id in the source file.
    pub id: String,
    /// Lanes with priority (members with role `right_of_way`).
    pub priority: Vec<LaneIdx>,
    /// Lanes that must yield to them (members with role `yield`).
    pub yielding: Vec<LaneIdx>,
    /// Stop / give-way lines (members with role `ref_line`), in the local frame.
    pub ref_lines: Vec<Vec<Point>>,
    /// Lanes whose lanelet lists this element among its regulatory elements (member role
    /// `regulatory_element`, or the empty role some maps use).
    pub referenced_by: Vec<LaneIdx>,
}

/// A lane map: lanes plus everything derived from them once per map.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LaneMap {
    /// Where the map came from.
    pub source: MapSource,
    /// Map-wide facts.
    pub meta: MapMeta,
    /// All lanes; [`LaneIdx`] indexes this.
    pub lanes: Vec<Lane>,
    /// Conflicts per lane (`conflicts[i]` are lane `i`'s), computed once per map.
    pub conflicts: Vec<Vec<Conflict>>,
}

impl Polyline {
    /// Builds a polyline and its cumulative arc length.
    pub fn new(points: Vec<Point>) -> Self {
        let mut arc = Vec::with_capacity(points.len());
        let mut s = 0.0;
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                s += (p - points[i - 1]).norm();
            }
            arc.push(s);
        }
        Self { points, arc }
    }
}
