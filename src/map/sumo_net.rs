//! Reading SUMO `.net.xml` networks (as written by netconvert) into a [`LaneMap`].
//!
//! What is read (SUMO docs "Networks/SUMO Road Networks"; `sumo-libsumo.md` §7):
//! - `<net lefthand="true">`: left-hand traffic ([`MapMeta::lefthand`]).
//! - `<location netOffset="x,y">`: the shift netconvert applied; original frame = local − offset
//!   ([`MapMeta::net_offset`], [`LaneMap::to_original_frame`], [`SumoNetOptions::original_frame`]).
//! - Neighbours: lanes of the same edge; index + 1 is the left neighbour in right-hand nets and
//!   the right one in lefthand nets (index 0 is always the outermost lane). A change is allowed
//!   when the lane's `changeLeft`/`changeRight` (if present) names `passenger` or `all`, both
//!   lanes are drivable and the edge is not internal.
//! - Lengths are the geometric lengths of the shapes; SUMO's `length` attribute agrees for
//!   normal lanes but may differ for internal lanes.
//! - `<edge>` with `function` normal (default), `internal` or `connector`, and their `<lane>`s:
//!   `shape` (the centreline), `width` (default [`DEFAULT_LANE_WIDTH`]), `speed`, `allow`/`disallow`
//!   (drivable = passenger cars allowed), `changeLeft`/`changeRight` (lane-change permission).
//!   Edges of function `walkingarea` and `crossing`, and lanes that allow only pedestrians
//!   (sidewalks), are left out of the map; connections to or from them are ignored.
//! - `<connection from to fromLane toLane via state tl linkIndex>`: a lane's successors are the
//!   first internal lane of each connection (its `via`), an internal lane's successor is the next
//!   internal lane of the chain or the target lane. Connections without `via` link the lanes
//!   directly.
//! - Yielding ([`Lane::yields`]): a connection is minor when its `state` is `m`, `=`, `s`, `w`
//!   or `o`, or, for a traffic-light link, when some `<tlLogic>` phase gives it a minor green
//!   `g` (it must then give way, e.g. a permissive left turn). Every internal lane of a minor
//!   connection yields, and a normal lane yields when all its connections are minor (a minor
//!   approach, or a left-turn-only lane).
//! - Internal lanes are [`Lane::in_junction`], including those of simple nodes such as the node
//!   a `<split>` creates; lane changes are never allowed on them.
//! - `<roundabout edges>`: ring edges; their lanes, and the internal lanes of connections from a
//!   ring edge to a ring edge, are [`Lane::roundabout`].

use super::{Lane, LaneIdx, LaneMap, MapError, MapMeta, MapSource, Marking, Neighbour, Point, Polyline};
use roxmltree::Node;
use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};
use std::path::{Path, PathBuf};

/// SUMO's default lane width (metres) when a lane has no `width` attribute.
pub const DEFAULT_LANE_WIDTH: f64 = 3.2;

/// Options for [`load_sumo_net_with`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SumoNetOptions {
    /// Return all coordinates in the network's original frame (local − `netOffset`), as
    /// [`LaneMap::into_original_frame`] does; [`MapMeta::net_offset`] is then `[0, 0]`.
    pub original_frame: bool,
}

/// Reads a SUMO `.net.xml` file into a lane map (coordinates in the net's local frame).
pub fn load_sumo_net(path: &Path) -> Result<LaneMap, MapError> {
    load_sumo_net_with(path, SumoNetOptions::default())
}

/// Reads a SUMO `.net.xml` file into a lane map, with options.
pub fn load_sumo_net_with(path: &Path, options: SumoNetOptions) -> Result<LaneMap, MapError> {
    let text = std::fs::read_to_string(path).map_err(|source| MapError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let map = parse_sumo_net(&text, path)?;
    Ok(if options.original_frame {
        map.into_original_frame()
    } else {
        map
    })
}

/// Parses the text of a `.net.xml` file; `path` is only used in error messages and
/// [`MapMeta::path`].
pub fn parse_sumo_net(text: &str, path: &Path) -> Result<LaneMap, MapError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| MapError::Xml {
        path: path.to_path_buf(),
        message: crate::util::xml_error_message(&e, text),
    })?;
    Reader::new(path).read(&doc)
}

/// One `<connection>` between two kept lanes.
struct Conn {
    from: LaneIdx,
    to: LaneIdx,
    via: Option<LaneIdx>,
    minor: bool,
    from_edge: String,
    to_edge: String,
}

/// Per-lane facts that do not go into [`Lane`] but are needed while building.
struct LaneInfo {
    index: u32,
    change_left: bool,
    change_right: bool,
}

struct Reader {
    path: PathBuf,
}

/// What a lane id or `(edge, index)` refers to.
#[derive(Clone, Copy)]
enum Slot {
    Kept(LaneIdx),
    /// A pedestrian-only lane or a lane of a walking area or crossing: not in the map.
    Skipped,
}

impl Reader {
    fn new(path: &Path) -> Self {
        Self {
            path: path.to_path_buf(),
        }
    }

    fn invalid(&self, element: &'static str, id: &str, message: impl Into<String>) -> MapError {
        MapError::Invalid {
            path: self.path.clone(),
            element,
            id: id.to_string(),
            message: message.into(),
        }
    }

    fn dangling(&self, element: &'static str, id: &str, missing: String) -> MapError {
        MapError::Dangling {
            path: self.path.clone(),
            element,
            id: id.to_string(),
            missing,
        }
    }

    fn read(&self, doc: &roxmltree::Document) -> Result<LaneMap, MapError> {
        let root = doc.root_element();
        if root.tag_name().name() != "net" {
            return Err(self.invalid(
                "net",
                root.tag_name().name(),
                format!(
                    "root element is <{}>, expected <net> (is this a SUMO .net.xml file?)",
                    root.tag_name().name()
                ),
            ));
        }
        // SUMO's booleans: true/false, yes/no, on/off, 1/0, x/- in any case.
        let lefthand = match root.attribute("lefthand").map(str::to_ascii_lowercase).as_deref() {
            None | Some("false" | "no" | "off" | "0" | "-") => false,
            Some("true" | "yes" | "on" | "1" | "x") => true,
            Some(_) => {
                let v = root.attribute("lefthand").unwrap_or_default();
                return Err(self.invalid("net", "lefthand", format!("lefthand '{v}' is not true or false")));
            }
        };
        let mut net_offset = [0.0, 0.0];
        let mut lanes: Vec<Lane> = Vec::new();
        let mut infos: Vec<LaneInfo> = Vec::new();
        // Lane id -> slot, and edge id -> (lane index -> slot).
        let mut by_id: HashMap<String, Slot> = HashMap::new();
        let mut by_edge: HashMap<String, BTreeMap<u32, Slot>> = HashMap::new();
        let mut skipped_edges: HashSet<String> = HashSet::new();
        // Edge order as in the file, for neighbours.
        let mut edge_order: Vec<String> = Vec::new();
        let mut ring_edges: BTreeSet<String> = BTreeSet::new();
        // tl id -> link index -> has a minor-green phase.
        let mut tl_minor: HashMap<String, HashMap<usize, bool>> = HashMap::new();
        let mut conn_nodes: Vec<Node> = Vec::new();

        for node in root.children().filter(|n| n.is_element()) {
            match node.tag_name().name() {
                "location" => {
                    if let Some(off) = node.attribute("netOffset") {
                        let v = self.parse_xy(off).ok_or_else(|| {
                            self.invalid("location", "netOffset", format!("bad netOffset '{off}'"))
                        })?;
                        net_offset = [v.x, v.y];
                    }
                }
                "edge" => {
                    let id = node
                        .attribute("id")
                        .ok_or_else(|| self.invalid("edge", "?", "edge without id"))?;
                    if by_edge.contains_key(id) || skipped_edges.contains(id) {
                        return Err(self.invalid("edge", id, "duplicate edge id"));
                    }
                    let function = node.attribute("function").unwrap_or("normal");
                    if !matches!(
                        function,
                        "normal" | "internal" | "connector" | "crossing" | "walkingarea"
                    ) {
                        return Err(self.invalid(
                            "edge",
                            id,
                            format!(
                                "function '{function}' is not one of SUMO's edge functions (normal, \
                                 internal, connector, crossing, walkingarea)"
                            ),
                        ));
                    }
                    if matches!(function, "walkingarea" | "crossing") {
                        skipped_edges.insert(id.to_string());
                        continue;
                    }
                    let internal = function == "internal";
                    edge_order.push(id.to_string());
                    let slots = by_edge.entry(id.to_string()).or_default();
                    for ln in node
                        .children()
                        .filter(|n| n.is_element() && n.has_tag_name("lane"))
                    {
                        let (lane, info) = self.read_lane(ln, id, internal)?;
                        let lane_id = ln.attribute("id").unwrap_or_default().to_string();
                        if by_id.contains_key(&lane_id) {
                            return Err(self.invalid("lane", &lane_id, "duplicate lane id"));
                        }
                        let index = info.index;
                        if slots.contains_key(&index) {
                            return Err(self.invalid(
                                "lane",
                                &lane_id,
                                format!("index {index} is also another lane's of edge {id}"),
                            ));
                        }
                        let slot = match lane {
                            Some(lane) => {
                                let idx = lanes.len() as LaneIdx;
                                lanes.push(lane);
                                infos.push(info);
                                Slot::Kept(idx)
                            }
                            None => Slot::Skipped,
                        };
                        by_id.insert(lane_id, slot);
                        slots.insert(index, slot);
                    }
                }
                "connection" => conn_nodes.push(node),
                "roundabout" => {
                    for e in node.attribute("edges").unwrap_or("").split_whitespace() {
                        ring_edges.insert(e.to_string());
                    }
                }
                "tlLogic" => {
                    let id = node.attribute("id").unwrap_or("");
                    let links = tl_minor.entry(id.to_string()).or_default();
                    for ph in node
                        .children()
                        .filter(|n| n.is_element() && n.has_tag_name("phase"))
                    {
                        for (i, c) in ph.attribute("state").unwrap_or("").chars().enumerate() {
                            let e = links.entry(i).or_insert(false);
                            *e |= c == 'g';
                        }
                    }
                }
                _ => {}
            }
        }

        // Connections.
        let mut conns: Vec<Conn> = Vec::new();
        for node in conn_nodes {
            if let Some(c) = self.read_connection(node, &by_id, &by_edge, &skipped_edges, &tl_minor)? {
                conns.push(c);
            }
        }

        // Successors (dedup, source order).
        let is_internal: Vec<bool> = lanes.iter().map(|l| l.in_junction).collect();
        let push_succ = |lanes: &mut Vec<Lane>, a: LaneIdx, b: LaneIdx| {
            let s = &mut lanes[a as usize].successors;
            if !s.contains(&b) {
                s.push(b);
            }
        };
        for c in &conns {
            push_succ(&mut lanes, c.from, c.via.unwrap_or(c.to));
        }
        // A via chain whose internal hop is not listed ends at the target lane.
        for c in conns.iter().filter(|c| !is_internal[c.from as usize]) {
            if let Some(via) = c.via {
                let chain = chain_from(&lanes, &is_internal, via);
                if let Some(&last) = chain.last() {
                    if lanes[last as usize].successors.is_empty() {
                        push_succ(&mut lanes, last, c.to);
                    }
                }
            }
        }

        // Yield and roundabout facts along each connection's via chain.
        let mut normal_conns: BTreeMap<LaneIdx, (usize, usize)> = BTreeMap::new();
        for c in conns.iter().filter(|c| !is_internal[c.from as usize]) {
            let e = normal_conns.entry(c.from).or_insert((0, 0));
            e.0 += 1;
            if c.minor {
                e.1 += 1;
            }
            let ring = ring_edges.contains(&c.from_edge) && ring_edges.contains(&c.to_edge);
            let chain = match c.via {
                Some(via) => chain_from(&lanes, &is_internal, via),
                None => Vec::new(),
            };
            for l in chain {
                let lane = &mut lanes[l as usize];
                lane.yields |= c.minor;
                lane.roundabout |= ring;
            }
        }
        for (from, (n, minor)) in normal_conns {
            if n > 0 && n == minor {
                lanes[from as usize].yields = true;
            }
        }
        for lane in lanes.iter_mut() {
            if let Some(e) = &lane.edge {
                if ring_edges.contains(e) {
                    lane.roundabout = true;
                }
            }
        }

        // Left/right neighbours within each edge.
        for edge in &edge_order {
            let slots = &by_edge[edge];
            for (&index, &slot) in slots {
                let Slot::Kept(me) = slot else { continue };
                // `index` may be any u32 the file gives: the last one has no lane above it.
                let left_index = if lefthand {
                    index.checked_sub(1)
                } else {
                    index.checked_add(1)
                };
                let right_index = if lefthand {
                    index.checked_add(1)
                } else {
                    index.checked_sub(1)
                };
                let internal = lanes[me as usize].in_junction;
                let find = |i: Option<u32>| match i.and_then(|i| slots.get(&i)) {
                    Some(Slot::Kept(o)) => Some(*o),
                    _ => None,
                };
                let left = find(left_index);
                let right = find(right_index);
                let info = &infos[me as usize];
                let drivable = lanes[me as usize].drivable;
                let mk = |o: LaneIdx, perm: bool| Neighbour {
                    lane: o,
                    change_allowed: perm && !internal && drivable && lanes[o as usize].drivable,
                };
                let left_nb = left.map(|o| mk(o, info.change_left));
                let right_nb = right.map(|o| mk(o, info.change_right));
                let lane = &mut lanes[me as usize];
                lane.left = left_nb;
                lane.right = right_nb;
                lane.left_marking = marking(internal, left_nb, lefthand, true);
                lane.right_marking = marking(internal, right_nb, lefthand, false);
            }
        }

        if lanes.is_empty() {
            return Err(self.invalid(
                "net",
                "root",
                "no lanes (every <edge> is missing, pedestrian-only, a crossing or a walking area)",
            ));
        }
        let meta = MapMeta {
            path: self.path.clone(),
            lefthand,
            net_offset,
            origin: None,
            right_of_way: Vec::new(),
        };
        LaneMap::new(MapSource::SumoNet, meta, lanes)
    }

    /// Reads one `<lane>`; `None` for a pedestrian-only lane (left out of the map).
    fn read_lane(&self, ln: Node, edge: &str, internal: bool) -> Result<(Option<Lane>, LaneInfo), MapError> {
        let id = ln
            .attribute("id")
            .ok_or_else(|| self.invalid("edge", edge, "lane without id"))?;
        let index = match ln.attribute("index") {
            Some(s) => s
                .trim()
                .parse::<u32>()
                .map_err(|_| self.invalid("lane", id, format!("index '{s}' is not a lane index")))?,
            None => id
                .rsplit('_')
                .next()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| self.invalid("lane", id, "lane without index"))?,
        };
        let info = LaneInfo {
            index,
            change_left: permits_passenger_change(ln.attribute("changeLeft")),
            change_right: permits_passenger_change(ln.attribute("changeRight")),
        };
        let allow: Vec<&str> = ln
            .attribute("allow")
            .map(|s| s.split_whitespace().collect())
            .unwrap_or_default();
        let disallow: Vec<&str> = ln
            .attribute("disallow")
            .map(|s| s.split_whitespace().collect())
            .unwrap_or_default();
        if !allow.is_empty() && allow.iter().all(|c| *c == "pedestrian") {
            return Ok((None, info));
        }
        let drivable = if ln.attribute("allow").is_some() {
            allow.iter().any(|c| matches!(*c, "passenger" | "all"))
        } else {
            !disallow.iter().any(|c| matches!(*c, "passenger" | "all"))
        };
        let shape = ln
            .attribute("shape")
            .ok_or_else(|| self.invalid("lane", id, "lane has no shape"))?;
        let points = self.parse_shape(shape, id)?;
        if points.len() < 2 {
            return Err(self.invalid(
                "lane",
                id,
                format!("shape has {} point(s), at least 2 needed", points.len()),
            ));
        }
        let width = self.opt_f64(ln, "width", id)?.unwrap_or(DEFAULT_LANE_WIDTH);
        if width <= 0.0 {
            return Err(self.invalid("lane", id, format!("width {width} is not positive")));
        }
        // The borders lie width/2 beside the centreline: a width beyond any map puts them
        // beyond every coordinate the geometry (conflict polygons) can handle.
        if width > super::MAX_COORDINATE {
            return Err(self.invalid(
                "lane",
                id,
                format!(
                    "width {} m is beyond any map (at most {:e} m)",
                    ln.attribute("width").unwrap_or_default().trim(),
                    super::MAX_COORDINATE
                ),
            ));
        }
        let speed_limit = self.opt_f64(ln, "speed", id)?;
        if let Some(v) = speed_limit.filter(|&v| v <= 0.0) {
            return Err(self.invalid("lane", id, format!("speed {v} is not positive")));
        }
        let (left_border, right_border) = borders(&points, width);
        let lane = Lane {
            name: id.to_string(),
            edge: Some(edge.to_string()),
            centreline: Polyline::new(points),
            left_border,
            right_border,
            width,
            speed_limit,
            successors: Vec::new(),
            predecessors: Vec::new(),
            left: None,
            right: None,
            in_junction: internal,
            roundabout: false,
            yields: false,
            drivable,
            left_marking: Marking::Unknown,
            right_marking: Marking::Unknown,
        };
        Ok((Some(lane), info))
    }

    fn opt_f64(&self, n: Node, attr: &str, id: &str) -> Result<Option<f64>, MapError> {
        match n.attribute(attr) {
            None => Ok(None),
            Some(s) => match s.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Some(v)),
                _ => Err(self.invalid("lane", id, format!("{attr} '{s}' is not a number"))),
            },
        }
    }

    fn parse_xy(&self, s: &str) -> Option<Point> {
        let mut it = s.split(',').map(|t| t.trim().parse::<f64>());
        let x = it.next()?.ok()?;
        let y = it.next()?.ok()?;
        // An optional z is ignored.
        if let Some(z) = it.next() {
            z.ok()?;
        }
        let ok = |v: f64| v.is_finite() && v.abs() <= super::MAX_COORDINATE;
        if it.next().is_some() || !ok(x) || !ok(y) {
            return None;
        }
        Some(Point::new(x, y))
    }

    fn parse_shape(&self, s: &str, id: &str) -> Result<Vec<Point>, MapError> {
        s.split_whitespace()
            .map(|t| {
                self.parse_xy(t).ok_or_else(|| {
                    self.invalid(
                        "lane",
                        id,
                        format!(
                            "bad shape point '{t}' (expected x,y or x,y,z in metres, each finite and \
                         within ±{:e})",
                            super::MAX_COORDINATE
                        ),
                    )
                })
            })
            .collect()
    }

    fn read_connection(
        &self,
        node: Node,
        by_id: &HashMap<String, Slot>,
        by_edge: &HashMap<String, BTreeMap<u32, Slot>>,
        skipped_edges: &HashSet<String>,
        tl_minor: &HashMap<String, HashMap<usize, bool>>,
    ) -> Result<Option<Conn>, MapError> {
        let from = node.attribute("from").unwrap_or("");
        let to = node.attribute("to").unwrap_or("");
        let from_lane = node.attribute("fromLane").unwrap_or("");
        let to_lane = node.attribute("toLane").unwrap_or("");
        let cid = format!("{from}_{from_lane}->{to}_{to_lane}");
        if skipped_edges.contains(from) || skipped_edges.contains(to) {
            return Ok(None);
        }
        let lookup = |edge: &str, lane: &str| -> Result<Slot, MapError> {
            let index: u32 = lane.trim().parse().map_err(|_| {
                self.invalid("connection", &cid, format!("lane index '{lane}' is not a number"))
            })?;
            by_edge
                .get(edge)
                .and_then(|m| m.get(&index))
                .copied()
                .ok_or_else(|| self.dangling("connection", &cid, format!("lane {edge}_{index}")))
        };
        let f = lookup(from, from_lane)?;
        let t = lookup(to, to_lane)?;
        let v = match node.attribute("via") {
            Some(via) => Some(
                by_id
                    .get(via)
                    .copied()
                    .ok_or_else(|| self.dangling("connection", &cid, format!("via lane {via}")))?,
            ),
            None => None,
        };
        let (Slot::Kept(f), Slot::Kept(t)) = (f, t) else {
            return Ok(None);
        };
        let via = match v {
            None => None,
            Some(Slot::Kept(v)) => Some(v),
            Some(Slot::Skipped) => return Ok(None),
        };
        let state = node.attribute("state").unwrap_or("M");
        let tl_link = node.attribute("tl").and_then(|tl| {
            let idx: usize = node.attribute("linkIndex")?.parse().ok()?;
            tl_minor.get(tl)?.get(&idx).copied()
        });
        let minor = match tl_link {
            Some(minor_green) => minor_green,
            None => matches!(state, "m" | "=" | "s" | "w" | "o"),
        };
        Ok(Some(Conn {
            from: f,
            to: t,
            via,
            minor,
            from_edge: from.to_string(),
            to_edge: to.to_string(),
        }))
    }
}

/// The internal lanes of a via chain starting at `via` (bounded against cycles).
fn chain_from(lanes: &[Lane], is_internal: &[bool], via: LaneIdx) -> Vec<LaneIdx> {
    let mut chain = Vec::new();
    let mut cur = via;
    while is_internal[cur as usize] && chain.len() < 32 && !chain.contains(&cur) {
        chain.push(cur);
        match lanes[cur as usize].successors.first() {
            Some(&next) => cur = next,
            None => break,
        }
    }
    chain
}

/// Whether a SUMO `changeLeft`/`changeRight` value lets passenger cars change lanes (absent:
/// everyone may).
fn permits_passenger_change(attr: Option<&str>) -> bool {
    match attr {
        None => true,
        Some(s) => s.split_whitespace().any(|c| matches!(c, "passenger" | "all")),
    }
}

/// The marking of one side of a lane: virtual inside junctions; dashed/solid towards a
/// neighbour depending on lane-change permission; otherwise the outer side is a kerb and the
/// inner side (towards oncoming traffic) a solid line.
fn marking(internal: bool, nb: Option<Neighbour>, lefthand: bool, left_side: bool) -> Marking {
    if internal {
        return Marking::Virtual;
    }
    match nb {
        Some(n) if n.change_allowed => Marking::Dashed,
        Some(_) => Marking::Solid,
        None => {
            // The outer side is the right one in right-hand traffic.
            let outer = left_side == lefthand;
            if outer {
                Marking::Kerb
            } else {
                Marking::Solid
            }
        }
    }
}

/// Left and right borders of a lane: the centreline offset by ±width/2 (mitred joints, the
/// mitre length capped at 3 × the offset for very sharp corners).
pub fn borders(points: &[Point], width: f64) -> (Vec<Point>, Vec<Point>) {
    let h = width / 2.0;
    let normals = vertex_normals(points);
    let left = points.iter().zip(&normals).map(|(p, n)| p + n * h).collect();
    let right = points.iter().zip(&normals).map(|(p, n)| p - n * h).collect();
    (left, right)
}

/// Left-pointing offset direction at each vertex, scaled so that offset segments stay parallel
/// to the centreline segments (mitre), with zero-length segments skipped.
fn vertex_normals(points: &[Point]) -> Vec<super::Vector> {
    use super::Vector;
    let n = points.len();
    // Unit left normal of the segment starting at i (None for zero-length segments).
    let seg: Vec<Option<Vector>> = (0..n.saturating_sub(1))
        .map(|i| {
            let d = points[i + 1] - points[i];
            let len = d.norm();
            (len > 1e-9).then(|| Vector::new(-d.y, d.x) / len)
        })
        .collect();
    let any = seg
        .iter()
        .flatten()
        .next()
        .copied()
        .unwrap_or(Vector::new(0.0, 1.0));
    (0..n)
        .map(|i| {
            let before = seg[..i.min(seg.len())].iter().rev().flatten().next().copied();
            let after = seg[i.min(seg.len())..].iter().flatten().next().copied();
            match (before, after) {
                (Some(a), Some(b)) => {
                    let m = a + b;
                    let c = m.norm();
                    if c < 1e-9 {
                        a
                    } else {
                        let m = m / c;
                        // Mitre scale 1 / cos(half angle), capped.
                        let cos_half = m.dot(&a).max(1.0 / 3.0);
                        m / cos_half
                    }
                }
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => any,
            }
        })
        .collect()
}

impl LaneMap {
    /// A point of the local frame in the source's original frame (SUMO: local − `netOffset`).
    pub fn to_original_frame(&self, p: Point) -> Point {
        Point::new(p.x - self.meta.net_offset[0], p.y - self.meta.net_offset[1])
    }

    /// A point of the original frame in the local frame (SUMO: original + `netOffset`).
    pub fn from_original_frame(&self, p: Point) -> Point {
        Point::new(p.x + self.meta.net_offset[0], p.y + self.meta.net_offset[1])
    }

    /// The same map with every coordinate (centrelines, borders, conflict points) moved to the
    /// original frame; [`MapMeta::net_offset`] becomes `[0, 0]`. Arc lengths are unchanged.
    pub fn into_original_frame(mut self) -> LaneMap {
        let d = super::Vector::new(self.meta.net_offset[0], self.meta.net_offset[1]);
        if d == super::Vector::zeros() {
            return self;
        }
        for lane in &mut self.lanes {
            for p in lane
                .centreline
                .points
                .iter_mut()
                .chain(lane.left_border.iter_mut())
                .chain(lane.right_border.iter_mut())
            {
                *p -= d;
            }
        }
        for cs in &mut self.conflicts {
            for c in cs {
                c.point -= d;
            }
        }
        self.meta.net_offset = [0.0, 0.0];
        self
    }
}
