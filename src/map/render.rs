//! Drawing a lane map as SVG (plain text, deterministic), for people to look at.
//!
//! Lanes are filled polygons of their borders (grey; junction lanes blue; roundabout lanes
//! orange; non-drivable lanes green), centrelines are thin lines with direction arrows, conflicts
//! small dots (crossing red, merge purple, overlap orange), goals circles of their radius with
//! their names. The y axis points up as in the map.

use super::{ConflictKind, Lane, LaneMap, MapError, Point};
use std::fmt::Write as _;
use std::path::Path;

/// A goal to draw: a point with a radius and a label.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalMark {
    /// The label (e.g. `G0`).
    pub name: String,
    /// The goal point in the map's local frame.
    pub point: Point,
    /// The goal radius (metres).
    pub radius: f64,
}

/// Spacing of direction arrows along a centreline (metres).
const ARROW_SPACING: f64 = 20.0;
/// The most direction arrows drawn on one centreline (a very long lane gets them farther apart,
/// so the SVG's size stays bounded by the number of lanes).
const MAX_ARROWS_PER_LANE: usize = 50;

/// Renders the map (and goals) as an SVG document.
pub fn render_svg(map: &LaneMap, goals: &[GoalMark]) -> String {
    let mut min = Point::new(f64::INFINITY, f64::INFINITY);
    let mut max = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut grow = |p: &Point, r: f64| {
        min.x = min.x.min(p.x - r);
        min.y = min.y.min(p.y - r);
        max.x = max.x.max(p.x + r);
        max.y = max.y.max(p.y + r);
    };
    for l in &map.lanes {
        for p in l
            .left_border
            .iter()
            .chain(&l.right_border)
            .chain(&l.centreline.points)
        {
            grow(p, 0.0);
        }
    }
    for g in goals {
        grow(&g.point, g.radius);
    }
    if !min.x.is_finite() {
        min = Point::new(0.0, 0.0);
        max = Point::new(10.0, 10.0);
    }
    let extent = (max.x - min.x).max(max.y - min.y).max(10.0);
    let margin = extent * 0.04;
    let header = extent * 0.08;
    let (w, h) = (
        max.x - min.x + 2.0 * margin,
        max.y - min.y + 2.0 * margin + header,
    );
    let font = extent / 70.0;
    // Map (x, y) to SVG coordinates (y down).
    let tx = |p: &Point| (p.x - min.x + margin, max.y - p.y + margin + header);
    let px = 1400.0_f64;
    let (pw, ph) = if w >= h {
        (px, px * h / w)
    } else {
        (px * w / h, px)
    };

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="{pw:.0}" height="{ph:.0}" viewBox="0 0 {w:.2} {h:.2}">
<rect x="0" y="0" width="{w:.2}" height="{h:.2}" fill="white"/>"#
    );
    // Title and legend.
    let n_conf: usize = map.conflicts.iter().map(|c| c.len()).sum::<usize>() / 2;
    // Lanelet2 maps mark no roundabouts: no count of them.
    let roundabout = match map.source {
        super::MapSource::Lanelet2 => String::new(),
        _ => format!(
            ", {} roundabout",
            map.lanes.iter().filter(|l| l.roundabout).count()
        ),
    };
    let title = format!(
        "{} — {} lanes ({} in junctions{roundabout}), {} conflicts",
        map.meta
            .path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        map.lanes.len(),
        map.lanes.iter().filter(|l| l.in_junction).count(),
        n_conf
    );
    // A scale bar at the right of the header: a round length (1, 2 or 5 × 10^k m) near a
    // fifth of the extent (the drawing's units are metres).
    let bar = scale_bar_length(extent / 5.0);
    let (bx1, by) = (w - margin, margin + font * 0.8);
    let bx0 = bx1 - bar;
    let _ = writeln!(
        s,
        r#"<g id="scale" stroke="black" stroke-width="{sw:.3}"><line x1="{bx0:.2}" y1="{by:.2}" x2="{bx1:.2}" y2="{by:.2}"/><line x1="{bx0:.2}" y1="{t0:.2}" x2="{bx0:.2}" y2="{t1:.2}"/><line x1="{bx1:.2}" y1="{t0:.2}" x2="{bx1:.2}" y2="{t1:.2}"/></g>
<text x="{tx:.2}" y="{ty:.2}" font-family="sans-serif" font-size="{fs:.2}" fill="black" text-anchor="end">{label} m</text>"#,
        sw = font * 0.12,
        t0 = by - font * 0.3,
        t1 = by + font * 0.3,
        tx = bx0 - font * 0.4,
        ty = by + font * 0.35,
        fs = font,
        label = crate::util::short_num(bar),
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.2}" y="{:.2}" font-family="sans-serif" font-size="{:.2}" fill="black">{}</text>"#,
        margin,
        margin + font * 1.2,
        font * 1.2,
        escape(&title)
    );
    let legend: [(&str, &str); 7] = [
        ("#c8c8c8", "lane"),
        ("#9ecae1", "junction lane"),
        ("#fdae6b", "roundabout lane"),
        ("#c7e9c0", "not drivable"),
        ("#d62728", "crossing"),
        ("#9467bd", "merge"),
        ("#ff7f0e", "overlap"),
    ];
    // Only what the map has: each lane class present, each kind of conflict present.
    let present = |i: usize, colour: &str| {
        if i < 4 {
            map.lanes.iter().any(|l| lane_colour(l) == colour)
        } else {
            let kind = [ConflictKind::Crossing, ConflictKind::Merge, ConflictKind::Overlap][i - 4];
            map.conflicts.iter().flatten().any(|c| c.kind == kind)
        }
    };
    let mut lx = margin;
    let ly = margin + font * 3.0;
    for (i, (colour, label)) in legend.iter().enumerate() {
        if !present(i, colour) {
            continue;
        }
        if i < 4 {
            let _ = writeln!(
                s,
                r##"<rect x="{lx:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{colour}" stroke="#666" stroke-width="{:.3}"/>"##,
                ly - font * 0.8,
                font * 1.6,
                font,
                font * 0.05
            );
        } else {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="{colour}"/>"#,
                lx + font * 0.8,
                ly - font * 0.3,
                font * 0.4
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{ly:.2}" font-family="sans-serif" font-size="{font:.2}">{label}</text>"#,
            lx + font * 2.0
        );
        lx += font * (2.8 + 0.6 * label.len() as f64);
    }

    // Lane areas: normal lanes first, then junction lanes on top.
    // Outlines thin against the lanes themselves: on a map kilometres across, extent / 2000
    // alone would draw centrelines wider than the lanes.
    let stroke = {
        let mut widths: Vec<f64> = map.lanes.iter().map(|l| l.width).filter(|w| *w > 0.0).collect();
        widths.sort_by(f64::total_cmp);
        let typical = widths.get(widths.len() / 2).copied().unwrap_or(3.5);
        (extent / 2000.0).min(typical / 25.0)
    };
    let mut order: Vec<usize> = (0..map.lanes.len()).collect();
    order.sort_by_key(|&i| (map.lanes[i].in_junction, map.lanes[i].drivable, i));
    s.push_str("<g id=\"lanes\">\n");
    for &i in &order {
        let l = &map.lanes[i];
        let pts: Vec<String> = l
            .left_border
            .iter()
            .chain(l.right_border.iter().rev())
            .map(|p| {
                let (x, y) = tx(p);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let _ = writeln!(
            s,
            r##"<polygon points="{}" fill="{}" fill-opacity="{}" stroke="#777" stroke-width="{stroke:.3}"><title>{}</title></polygon>"##,
            pts.join(" "),
            lane_colour(l),
            if l.in_junction { "0.55" } else { "1" },
            escape(&lane_title(i, l))
        );
    }
    s.push_str("</g>\n<g id=\"centrelines\">\n");
    let arrow = (extent / 150.0).clamp(0.6, 2.5);
    for &i in &order {
        let l = &map.lanes[i];
        let pts: Vec<String> = l
            .centreline
            .points
            .iter()
            .map(|p| {
                let (x, y) = tx(p);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let colour = if l.drivable { "#333" } else { "#4a7" };
        let dash = if l.in_junction {
            format!(r#" stroke-dasharray="{:.2},{:.2}""#, arrow * 0.6, arrow * 0.4)
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="{:.3}"{dash}/>"#,
            pts.join(" "),
            stroke * 3.0
        );
        // Arrows at every ARROW_SPACING metres, at least one in the middle.
        let len = l.length();
        let count = ((len / ARROW_SPACING).floor() as usize).clamp(1, MAX_ARROWS_PER_LANE);
        for k in 0..count {
            let at = len * (k as f64 + 0.5) / count as f64;
            let (p, dir) = point_at(l, at);
            let nrm = super::Vector::new(-dir.y, dir.x);
            let tip = p + dir * (arrow * 0.6);
            let b1 = p - dir * (arrow * 0.6) + nrm * (arrow * 0.4);
            let b2 = p - dir * (arrow * 0.6) - nrm * (arrow * 0.4);
            let (t, a, b) = (tx(&tip), tx(&b1), tx(&b2));
            let _ = writeln!(
                s,
                r#"<polygon points="{:.2},{:.2} {:.2},{:.2} {:.2},{:.2}" fill="{colour}"/>"#,
                t.0, t.1, a.0, a.1, b.0, b.1
            );
        }
    }
    s.push_str("</g>\n<g id=\"conflicts\">\n");
    let r = (extent / 400.0).clamp(0.2, 1.0);
    for (i, cs) in map.conflicts.iter().enumerate() {
        for c in cs.iter().filter(|c| (c.other as usize) > i) {
            let colour = match c.kind {
                ConflictKind::Crossing => "#d62728",
                ConflictKind::Merge => "#9467bd",
                ConflictKind::Overlap => "#ff7f0e",
            };
            let (x, y) = tx(&c.point);
            let _ = writeln!(
                s,
                r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r:.2}" fill="{colour}"><title>{:?} {} / {}</title></circle>"#,
                c.kind,
                escape(&map.lanes[i].name),
                escape(&map.lanes[c.other as usize].name)
            );
        }
    }
    s.push_str("</g>\n<g id=\"goals\">\n");
    for g in goals {
        let (x, y) = tx(&g.point);
        let _ = writeln!(
            s,
            r##"<circle cx="{x:.2}" cy="{y:.2}" r="{:.2}" fill="#2ca02c" fill-opacity="0.25" stroke="#1a7a1a" stroke-width="{:.3}"/>
<circle cx="{x:.2}" cy="{y:.2}" r="{:.2}" fill="#1a7a1a"/>
<text x="{:.2}" y="{:.2}" font-family="sans-serif" font-weight="bold" font-size="{:.2}" fill="#1a7a1a">{}</text>"##,
            g.radius.max(0.0),
            stroke * 4.0,
            r,
            x + g.radius.max(r) + font * 0.3,
            y - g.radius.max(r) * 0.5,
            font * 1.3,
            escape(&g.name)
        );
    }
    s.push_str("</g>\n</svg>\n");
    s
}

/// The largest length of the form 1, 2 or 5 × 10^k (metres) not above `at_most` (1 m at least).
fn scale_bar_length(at_most: f64) -> f64 {
    if !(at_most.is_finite() && at_most > 1.0) {
        return 1.0;
    }
    let decade = 10f64.powf(at_most.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&l| l <= at_most)
        .unwrap_or(decade)
}

/// Renders the map and writes it atomically to `path`.
pub fn write_svg(map: &LaneMap, goals: &[GoalMark], path: &Path) -> Result<(), MapError> {
    let svg = render_svg(map, goals);
    crate::util::write_bytes_atomic(path, svg.as_bytes()).map_err(|e| MapError::Io {
        path: e.path,
        source: e.source,
    })
}

fn lane_colour(l: &Lane) -> &'static str {
    if !l.drivable {
        "#c7e9c0"
    } else if l.roundabout {
        "#fdae6b"
    } else if l.in_junction {
        "#9ecae1"
    } else {
        "#c8c8c8"
    }
}

fn lane_title(i: usize, l: &Lane) -> String {
    let mut t = format!("lane {} (#{i}), {:.2} m", l.name, l.length());
    if l.in_junction {
        t.push_str(", junction");
    }
    if l.roundabout {
        t.push_str(", roundabout");
    }
    if l.yields {
        t.push_str(", yields");
    }
    t
}

/// The point and unit direction at arc length `s` along a lane's centreline.
fn point_at(l: &Lane, s: f64) -> (Point, super::Vector) {
    let pts = &l.centreline.points;
    let arc = &l.centreline.arc;
    let mut dir = super::Vector::new(1.0, 0.0);
    for i in 0..pts.len().saturating_sub(1) {
        let seg = pts[i + 1] - pts[i];
        let len = arc[i + 1] - arc[i];
        if len <= 1e-9 {
            continue;
        }
        dir = seg / seg.norm();
        if s <= arc[i + 1] || i + 2 == pts.len() {
            let t = ((s - arc[i]) / len).clamp(0.0, 1.0);
            return (pts[i] + seg * t, dir);
        }
    }
    (pts[0], dir)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    #[test]
    fn scale_bars_are_round_lengths_not_above_the_room() {
        for (room, want) in [
            (28.0, 20.0),
            (10.0, 10.0),
            (9.9, 5.0),
            (3.0, 2.0),
            (1234.0, 1000.0),
            (0.5, 1.0),
        ] {
            assert_eq!(super::scale_bar_length(room), want, "{room}");
        }
    }
}
