//! Conflict relations between lanes, computed once per map by [`LaneMap::new`](super::LaneMap::new).
//!
//! Only drivable lanes take part. For every pair of lanes `(a, b)` whose bounding boxes
//! (centreline and both borders) overlap:
//! - [`ConflictKind::Crossing`]: each point where the two centrelines cross. Touching at a
//!   point that is an end point of both centrelines (a split or a merge) is not a crossing, and a
//!   lane never crosses its own successor or predecessor.
//! - A lane and its own reverse (a two-way lanelet's `:inv` lane: the same centreline point for
//!   point reversed) have no conflict: they are one lanelet in Lanelet2 and in the reference.
//! - [`ConflictKind::Overlap`]: the lane areas (polygon of left border + reversed right border)
//!   intersect with area > [`OVERLAP_MIN_AREA`] (GRIT's > 1 m², `reference-grit.md` §2.1),
//!   the centrelines do not cross, and the lanes are neither successor/predecessor of each other,
//!   nor lateral neighbours, nor a split (sharing a predecessor, which GRIT excludes). Point =
//!   centroid of the intersection; arc lengths = projection of that centroid on each centreline.
//!
//! And for every lane with several drivable predecessors, each pair of those predecessors gets a
//! [`ConflictKind::Merge`] at the start of the shared successor (`s_self`/`s_other` = the
//! lengths of the two predecessors, i.e. their ends).
//!
//! Every conflict is stored on both lanes (with `s_self`/`s_other` swapped), and each lane's list
//! is sorted by `(s_self, other, kind)`.

use super::{Conflict, ConflictKind, Lane, LaneIdx, Point, Vector};
use geo::{Area, BooleanOps, Centroid};

/// Minimum intersection area (m²) for an [`ConflictKind::Overlap`].
pub const OVERLAP_MIN_AREA: f64 = 1.0;

/// Tolerance (metres) for "at an end point" and for de-duplicating crossing points.
const EPS: f64 = 1e-3;

/// An axis-aligned bounding box.
#[derive(Debug, Clone, Copy)]
struct Bbox {
    min: Point,
    max: Point,
}

impl Bbox {
    fn of<'a>(pts: impl Iterator<Item = &'a Point>) -> Bbox {
        let mut b = Bbox {
            min: Point::new(f64::INFINITY, f64::INFINITY),
            max: Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        };
        for p in pts {
            b.min.x = b.min.x.min(p.x);
            b.min.y = b.min.y.min(p.y);
            b.max.x = b.max.x.max(p.x);
            b.max.y = b.max.y.max(p.y);
        }
        b
    }

    fn intersects(&self, o: &Bbox) -> bool {
        self.min.x <= o.max.x && o.min.x <= self.max.x && self.min.y <= o.max.y && o.min.y <= self.max.y
    }
}

/// Computes the conflicts of every lane (see the module docs).
pub fn compute(lanes: &[Lane]) -> Vec<Vec<Conflict>> {
    let mut out: Vec<Vec<Conflict>> = vec![Vec::new(); lanes.len()];
    let drivable: Vec<usize> = (0..lanes.len()).filter(|&i| lanes[i].drivable).collect();
    let boxes: Vec<Bbox> = lanes
        .iter()
        .map(|l| {
            Bbox::of(
                l.centreline
                    .points
                    .iter()
                    .chain(&l.left_border)
                    .chain(&l.right_border),
            )
        })
        .collect();
    let polys: Vec<Option<geo::Polygon<f64>>> = lanes.iter().map(polygon).collect();

    // Sweep over x: sort by min x, compare with lanes starting before this one's max x.
    let mut order = drivable.clone();
    order.sort_by(|&a, &b| boxes[a].min.x.total_cmp(&boxes[b].min.x).then(a.cmp(&b)));
    for (k, &a) in order.iter().enumerate() {
        for &b in &order[k + 1..] {
            if boxes[b].min.x > boxes[a].max.x {
                break;
            }
            if !boxes[a].intersects(&boxes[b]) {
                continue;
            }
            let (a, b) = (a.min(b), a.max(b));
            if is_reverse_of(&lanes[a], &lanes[b]) {
                continue;
            }
            pair_conflicts(lanes, &polys, a, b, &mut out);
        }
    }

    // Merges.
    for lane in lanes {
        let preds: Vec<LaneIdx> = lane
            .predecessors
            .iter()
            .copied()
            .filter(|&p| lanes[p as usize].drivable)
            .collect();
        if !lane.drivable || preds.len() < 2 {
            continue;
        }
        let point = lane.centreline.points[0];
        for (i, &a) in preds.iter().enumerate() {
            for &b in &preds[i + 1..] {
                let (la, lb) = (lanes[a as usize].length(), lanes[b as usize].length());
                add(&mut out, a, b, ConflictKind::Merge, point, la, lb);
            }
        }
    }

    for cs in &mut out {
        cs.sort_by(|x, y| {
            x.s_self
                .total_cmp(&y.s_self)
                .then(x.other.cmp(&y.other))
                .then((x.kind as u8).cmp(&(y.kind as u8)))
        });
        cs.dedup_by(|x, y| x.other == y.other && x.kind == y.kind && (x.point - y.point).norm() < EPS);
    }
    out
}

/// Whether `b` is `a` driven the other way: the same strip of road (a two-way Lanelet2
/// lanelet and its `:inv` lane), centreline point for point reversed. Such a pair is one
/// lanelet in Lanelet2 and in the reference, so it has no conflict (its centrelines "cross"
/// all along, at arbitrary points).
fn is_reverse_of(a: &Lane, b: &Lane) -> bool {
    let (pa, pb) = (&a.centreline.points, &b.centreline.points);
    pa.len() == pb.len()
        && pa
            .iter()
            .zip(pb.iter().rev())
            .all(|(p, q)| (*p - *q).norm() < EPS)
}

fn add(
    out: &mut [Vec<Conflict>],
    a: LaneIdx,
    b: LaneIdx,
    kind: ConflictKind,
    point: Point,
    s_a: f64,
    s_b: f64,
) {
    out[a as usize].push(Conflict {
        other: b,
        kind,
        point,
        s_self: s_a,
        s_other: s_b,
    });
    out[b as usize].push(Conflict {
        other: a,
        kind,
        point,
        s_self: s_b,
        s_other: s_a,
    });
}

fn pair_conflicts(
    lanes: &[Lane],
    polys: &[Option<geo::Polygon<f64>>],
    a: usize,
    b: usize,
    out: &mut [Vec<Conflict>],
) {
    let (la, lb) = (&lanes[a], &lanes[b]);
    let (ia, ib) = (a as LaneIdx, b as LaneIdx);
    let linked = la.successors.contains(&ib) || lb.successors.contains(&ia);
    if linked {
        return;
    }
    let crossings = centreline_crossings(la, lb);
    let crossed = !crossings.is_empty();
    for (p, sa, sb) in crossings {
        add(out, ia, ib, ConflictKind::Crossing, p, sa, sb);
    }
    if crossed {
        return;
    }
    let neighbours = [la.left, la.right].iter().flatten().any(|n| n.lane == ib)
        || [lb.left, lb.right].iter().flatten().any(|n| n.lane == ia);
    let split = la.predecessors.iter().any(|p| lb.predecessors.contains(p));
    if neighbours || split {
        return;
    }
    let (Some(pa), Some(pb)) = (&polys[a], &polys[b]) else {
        return;
    };
    let inter = pa.intersection(pb);
    let area = inter.unsigned_area();
    if area > OVERLAP_MIN_AREA {
        if let Some(c) = inter.centroid() {
            let p = Point::new(c.x(), c.y());
            let sa = project_arc(&la.centreline.points, &la.centreline.arc, p);
            let sb = project_arc(&lb.centreline.points, &lb.centreline.arc, p);
            add(out, ia, ib, ConflictKind::Overlap, p, sa, sb);
        }
    }
}

/// The lane area as a polygon (left border forward, right border backward), or `None` when the
/// borders are missing or not finite.
fn polygon(lane: &Lane) -> Option<geo::Polygon<f64>> {
    if lane.left_border.len() < 2 || lane.right_border.len() < 2 {
        return None;
    }
    let ring: Vec<geo::Coord<f64>> = lane
        .left_border
        .iter()
        .chain(lane.right_border.iter().rev())
        .map(|p| geo::Coord { x: p.x, y: p.y })
        .collect();
    if ring.iter().any(|c| !c.x.is_finite() || !c.y.is_finite()) {
        return None;
    }
    Some(geo::Polygon::new(geo::LineString::new(ring), Vec::new()))
}

/// Crossing points of two centrelines with the arc length on each, de-duplicated, without
/// touches at points that are end points of both lines.
fn centreline_crossings(a: &Lane, b: &Lane) -> Vec<(Point, f64, f64)> {
    let (pa, aa) = (&a.centreline.points, &a.centreline.arc);
    let (pb, ab) = (&b.centreline.points, &b.centreline.arc);
    let (len_a, len_b) = (a.length(), b.length());
    let mut found: Vec<(Point, f64, f64)> = Vec::new();
    for i in 0..pa.len().saturating_sub(1) {
        let (p0, p1) = (pa[i], pa[i + 1]);
        let sa_box = Bbox::of([p0, p1].iter());
        for j in 0..pb.len().saturating_sub(1) {
            let (q0, q1) = (pb[j], pb[j + 1]);
            if !sa_box.intersects(&Bbox::of([q0, q1].iter())) {
                continue;
            }
            let Some((t, u)) = segment_intersection(p0, p1, q0, q1) else {
                continue;
            };
            let sa = aa[i] + t * (aa[i + 1] - aa[i]);
            let sb = ab[j] + u * (ab[j + 1] - ab[j]);
            let end_a = sa < EPS || sa > len_a - EPS;
            let end_b = sb < EPS || sb > len_b - EPS;
            if end_a && end_b {
                continue;
            }
            let p = p0 + (p1 - p0) * t;
            if found.iter().any(|(q, _, _)| (q - p).norm() < EPS) {
                continue;
            }
            found.push((p, sa, sb));
        }
    }
    found
}

/// Parameters `(t, u)` in [0, 1] where segments p0–p1 and q0–q1 intersect at a single point;
/// `None` when they do not, or are parallel.
fn segment_intersection(p0: Point, p1: Point, q0: Point, q1: Point) -> Option<(f64, f64)> {
    let r: Vector = p1 - p0;
    let s: Vector = q1 - q0;
    let denom = r.perp(&s);
    let scale = r.norm() * s.norm();
    if scale == 0.0 || denom.abs() <= 1e-12 * scale {
        return None;
    }
    let qp = q0 - p0;
    let t = qp.perp(&s) / denom;
    let u = qp.perp(&r) / denom;
    let tol = 1e-9;
    ((-tol..=1.0 + tol).contains(&t) && (-tol..=1.0 + tol).contains(&u))
        .then_some((t.clamp(0.0, 1.0), u.clamp(0.0, 1.0)))
}

/// Arc length of the closest point on a polyline to `p`.
pub(crate) fn project_arc(points: &[Point], arc: &[f64], p: Point) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    for i in 0..points.len().saturating_sub(1) {
        let (a, b) = (points[i], points[i + 1]);
        let d = b - a;
        let len2 = d.norm_squared();
        let t = if len2 > 0.0 {
            ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = a + d * t;
        let dist = (p - q).norm_squared();
        if dist < best.0 {
            best = (dist, arc[i] + t * (arc[i + 1] - arc[i]));
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_cross_in_the_middle() {
        let (t, u) = segment_intersection(
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(1.0, -1.0),
            Point::new(1.0, 3.0),
        )
        .unwrap();
        assert!((t - 0.5).abs() < 1e-12);
        assert!((u - 0.25).abs() < 1e-12);
    }

    #[test]
    fn parallel_and_disjoint_segments_do_not_cross() {
        let o = Point::new(0.0, 0.0);
        assert!(segment_intersection(
            o,
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
            Point::new(1.0, 1.0)
        )
        .is_none());
        assert!(segment_intersection(
            o,
            Point::new(1.0, 0.0),
            Point::new(2.0, -1.0),
            Point::new(2.0, 1.0)
        )
        .is_none());
    }

    #[test]
    fn projection_on_polyline() {
        let pts = vec![
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(10.0, 10.0),
        ];
        let arc = vec![0.0, 10.0, 20.0];
        assert!((project_arc(&pts, &arc, Point::new(4.0, 1.0)) - 4.0).abs() < 1e-12);
        assert!((project_arc(&pts, &arc, Point::new(12.0, 5.0)) - 15.0).abs() < 1e-12);
        assert!((project_arc(&pts, &arc, Point::new(-3.0, 0.0))).abs() < 1e-12);
    }
}
