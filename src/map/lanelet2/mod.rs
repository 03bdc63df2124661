//! Lanelet2 `.osm` maps → [`LaneMap`].
//!
//! What the loader does, in order (references are to `../shared/notes/data-formats.md` §3):
//!
//! 1. **XML** with roxmltree (either quote style, any element order). Elements with
//!    `action='delete'` (JOSM) are skipped. Negative ids are ordinary ids.
//! 2. **Nodes** are projected with [`UtmProjector`] (Lanelet2's `UtmProjector` semantics:
//!    UTM(point) − UTM(origin), in the origin's zone); `ele` is ignored.
//! 3. **Lanelets** are the relations tagged `type=lanelet`, *all* subtypes: each becomes a
//!    [`Lane`] named by its id. [`Lane::drivable`] follows Lanelet2's Germany/vehicle
//!    `canPass`: subtypes `road`, `highway`, `play_street`, `exit` and a missing subtype are
//!    drivable; `walkway`, `crosswalk`, `bicycle_lane`, `stairs`, `shared_walkway`,
//!    `emergency_lane`, `bus_lane` and unknown subtypes (e.g. `rail`) are not; a
//!    `participant:*` tag overrides the subtype (`participant:vehicle=yes|no`; a lanelet whose
//!    overrides name only other participants is not drivable for vehicles, as in Lanelet2).
//!    Non-drivable lanes keep their geometry but get no successors or neighbours and are never
//!    in a junction.
//! 4. **Two-way lanelets**: a drivable lanelet that vehicles may also drive against its
//!    direction (`one_way=no`, or a `one_way:vehicle=no` override; a missing `one_way` means
//!    one way) gets a second lane right after it, the *inverted* lanelet of Lanelet2 (left
//!    border = the right bound reversed, right border = the left bound reversed), named
//!    `<id>:inv` ([`INVERTED_SUFFIX`]; [`lanelet_id`] strips it).
//! 5. **Borders**: the `left` and `right` member ways are chained in member order (a way
//!    starts at the node where the previous one ended; a way that only ends there is taken
//!    reversed; the first way is reversed when only its start touches the second). Joints match
//!    by node id or within 1 cm. Then Lanelet2's `geometry::align(left, right)` flips a border
//!    whose direction disagrees with the other (see `geom::align`). Lanelet2's own loader
//!    refuses borders of more than one way; [`Lanelet2Options::lanelet2_borders`] reproduces
//!    that (such lanelets become undrivable).
//! 6. **Centreline** from the aligned borders, built as Lanelet2's `calculateCenterline` does:
//!    a walk along both borders appending midpoints of (left vertex, right vertex) pairs,
//!    always taking the nearest admissible next vertex of either border (details in
//!    `geom::centreline`); arc length by [`Polyline::new`]; [`Lane::width`] is the outline's
//!    area divided by the centreline length. The inverted lane of a two-way lanelet takes the
//!    lanelet's centreline reversed, as Lanelet2's inverted `ConstLanelet` does. A *degenerate*
//!    lanelet, whose borders are the same nodes or which is narrower than
//!    [`MIN_LANELET_WIDTH`], is kept (Lanelet2 loads it too) and named in
//!    [`Lanelet2Report::problems`].
//! 7. **Successors** as Lanelet2's routing graph (`geometry::follows` + `canPass`): B follows A
//!    when A's left border ends at the node where B's left border starts and A's right border
//!    ends where B's right border starts (node ids), both drivable; sorted by lane index.
//! 8. **Neighbours** as `geometry::leftOf`: B is A's left neighbour when A's left border is
//!    B's right border (the same node sequence, in the same direction), both drivable.
//!    [`Neighbour::change_allowed`] is Lanelet2's `canChangeLane` over every way of the shared
//!    border (`lane_change*` tags, then `line_thin`/`line_thick` `dashed` both ways,
//!    `solid_dashed` / `dashed_solid` one way depending on the side and on whether the lane runs
//!    along or against the way, and `virtual` lines when
//!    [`Lanelet2Options::virtual_lane_change`]); solid lines and kerbs forbid it.
//! 9. **Markings** [`Lane::left_marking`] / [`Lane::right_marking`] from each border way's
//!    type/subtype (see `rules::marking`); a border made of ways with different markings takes
//!    the marking covering most of its length.
//! 10. **Regulatory elements**: every `right_of_way` element becomes a [`RightOfWay`] in
//!     [`MapMeta::right_of_way`] (roles `right_of_way`, `yield`, `ref_line`); lanes of `yield`
//!     lanelets get [`Lane::yields`]. A lanelet's reference to an element may use the role
//!     `regulatory_element` or the empty role. `speed_limit` elements give
//!     [`Lane::speed_limit`] from the referred traffic sign (`de274-50` → 50 km/h); otherwise a
//!     `speed_limit` tag, otherwise the German defaults (`rules::default_speed_limit`).
//! 11. **Junctions** ([`Lane::in_junction`]), a heuristic since Lanelet2 has no junction
//!     element: a drivable lane is in a junction when (a) both its borders are `virtual`, or (b)
//!     its lanelet is a `yield` or `right_of_way` member of a `right_of_way` element, or (c) it
//!     starts at a split (some predecessor has two or more successors) *and* ends at a merge
//!     (some successor has two or more predecessors) — the shape of a path through a junction.
//!     [`Lane::roundabout`] stays false (Lanelet2 maps do not mark roundabouts).
//!
//! Bad input is an error naming the file and the element id: malformed XML (with line and
//! column), a lanelet pointing at a missing way or regulatory element, a way with a missing
//! node, a node without a valid lat/lon, a node, way or relation whose id repeats another's,
//! a lanelet whose `one_way` is not a boolean, a lanelet without a `left` or `right` member, a border with fewer than two distinct points, border ways that
//! do not connect, a regulatory element pointing at a missing lanelet.
//! [`Lanelet2Options::tolerant`] instead drops the offending element and lists it in
//! [`Lanelet2Report::problems`] (what `grit map info` wants).

mod geom;
mod osm;
mod rules;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt;
use std::path::{Path, PathBuf};

use serde::Serialize;

use self::geom::{Bound, Chained};
use self::osm::{MemberKind, Osm, Tags};
use super::utm::UtmProjector;
use super::{Lane, LaneIdx, LaneMap, MapError, MapMeta, MapSource, Marking, Neighbour, Polyline, RightOfWay};

/// Suffix of the name of the lane that drives a two-way lanelet against its direction.
pub const INVERTED_SUFFIX: &str = ":inv";

/// The lanelet id a lane was built from (its name without [`INVERTED_SUFFIX`]).
pub fn lanelet_id(lane_name: &str) -> &str {
    lane_name.strip_suffix(INVERTED_SUFFIX).unwrap_or(lane_name)
}

/// Options of [`load_lanelet2_with`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lanelet2Options {
    /// Whether a lane change across a `virtual` line is allowed (default true, as the project's
    /// lane-map issue asks). Lanelet2's Germany/vehicle rules say no (`laneChangeType` passes
    /// virtual lines only between lanelets and areas); set false to route exactly as
    /// Lanelet2/GRIT do.
    pub virtual_lane_change: bool,
    /// Drop broken elements (and report them) instead of failing (default false).
    pub tolerant: bool,
    /// Treat lanelets with more than one way on a side as Lanelet2's own loader does (default
    /// false): it logs "Lanelet has not exactly one left border" and gives them empty bounds,
    /// so GRIT (through `loadRobust`) can neither locate vehicles on them nor route through
    /// them. Here such lanelets keep their chained geometry but are not drivable (no
    /// successors, neighbours or junction flag) and are listed in
    /// [`Lanelet2Report::unusable_in_lanelet2`].
    pub lanelet2_borders: bool,
}

impl Default for Lanelet2Options {
    fn default() -> Self {
        Self {
            virtual_lane_change: true,
            tolerant: false,
            lanelet2_borders: false,
        }
    }
}

/// Which border of a lanelet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The `left` member(s).
    Left,
    /// The `right` member(s).
    Right,
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Side::Left => "left",
            Side::Right => "right",
        })
    }
}

/// A note about one border of one lanelet.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct BorderNote {
    /// The lanelet id.
    pub lanelet: String,
    /// Which border.
    pub side: Side,
    /// How many member ways the border has.
    pub ways: usize,
}

/// What the loader found and tolerated in a Lanelet2 file (for `grit map info`).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Lanelet2Report {
    /// The file.
    pub path: PathBuf,
    /// The projection origin (lat, lon), degrees.
    pub origin: [f64; 2],
    /// The UTM zone every node was projected in (the origin's).
    pub utm_zone: u8,
    /// `<node>` elements (not deleted).
    pub nodes: usize,
    /// `<way>` elements (not deleted).
    pub ways: usize,
    /// `<relation>` elements (not deleted).
    pub relations: usize,
    /// Elements skipped because they carry `action='delete'`.
    pub deleted_elements: usize,
    /// Relations with `type=lanelet`, all subtypes.
    pub lanelets: usize,
    /// Lanelets per `subtype` (`""` when missing).
    pub lanelets_by_subtype: BTreeMap<String, usize>,
    /// Lanelets a vehicle may use.
    pub drivable_lanelets: usize,
    /// Drivable lanelets also drivable against their direction (each adds an `:inv` lane).
    pub two_way_lanelets: usize,
    /// Lanes in the map (lanelets kept + inverted lanes).
    pub lanes: usize,
    /// Regulatory elements per `subtype`.
    pub regulatory_elements: BTreeMap<String, usize>,
    /// Relations with `type=multipolygon` (areas; not turned into lanes).
    pub areas: usize,
    /// Borders made of more than one way (chained in member order).
    pub chained_borders: Vec<BorderNote>,
    /// Ways taken against their node order while chaining.
    pub reversed_ways: usize,
    /// Borders reversed by Lanelet2's `align` so that both run in driving direction.
    pub aligned_borders: Vec<BorderNote>,
    /// Borders with fewer than two distinct points (only in tolerant mode; the lanelet is
    /// dropped).
    pub empty_borders: Vec<BorderNote>,
    /// Lanelets Lanelet2's loader would leave with empty bounds (more than one way on a side),
    /// whether or not [`Lanelet2Options::lanelet2_borders`] made them undrivable here.
    pub unusable_in_lanelet2: Vec<String>,
    /// Ways no relation refers to.
    pub unreferenced_ways: Vec<i64>,
    /// Relation members with an empty role (accepted as regulatory-element references in
    /// lanelets, otherwise ignored).
    pub empty_role_members: usize,
    /// Other things tolerated or dropped, one sentence each, naming the element.
    pub problems: Vec<String>,
}

impl Lanelet2Report {
    /// What was read, as aligned `key: value` lines under a `Lanelet2:` heading (as
    /// `grit map info` prints them), without the problems ([`Self::problems`]).
    pub fn facts(&self) -> String {
        let plural = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        let list = |m: &BTreeMap<String, usize>| -> String {
            let v: Vec<String> = m
                .iter()
                .map(|(k, v)| format!("{}: {v}", if k.is_empty() { "(none)" } else { k }))
                .collect();
            if v.is_empty() {
                String::new()
            } else {
                format!(" ({})", v.join(", "))
            }
        };
        let mut s = String::new();
        s.push_str(&format!("Lanelet2:         UTM zone {}\n", self.utm_zone));
        s.push_str(&format!(
            "  elements:       {}, {}, {} ({} skipped)\n",
            plural(self.nodes, "node", "nodes"),
            plural(self.ways, "way", "ways"),
            plural(self.relations, "relation", "relations"),
            plural(self.deleted_elements, "deleted element", "deleted elements")
        ));
        s.push_str(&format!(
            "  lanelets:       {}{}; {} drivable, {} two-way\n",
            self.lanelets,
            list(&self.lanelets_by_subtype),
            self.drivable_lanelets,
            self.two_way_lanelets
        ));
        s.push_str(&format!(
            "  regulatory:     {}{}; {}\n",
            self.regulatory_elements.values().sum::<usize>(),
            list(&self.regulatory_elements),
            plural(self.areas, "area", "areas")
        ));
        s.push_str(&format!(
            "  borders:        {} chained ({} reversed), {} aligned, {} empty\n",
            self.chained_borders.len(),
            plural(self.reversed_ways, "way", "ways"),
            self.aligned_borders.len(),
            self.empty_borders.len()
        ));
        s.push_str(&format!(
            "  bounds lost:    {} Lanelet2's own loader leaves without bounds\n",
            plural(self.unusable_in_lanelet2.len(), "lanelet", "lanelets")
        ));
        s.push_str(&format!(
            "  unreferenced:   {}; {} with an empty role\n",
            plural(self.unreferenced_ways.len(), "way", "ways"),
            plural(self.empty_role_members, "member", "members")
        ));
        s
    }
}

impl fmt::Display for Lanelet2Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{}: origin ({}, {})",
            self.path.display(),
            self.origin[0],
            self.origin[1]
        )?;
        f.write_str(&self.facts())?;
        for p in &self.problems {
            writeln!(f, "  problem: {p}")?;
        }
        Ok(())
    }
}

/// Loads a Lanelet2 map with the default [`Lanelet2Options`], projecting nodes relative to
/// `origin` = (lat, lon) in degrees.
pub fn load_lanelet2(path: &Path, origin: [f64; 2]) -> Result<LaneMap, MapError> {
    load_lanelet2_with(path, origin, &Lanelet2Options::default()).map(|(m, _)| m)
}

/// Loads a Lanelet2 map and reports what was found and tolerated.
pub fn load_lanelet2_with(
    path: &Path,
    origin: [f64; 2],
    options: &Lanelet2Options,
) -> Result<(LaneMap, Lanelet2Report), MapError> {
    let text = std::fs::read_to_string(path).map_err(|source| MapError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_lanelet2(&text, path, origin, options)
}

/// [`load_lanelet2_with`] on text already in memory; `path` is used in messages and
/// [`MapMeta::path`].
pub fn parse_lanelet2(
    text: &str,
    path: &Path,
    origin: [f64; 2],
    options: &Lanelet2Options,
) -> Result<(LaneMap, Lanelet2Report), MapError> {
    let proj = UtmProjector::new(origin).map_err(|e| MapError::Invalid {
        path: path.to_path_buf(),
        element: "origin",
        id: format!("{},{}", origin[0], origin[1]),
        message: e.to_string(),
    })?;
    let mut report = Lanelet2Report {
        path: path.to_path_buf(),
        origin,
        utm_zone: proj.zone,
        ..Default::default()
    };
    let osm = osm::parse(text, path, &proj, options.tolerant, &mut report)?;
    if let Some(km) = far_from_origin_km(&osm) {
        let msg = format!(
            "the map's nodes lie {km:.0} km (median) from the origin {}, {}: is it the site's \
             origin, as lat,lon in that order? (the projection distorts lengths far from it)",
            origin[0], origin[1]
        );
        tracing::warn!("{}: {msg}", path.display());
        report.problems.push(msg);
    }
    let mut b = Builder {
        path,
        osm: &osm,
        options,
        report,
    };
    let (lanes, right_of_way) = b.build()?;
    let mut report = b.report;
    report.lanes = lanes.len();
    let meta = MapMeta {
        path: path.to_path_buf(),
        lefthand: false,
        net_offset: [0.0, 0.0],
        origin: Some(origin),
        right_of_way,
    };
    let map = LaneMap::new(MapSource::Lanelet2, meta, lanes)?;
    Ok((map, report))
}

/// Median distance (m) of a map's nodes from the projection origin beyond which the origin is
/// taken for a wrong one: a site's map spans a few hundred metres around its origin.
pub const FAR_FROM_ORIGIN: f64 = 20_000.0;

/// The median distance of the nodes from the origin in km, when beyond [`FAR_FROM_ORIGIN`].
fn far_from_origin_km(osm: &osm::Osm) -> Option<f64> {
    let mut d: Vec<f64> = osm.nodes.values().map(|p| p.x.hypot(p.y)).collect();
    if d.is_empty() {
        return None;
    }
    let mid = d.len() / 2;
    let (_, m, _) = d.select_nth_unstable_by(mid, f64::total_cmp);
    (*m > FAR_FROM_ORIGIN).then_some(*m / 1000.0)
}

/// The lanes built from one lanelet id (one, or two for a two-way lanelet), in `map`.
pub fn lanes_of_lanelet(map: &LaneMap, lanelet: &str) -> Vec<LaneIdx> {
    map.lanes
        .iter()
        .enumerate()
        .filter(|(_, l)| lanelet_id(&l.name) == lanelet)
        .map(|(i, _)| i as LaneIdx)
        .collect()
}

/// A lanelet after its borders were built.
struct Lanelet<'a> {
    id: i64,
    tags: &'a Tags,
    left: Bound,
    right: Bound,
    /// Regulatory elements it references (existing relations).
    regelems: Vec<i64>,
    drivable: bool,
}

/// A lanelet narrower than this (m) is degenerate (named in [`Lanelet2Report::problems`]): its
/// borders coincide, within the 1 cm at which border ways are joined.
pub const MIN_LANELET_WIDTH: f64 = 0.01;

/// Why a lanelet of width `width` (its outline's area over its centreline's length) is
/// degenerate, if it is: its left and right borders run through the same nodes (in either
/// direction), or its width is under [`MIN_LANELET_WIDTH`].
fn degenerate(ll: &Lanelet<'_>, width: f64) -> Option<String> {
    let ways = |b: &Bound| {
        b.pieces
            .iter()
            .map(|p| p.way.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let reversed: Vec<i64> = ll.right.nodes.iter().rev().copied().collect();
    if ll.left.nodes == ll.right.nodes || ll.left.nodes == reversed {
        let (l, r) = (ways(&ll.left), ways(&ll.right));
        return Some(if l == r {
            format!("its left and right borders are the same (way {l}), so it has zero width")
        } else {
            format!(
                "its left border (way {l}) and its right border (way {r}) run through the same \
                 nodes, so it has zero width"
            )
        });
    }
    // NaN (no length to divide by) is degenerate too.
    if width.is_nan() {
        return Some("no width: its borders have no length to measure it by".to_string());
    }
    (width < MIN_LANELET_WIDTH).then(|| {
        format!("narrower than {MIN_LANELET_WIDTH} m ({width:.4} m): its left and right borders coincide")
    })
}

/// One directed lane before it becomes a [`Lane`].
struct Directed {
    lanelet: usize,
    inverted: bool,
    left: Bound,
    right: Bound,
}

struct Builder<'a> {
    path: &'a Path,
    osm: &'a Osm,
    options: &'a Lanelet2Options,
    report: Lanelet2Report,
}

impl<'a> Builder<'a> {
    fn invalid(&self, element: &'static str, id: i64, message: String) -> MapError {
        MapError::Invalid {
            path: self.path.to_path_buf(),
            element,
            id: id.to_string(),
            message,
        }
    }

    fn dangling(&self, element: &'static str, id: i64, missing: String) -> MapError {
        MapError::Dangling {
            path: self.path.to_path_buf(),
            element,
            id: id.to_string(),
            missing,
        }
    }

    /// Fails, or in tolerant mode records `err` as a problem and returns Ok(()) so the caller
    /// can drop the element.
    fn fail_or_note(&mut self, err: MapError, what: &str) -> Result<(), MapError> {
        if self.options.tolerant {
            let msg = err.to_string();
            let msg = msg
                .strip_prefix(&format!("{}: ", self.path.display()))
                .unwrap_or(&msg)
                .to_string();
            self.report.problems.push(format!("{msg}; {what}"));
            Ok(())
        } else {
            Err(err)
        }
    }

    fn tags_of(&self, rel: i64) -> Option<&'a Tags> {
        self.osm.relations.get(&rel).map(|r| &r.tags)
    }

    fn build(&mut self) -> Result<(Vec<Lane>, Vec<RightOfWay>), MapError> {
        let osm = self.osm;
        // Ways referenced by any relation.
        let referenced: BTreeSet<i64> = osm
            .relations
            .values()
            .flat_map(|r| r.members.iter())
            .filter(|m| m.kind == MemberKind::Way)
            .map(|m| m.id)
            .collect();
        self.report.unreferenced_ways = osm
            .ways
            .keys()
            .filter(|w| !referenced.contains(w))
            .copied()
            .collect();

        let mut lanelets: Vec<Lanelet<'a>> = Vec::new();
        let mut regelem_ids: Vec<i64> = Vec::new();
        for &rid in &osm.relation_order {
            let rel = &osm.relations[&rid];
            match rel.tags.get("type").map(String::as_str) {
                Some("lanelet") => {
                    self.report.lanelets += 1;
                    let sub = rel.tags.get("subtype").cloned().unwrap_or_default();
                    *self.report.lanelets_by_subtype.entry(sub).or_insert(0) += 1;
                    if let Some(ll) = self.lanelet(rid)? {
                        lanelets.push(ll);
                    }
                }
                Some("regulatory_element") => {
                    let sub = rel.tags.get("subtype").cloned().unwrap_or_default();
                    *self.report.regulatory_elements.entry(sub).or_insert(0) += 1;
                    regelem_ids.push(rid);
                }
                Some("multipolygon") => self.report.areas += 1,
                _ => {}
            }
        }

        // Directed lanes.
        let mut directed: Vec<Directed> = Vec::new();
        let mut lanes_of: HashMap<i64, Vec<LaneIdx>> = HashMap::new();
        for (k, ll) in lanelets.iter().enumerate() {
            let two_way = ll.drivable && rules::inverted_is_driving_dir(ll.tags);
            if ll.drivable {
                self.report.drivable_lanelets += 1;
            }
            let entry = lanes_of.entry(ll.id).or_default();
            entry.push(directed.len() as LaneIdx);
            directed.push(Directed {
                lanelet: k,
                inverted: false,
                left: ll.left.clone(),
                right: ll.right.clone(),
            });
            if two_way {
                self.report.two_way_lanelets += 1;
                entry.push(directed.len() as LaneIdx);
                directed.push(Directed {
                    lanelet: k,
                    inverted: true,
                    left: ll.right.reversed(),
                    right: ll.left.reversed(),
                });
            }
        }

        // Regulatory elements.
        let mut right_of_way: Vec<RightOfWay> = Vec::new();
        let mut speed_of_regelem: HashMap<i64, f64> = HashMap::new();
        for &rid in &regelem_ids {
            let rel = &osm.relations[&rid];
            let subtype = rel.tags.get("subtype").map(String::as_str).unwrap_or("");
            match subtype {
                "right_of_way" => {
                    let mut row = RightOfWay {
                        id: rid.to_string(),
                        ..Default::default()
                    };
                    for m in &rel.members {
                        match (m.kind, m.role.as_str()) {
                            (MemberKind::Relation, role @ ("right_of_way" | "yield")) => {
                                let is_lanelet = self
                                    .tags_of(m.id)
                                    .map(|t| t.get("type").map(String::as_str) == Some("lanelet"));
                                match (is_lanelet, lanes_of.get(&m.id)) {
                                    (Some(true), Some(ls)) => {
                                        let list = if role == "yield" {
                                            &mut row.yielding
                                        } else {
                                            &mut row.priority
                                        };
                                        list.extend(ls.iter().copied());
                                    }
                                    // A lanelet dropped in tolerant mode.
                                    (Some(true), None) => {}
                                    (Some(false), _) => self.report.problems.push(format!(
                                        "regulatory_element {rid}: `{role}` member relation {} is \
                                         not a lanelet; ignored",
                                        m.id
                                    )),
                                    (None, _) => {
                                        let err = self.dangling(
                                            "regulatory_element",
                                            rid,
                                            format!(
                                                "lanelet {} (regulatory element at line {})",
                                                m.id, rel.line
                                            ),
                                        );
                                        self.fail_or_note(err, "member ignored")?;
                                    }
                                }
                            }
                            (MemberKind::Way, "ref_line") => match osm.ways.get(&m.id) {
                                Some((w, _)) => {
                                    row.ref_lines.push(w.nodes.iter().map(|n| osm.nodes[n]).collect())
                                }
                                None => {
                                    let err = self.dangling(
                                        "regulatory_element",
                                        rid,
                                        format!("way {} (regulatory element at line {})", m.id, rel.line),
                                    );
                                    self.fail_or_note(err, "member ignored")?;
                                }
                            },
                            _ => {}
                        }
                    }
                    row.priority.sort_unstable();
                    row.priority.dedup();
                    row.yielding.sort_unstable();
                    row.yielding.dedup();
                    right_of_way.push(row);
                }
                "speed_limit" => {
                    let sign = rel
                        .members
                        .iter()
                        .filter(|m| m.kind == MemberKind::Way && m.role == "refers")
                        .filter_map(|m| osm.ways.get(&m.id))
                        .filter_map(|(w, _)| w.tags.get("subtype"))
                        .find_map(|s| rules::sign_velocity(s));
                    match sign {
                        Some(v) => {
                            speed_of_regelem.insert(rid, v);
                        }
                        None => self.report.problems.push(format!(
                            "regulatory_element {rid}: speed_limit without a readable traffic \
                             sign; the lanelets keep their default speed limit"
                        )),
                    }
                }
                _ => {}
            }
        }
        let row_index: HashMap<i64, usize> = right_of_way
            .iter()
            .enumerate()
            .map(|(i, r)| (r.id.parse::<i64>().expect("written from an i64"), i))
            .collect();

        // Lanes with geometry, markings, speed limits.
        let mut lanes: Vec<Lane> = Vec::with_capacity(directed.len());
        for (idx, d) in directed.iter().enumerate() {
            let ll = &lanelets[d.lanelet];
            // As in Lanelet2, an inverted lanelet's centreline is the lanelet's own centreline
            // reversed (not one built from the reversed borders, which can differ).
            let closed_start = ll.left.nodes[0] == ll.right.nodes[0];
            let (mut centre, width) = geom::centreline(&ll.left.points, &ll.right.points, closed_start);
            if d.inverted {
                centre.reverse();
            } else if let Some(why) = degenerate(ll, width) {
                self.report.problems.push(format!(
                    "lanelet {} (line {}): degenerate: {why}; kept (as Lanelet2 keeps it), but no \
                     vehicle can be located on it",
                    ll.id, osm.relations[&ll.id].line
                ));
            }
            let speed_limit = ll
                .regelems
                .iter()
                .find_map(|r| speed_of_regelem.get(r).copied())
                .or_else(|| rules::default_speed_limit(ll.tags));
            for r in &ll.regelems {
                if let Some(&i) = row_index.get(r) {
                    right_of_way[i].referenced_by.push(idx as LaneIdx);
                }
            }
            lanes.push(Lane {
                name: if d.inverted {
                    format!("{}{INVERTED_SUFFIX}", ll.id)
                } else {
                    ll.id.to_string()
                },
                edge: None,
                centreline: Polyline::new(centre),
                left_border: d.left.points.clone(),
                right_border: d.right.points.clone(),
                width,
                speed_limit,
                successors: Vec::new(),
                predecessors: Vec::new(),
                left: None,
                right: None,
                in_junction: false,
                roundabout: false,
                yields: false,
                drivable: ll.drivable,
                left_marking: self.marking(&d.left, true),
                right_marking: self.marking(&d.right, false),
            });
        }

        // Successors (geometry::follows on node ids) among drivable lanes.
        let drivable = |i: usize| lanelets[directed[i].lanelet].drivable;
        let mut by_start: HashMap<(i64, i64), Vec<LaneIdx>> = HashMap::new();
        for (i, d) in directed.iter().enumerate() {
            if drivable(i) {
                by_start
                    .entry((d.left.nodes[0], d.right.nodes[0]))
                    .or_default()
                    .push(i as LaneIdx);
            }
        }
        for (i, d) in directed.iter().enumerate() {
            if !drivable(i) {
                continue;
            }
            let key = (*d.left.nodes.last().unwrap(), *d.right.nodes.last().unwrap());
            if let Some(next) = by_start.get(&key) {
                let mut s: Vec<LaneIdx> = next.iter().copied().filter(|&j| j as usize != i).collect();
                s.sort_unstable();
                lanes[i].successors = s;
            }
        }

        // Neighbours (geometry::leftOf: same border, same direction) among drivable lanes.
        let mut by_right: HashMap<&[i64], Vec<LaneIdx>> = HashMap::new();
        let mut by_left: HashMap<&[i64], Vec<LaneIdx>> = HashMap::new();
        for (i, d) in directed.iter().enumerate() {
            if drivable(i) {
                by_right
                    .entry(d.right.nodes.as_slice())
                    .or_default()
                    .push(i as LaneIdx);
                by_left
                    .entry(d.left.nodes.as_slice())
                    .or_default()
                    .push(i as LaneIdx);
            }
        }
        for (i, d) in directed.iter().enumerate() {
            if !drivable(i) {
                continue;
            }
            let pick = |m: &HashMap<&[i64], Vec<LaneIdx>>, key: &[i64]| {
                m.get(key)
                    .and_then(|v| v.iter().copied().filter(|&j| j as usize != i).min())
            };
            if let Some(j) = pick(&by_right, &d.left.nodes) {
                lanes[i].left = Some(Neighbour {
                    lane: j,
                    change_allowed: self.change_allowed(&d.left, true),
                });
            }
            if let Some(j) = pick(&by_left, &d.right.nodes) {
                lanes[i].right = Some(Neighbour {
                    lane: j,
                    change_allowed: self.change_allowed(&d.right, false),
                });
            }
        }

        // Yield flags and junction membership.
        let mut in_row: BTreeSet<LaneIdx> = BTreeSet::new();
        for row in &right_of_way {
            for &l in &row.yielding {
                lanes[l as usize].yields = true;
            }
            in_row.extend(row.yielding.iter().chain(&row.priority).copied());
        }
        let mut preds: Vec<usize> = vec![0; lanes.len()];
        for l in &lanes {
            for &s in &l.successors {
                preds[s as usize] += 1;
            }
        }
        let mut pred_lists: Vec<Vec<usize>> = vec![Vec::new(); lanes.len()];
        for (i, l) in lanes.iter().enumerate() {
            for &s in &l.successors {
                pred_lists[s as usize].push(i);
            }
        }
        let junction: Vec<bool> = (0..lanes.len())
            .map(|i| {
                let l = &lanes[i];
                if !l.drivable {
                    return false;
                }
                let both_virtual = l.left_marking == Marking::Virtual && l.right_marking == Marking::Virtual;
                let starts_at_split = pred_lists[i].iter().any(|&p| lanes[p].successors.len() >= 2);
                let ends_at_merge = l.successors.iter().any(|&s| preds[s as usize] >= 2);
                both_virtual || in_row.contains(&(i as LaneIdx)) || (starts_at_split && ends_at_merge)
            })
            .collect();
        for (l, j) in lanes.iter_mut().zip(junction) {
            l.in_junction = j;
        }
        Ok((lanes, right_of_way))
    }

    /// Reads one lanelet relation: its borders, chained and aligned, and its regulatory
    /// element references. `Ok(None)` when tolerant mode drops it.
    fn lanelet(&mut self, rid: i64) -> Result<Option<Lanelet<'a>>, MapError> {
        let osm = self.osm;
        let rel = &osm.relations[&rid];
        let mut sides: [Vec<i64>; 2] = [Vec::new(), Vec::new()];
        let mut regelems = Vec::new();
        for m in &rel.members {
            match (m.kind, m.role.as_str()) {
                (MemberKind::Way, "left") => sides[0].push(m.id),
                (MemberKind::Way, "right") => sides[1].push(m.id),
                (MemberKind::Relation, "regulatory_element" | "") => {
                    if osm.relations.contains_key(&m.id) {
                        regelems.push(m.id);
                    } else {
                        let err = self.dangling(
                            "lanelet",
                            rid,
                            format!("regulatory element {} (lanelet at line {})", m.id, rel.line),
                        );
                        self.fail_or_note(err, "reference ignored")?;
                    }
                }
                (MemberKind::Way, "centerline") => {}
                (_, role) => self.report.problems.push(format!(
                    "lanelet {rid}: member {} with role `{role}` ignored",
                    m.id
                )),
            }
        }
        let mut bounds: Vec<Bound> = Vec::with_capacity(2);
        for (k, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            let ids = &sides[k];
            let note = BorderNote {
                lanelet: rid.to_string(),
                side,
                ways: ids.len(),
            };
            if ids.is_empty() {
                let err = self.invalid(
                    "lanelet",
                    rid,
                    format!("has no `{side}` member way (line {})", rel.line),
                );
                self.fail_or_note(err, "lanelet dropped")?;
                return Ok(None);
            }
            let mut ways: Vec<(i64, &[i64])> = Vec::with_capacity(ids.len());
            for &w in ids {
                match osm.ways.get(&w) {
                    Some((way, _)) if way.nodes.is_empty() => {
                        let err = self.invalid(
                            "lanelet",
                            rid,
                            format!("{side} border way {w} has no nodes (line {})", rel.line),
                        );
                        self.report.empty_borders.push(note.clone());
                        self.fail_or_note(err, "lanelet dropped")?;
                        return Ok(None);
                    }
                    Some((way, _)) => ways.push((w, way.nodes.as_slice())),
                    None => {
                        let err =
                            self.dangling("lanelet", rid, format!("way {w} (lanelet at line {})", rel.line));
                        self.fail_or_note(err, "lanelet dropped")?;
                        return Ok(None);
                    }
                }
            }
            let Chained {
                bound,
                reversed_ways,
                gaps,
            } = geom::chain(&ways, &osm.nodes);
            if let Some(g) = gaps.first() {
                let err = self.invalid(
                    "lanelet",
                    rid,
                    format!(
                        "{side} border: way {} does not connect to way {} ({:.3} m apart, line {})",
                        g.next, g.after, g.distance, rel.line
                    ),
                );
                self.fail_or_note(err, "ways joined anyway")?;
            }
            if bound.points.len() < 2 {
                let err = self.invalid(
                    "lanelet",
                    rid,
                    format!(
                        "{side} border has fewer than two distinct points (line {})",
                        rel.line
                    ),
                );
                self.report.empty_borders.push(note);
                self.fail_or_note(err, "lanelet dropped")?;
                return Ok(None);
            }
            if ids.len() > 1 {
                self.report.chained_borders.push(note);
            }
            self.report.reversed_ways += reversed_ways;
            bounds.push(bound);
        }
        // `one_way` (and its `one_way:<participant>` overrides) must be booleans: Lanelet2 reads
        // any other value (a typo such as `maybe`) as one-way without a word.
        for (k, v) in rel
            .tags
            .iter()
            .filter(|(k, _)| *k == "one_way" || k.starts_with("one_way:"))
        {
            if rules::as_bool(v).is_none() {
                let err = MapError::Invalid {
                    path: self.path.to_path_buf(),
                    element: "relation",
                    id: rid.to_string(),
                    message: format!(
                        "tag {k}={v:?} is not a boolean (yes/no, true/false or an integer; line {})",
                        rel.line
                    ),
                };
                self.fail_or_note(err, "read as one-way, as Lanelet2 does")?;
            }
        }
        let multi_way = sides[0].len() > 1 || sides[1].len() > 1;
        if multi_way {
            self.report.unusable_in_lanelet2.push(rid.to_string());
        }
        let mut right = bounds.pop().unwrap();
        let mut left = bounds.pop().unwrap();
        let (fl, fr) = geom::align(&mut left, &mut right);
        for (flipped, side, n) in [
            (fl, Side::Left, sides[0].len()),
            (fr, Side::Right, sides[1].len()),
        ] {
            if flipped {
                self.report.aligned_borders.push(BorderNote {
                    lanelet: rid.to_string(),
                    side,
                    ways: n,
                });
            }
        }
        Ok(Some(Lanelet {
            id: rid,
            tags: &rel.tags,
            left,
            right,
            regelems,
            drivable: rules::can_pass(&rel.tags) && !(multi_way && self.options.lanelet2_borders),
        }))
    }

    fn way_tags(&self, way: i64) -> &'a Tags {
        &self.osm.ways[&way].0.tags
    }

    /// The marking of a border seen from its lane: the marking covering most of its length.
    fn marking(&self, bound: &Bound, left: bool) -> Marking {
        let mut acc: Vec<(Marking, f64)> = Vec::new();
        for piece in &bound.pieces {
            let m = rules::marking(self.way_tags(piece.way), left, piece.reversed);
            let len = bound.piece_length(piece);
            match acc.iter_mut().find(|(k, _)| *k == m) {
                Some((_, l)) => *l += len,
                None => acc.push((m, len)),
            }
        }
        acc.iter()
            .fold(None, |best: Option<(Marking, f64)>, &(m, l)| match best {
                Some((_, bl)) if bl >= l => best,
                _ => Some((m, l)),
            })
            .map(|(m, _)| m)
            .unwrap_or_default()
    }

    /// Whether a lane may cross its `left` (or right) border: every way of it must allow it.
    fn change_allowed(&self, bound: &Bound, left: bool) -> bool {
        bound.pieces.iter().all(|p| {
            let c = rules::lane_change(self.way_tags(p.way), p.reversed, self.options.virtual_lane_change);
            if left {
                c.to_left
            } else {
                c.to_right
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Point;

    fn osm_with(points: &[(f64, f64)]) -> osm::Osm {
        let mut o = osm::Osm::default();
        for (i, &(x, y)) in points.iter().enumerate() {
            o.nodes.insert(i as i64 + 1, Point::new(x, y));
        }
        o
    }

    /// The median node distance decides, and only beyond the limit: exactly 20 km is not far.
    #[test]
    fn far_from_origin_is_strictly_beyond_the_limit_by_the_median() {
        assert_eq!(far_from_origin_km(&osm_with(&[])), None);
        assert_eq!(far_from_origin_km(&osm_with(&[(FAR_FROM_ORIGIN, 0.0)])), None);
        assert_eq!(
            far_from_origin_km(&osm_with(&[(0.0, FAR_FROM_ORIGIN + 500.0)])),
            Some(20.5)
        );
        // Two of three nodes near the origin: the median is near, whatever the third.
        let near = osm_with(&[(1.0, 0.0), (0.0, 2.0), (1e6, 0.0)]);
        assert_eq!(far_from_origin_km(&near), None);
        let far = osm_with(&[(1.0, 0.0), (3e4, 4e4), (1e6, 0.0)]);
        assert_eq!(far_from_origin_km(&far), Some(50.0));
    }

    fn border(nodes: &[i64], y: f64) -> Bound {
        Bound {
            nodes: nodes.to_vec(),
            points: nodes.iter().map(|&n| Point::new(n as f64, y)).collect(),
            pieces: vec![],
        }
    }

    /// Narrower than 1 cm is degenerate; exactly 1 cm is not; no width (NaN) is; borders
    /// through the same nodes are, whatever the width.
    #[test]
    fn degenerate_lanelets_by_width_and_by_shared_nodes() {
        let tags = osm::Tags::new();
        let ll = |left: Bound, right: Bound| Lanelet {
            id: 7,
            tags: &tags,
            left,
            right,
            regelems: vec![],
            drivable: true,
        };
        let apart = ll(border(&[1, 2], 3.0), border(&[3, 4], 0.0));
        assert_eq!(degenerate(&apart, 3.0), None);
        assert_eq!(degenerate(&apart, MIN_LANELET_WIDTH), None);
        let why = degenerate(&apart, MIN_LANELET_WIDTH * 0.99).expect("narrow");
        assert!(why.contains("narrower than 0.01 m"), "{why}");
        let why = degenerate(&apart, f64::NAN).expect("no width");
        assert!(why.contains("no width"), "{why}");
        let same = ll(border(&[1, 2], 0.0), border(&[1, 2], 0.0));
        assert!(degenerate(&same, 3.0).expect("same nodes").contains("zero width"));
        let reversed = ll(border(&[1, 2], 0.0), border(&[2, 1], 0.0));
        assert!(degenerate(&reversed, 3.0)
            .expect("reversed nodes")
            .contains("zero width"));
    }
}
