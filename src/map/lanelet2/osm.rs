//! The OSM XML layer of a Lanelet2 map: nodes (projected), ways and relations with their tags,
//! read with roxmltree. No Lanelet2 semantics here beyond skipping deleted elements.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use super::Lanelet2Report;
use crate::map::utm::UtmProjector;
use crate::map::{MapError, Point};

/// Tags of an element, sorted by key.
pub(crate) type Tags = BTreeMap<String, String>;

/// A way: its node ids in file order and its tags.
#[derive(Debug, Clone)]
pub(crate) struct Way {
    pub nodes: Vec<i64>,
    pub tags: Tags,
}

/// What a relation member points at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MemberKind {
    Node,
    Way,
    Relation,
    /// A type other than node/way/relation (kept so it can be reported).
    Other,
}

/// One `<member>` of a relation.
#[derive(Debug, Clone)]
pub(crate) struct Member {
    pub kind: MemberKind,
    pub id: i64,
    pub role: String,
}

/// A relation: members in file order and tags.
#[derive(Debug, Clone)]
pub(crate) struct Relation {
    pub members: Vec<Member>,
    pub tags: Tags,
    /// 1-based line of the element in the file (for messages).
    pub line: u32,
}

/// Everything read from the file.
#[derive(Debug, Default)]
pub(crate) struct Osm {
    /// Projected node positions, local metres.
    pub nodes: HashMap<i64, Point>,
    /// Ways by id, with the 1-based line of each.
    pub ways: BTreeMap<i64, (Way, u32)>,
    /// Relations by id.
    pub relations: BTreeMap<i64, Relation>,
    /// Relation ids in file order (lanes follow the file's order of lanelets).
    pub relation_order: Vec<i64>,
}

fn parse_id(path: &Path, element: &'static str, raw: Option<&str>, line: u32) -> Result<i64, MapError> {
    let raw = raw.ok_or_else(|| MapError::Invalid {
        path: path.to_path_buf(),
        element,
        id: format!("(line {line})"),
        message: "has no `id` attribute".into(),
    })?;
    raw.trim().parse::<i64>().map_err(|_| MapError::Invalid {
        path: path.to_path_buf(),
        element,
        id: raw.to_string(),
        message: format!("id is not an integer (line {line})"),
    })
}

/// The `ref` of a `<nd>` or `<member>` child (`child`) of element `owner`: the error names the
/// owner, the child, its line and what is wrong with the reference.
fn parse_ref(
    path: &Path,
    element: &'static str,
    owner: i64,
    child: &str,
    raw: Option<&str>,
    line: u32,
) -> Result<i64, MapError> {
    let bad = |message: String| MapError::Invalid {
        path: path.to_path_buf(),
        element,
        id: owner.to_string(),
        message,
    };
    let raw = raw.ok_or_else(|| bad(format!("<{child}> (line {line}) has no `ref` attribute")))?;
    raw.trim().parse::<i64>().map_err(|_| {
        bad(format!(
            "<{child} ref={raw:?}> (line {line}): ref is not an integer"
        ))
    })
}

fn tags_of(node: roxmltree::Node<'_, '_>) -> Tags {
    node.children()
        .filter(|c| c.has_tag_name("tag"))
        .filter_map(|c| Some((c.attribute("k")?.to_string(), c.attribute("v")?.to_string())))
        .collect()
}

/// Parses the XML text and projects every node with `proj`. Tolerant mode records bad nodes
/// and ways in `report.problems` and drops them instead of failing.
pub(crate) fn parse(
    text: &str,
    path: &Path,
    proj: &UtmProjector,
    tolerant: bool,
    report: &mut Lanelet2Report,
) -> Result<Osm, MapError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| MapError::Xml {
        path: path.to_path_buf(),
        message: crate::util::xml_error_message(&e, text),
    })?;
    let root = doc.root_element();
    if !root.has_tag_name("osm") {
        return Err(MapError::Invalid {
            path: path.to_path_buf(),
            element: "osm",
            id: String::new(),
            message: format!("the root element is <{}>, expected <osm>", root.tag_name().name()),
        });
    }
    // Byte offsets where lines start, for 1-based line numbers in messages
    // (`Document::text_pos_at` rescans the text on every call).
    let line_starts: Vec<usize> = std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let line_of = |n: roxmltree::Node<'_, '_>| -> u32 {
        line_starts.partition_point(|&start| start <= n.range().start) as u32
    };
    let mut osm = Osm::default();
    let mut raw_ways: Vec<(i64, Vec<i64>, Tags, u32)> = Vec::new();
    for el in root.children().filter(|c| c.is_element()) {
        let kind = el.tag_name().name();
        if !matches!(kind, "node" | "way" | "relation") {
            continue;
        }
        let line = line_of(el);
        let element: &'static str = match kind {
            "node" => "node",
            "way" => "way",
            _ => "relation",
        };
        let id = parse_id(path, element, el.attribute("id"), line)?;
        if el.attribute("action") == Some("delete") {
            report.deleted_elements += 1;
            continue;
        }
        match kind {
            "node" => {
                report.nodes += 1;
                let coord = |name: &str| -> Result<f64, String> {
                    let v = el
                        .attribute(name)
                        .ok_or_else(|| format!("has no `{name}` attribute (line {line})"))?;
                    let x = v
                        .trim()
                        .parse::<f64>()
                        .map_err(|_| format!("`{name}` = {v:?} is not a number (line {line})"))?;
                    if x.is_finite() {
                        Ok(x)
                    } else {
                        Err(format!("`{name}` = {v:?} is not finite (line {line})"))
                    }
                };
                let projected = coord("lat").and_then(|lat| {
                    let lon = coord("lon")?;
                    proj.forward(lat, lon).map_err(|e| format!("{e} (line {line})"))
                });
                match projected {
                    Ok([x, y]) => {
                        if osm.nodes.insert(id, Point::new(x, y)).is_some() {
                            duplicate_id(path, "node", id, line, tolerant, report)?;
                        }
                    }
                    Err(message) if tolerant => {
                        report
                            .problems
                            .push(format!("node {id}: {message}; node dropped"));
                    }
                    Err(message) => {
                        return Err(MapError::Invalid {
                            path: path.to_path_buf(),
                            element: "node",
                            id: id.to_string(),
                            message,
                        })
                    }
                }
            }
            "way" => {
                report.ways += 1;
                let mut nodes = Vec::new();
                for nd in el.children().filter(|c| c.has_tag_name("nd")) {
                    let r = parse_ref(path, "way", id, "nd", nd.attribute("ref"), line_of(nd))?;
                    nodes.push(r);
                }
                raw_ways.push((id, nodes, tags_of(el), line));
            }
            _ => {
                report.relations += 1;
                let mut members = Vec::new();
                for m in el.children().filter(|c| c.has_tag_name("member")) {
                    let r = parse_ref(path, "relation", id, "member", m.attribute("ref"), line_of(m))?;
                    let kind = match m.attribute("type") {
                        Some("node") => MemberKind::Node,
                        Some("way") => MemberKind::Way,
                        Some("relation") => MemberKind::Relation,
                        _ => MemberKind::Other,
                    };
                    let role = m.attribute("role").unwrap_or("").to_string();
                    if role.is_empty() {
                        report.empty_role_members += 1;
                    }
                    members.push(Member { kind, id: r, role });
                }
                let rel = Relation {
                    members,
                    tags: tags_of(el),
                    line,
                };
                if osm.relations.insert(id, rel).is_some() {
                    duplicate_id(path, "relation", id, line, tolerant, report)?;
                } else {
                    osm.relation_order.push(id);
                }
            }
        }
    }
    // Ways after all nodes so that node order in the file does not matter.
    for (id, nodes, tags, line) in raw_ways {
        if let Some(missing) = nodes.iter().find(|n| !osm.nodes.contains_key(n)) {
            if tolerant {
                report.problems.push(format!(
                    "way {id}: refers to missing node {missing} (line {line}); way dropped"
                ));
                continue;
            }
            return Err(MapError::Dangling {
                path: path.to_path_buf(),
                element: "way",
                id: id.to_string(),
                missing: format!("node {missing} (way at line {line})"),
            });
        }
        if osm.ways.insert(id, (Way { nodes, tags }, line)).is_some() {
            duplicate_id(path, "way", id, line, tolerant, report)?;
        }
    }
    Ok(osm)
}

/// A node, way or relation whose id repeats an earlier one's (at `line`): an error, or in
/// tolerant mode a problem (the last one is used).
fn duplicate_id(
    path: &Path,
    element: &'static str,
    id: i64,
    line: u32,
    tolerant: bool,
    report: &mut Lanelet2Report,
) -> Result<(), MapError> {
    if !tolerant {
        return Err(MapError::Invalid {
            path: path.to_path_buf(),
            element,
            id: id.to_string(),
            message: format!("duplicate id (line {line})"),
        });
    }
    report
        .problems
        .push(format!("{element} {id}: duplicate id, the last one is used"));
    Ok(())
}
