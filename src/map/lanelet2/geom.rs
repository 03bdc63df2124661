//! Lanelet geometry: borders chained from several ways, Lanelet2's `geometry::align`, the
//! centreline and the mean width.

use std::collections::HashMap;

use crate::map::Point;

/// Two border end points closer than this (metres) join even when their node ids differ.
pub(crate) const JOIN_TOLERANCE: f64 = 0.01;

/// One way inside a chained border.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Piece {
    /// The way id.
    pub way: i64,
    /// Whether the border runs against the way's node order here.
    pub reversed: bool,
    /// First and last index into [`Bound::nodes`] covered by this way (inclusive; joints are
    /// shared with the neighbouring piece).
    pub start: usize,
    pub end: usize,
}

/// A lanelet border: node ids and points in driving direction, and the ways it is made of.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Bound {
    pub nodes: Vec<i64>,
    pub points: Vec<Point>,
    pub pieces: Vec<Piece>,
}

impl Bound {
    /// The border in the opposite direction.
    pub fn reversed(&self) -> Bound {
        let n = self.nodes.len();
        let mut nodes = self.nodes.clone();
        nodes.reverse();
        let mut points = self.points.clone();
        points.reverse();
        let pieces = self
            .pieces
            .iter()
            .rev()
            .map(|p| Piece {
                way: p.way,
                reversed: !p.reversed,
                start: n - 1 - p.end,
                end: n - 1 - p.start,
            })
            .collect();
        Bound {
            nodes,
            points,
            pieces,
        }
    }

    /// Length of the part of the border covered by `piece`.
    pub fn piece_length(&self, piece: &Piece) -> f64 {
        (piece.start..piece.end)
            .map(|i| (self.points[i + 1] - self.points[i]).norm())
            .sum()
    }

    /// Appends a node unless it repeats the last one (same id, or the same place).
    fn push(&mut self, id: i64, p: Point) {
        if let (Some(&last_id), Some(last_p)) = (self.nodes.last(), self.points.last()) {
            if last_id == id || (p - last_p).norm() < 1e-9 {
                return;
            }
        }
        self.nodes.push(id);
        self.points.push(p);
    }
}

/// How the ways of a border failed to chain.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Gap {
    /// The way whose end the next one should have started at.
    pub after: i64,
    /// The way that does not connect.
    pub next: i64,
    /// Distance between the nearest ends, metres.
    pub distance: f64,
}

/// A chained border and what chaining had to do.
#[derive(Debug, Clone)]
pub(crate) struct Chained {
    pub bound: Bound,
    /// Ways taken against their node order so that they connect.
    pub reversed_ways: usize,
    /// Joints where the ways did not connect (joined anyway, in the nearer orientation).
    pub gaps: Vec<Gap>,
}

/// Chains the ways of one border in member order: each way must start where the previous one
/// ended (same node id, or within [`JOIN_TOLERANCE`]); a way that only *ends* there is taken
/// reversed. The first way is reversed when only its start touches the second way. Ways that
/// do not connect at all are joined anyway in the orientation with the nearer end and reported
/// as a [`Gap`]. Every way must have at least one node, and every node must be in `pos`.
pub(crate) fn chain(ways: &[(i64, &[i64])], pos: &HashMap<i64, Point>) -> Chained {
    let p = |id: &i64| pos[id];
    let touches = |a: i64, b: i64| a == b || (p(&a) - p(&b)).norm() < JOIN_TOLERANCE;
    let mut bound = Bound::default();
    let mut reversed_ways = 0;
    let mut gaps = Vec::new();
    for (k, &(way, nodes)) in ways.iter().enumerate() {
        let (first, last) = (nodes[0], nodes[nodes.len() - 1]);
        let reversed = if k == 0 {
            match ways.get(1) {
                Some(&(_, next)) => {
                    let (nf, nl) = (next[0], next[next.len() - 1]);
                    !(touches(last, nf) || touches(last, nl)) && (touches(first, nf) || touches(first, nl))
                }
                None => false,
            }
        } else {
            let end = *bound.nodes.last().expect("non-empty after the first way");
            if touches(first, end) {
                false
            } else if touches(last, end) {
                true
            } else {
                let (df, dl) = ((p(&first) - p(&end)).norm(), (p(&last) - p(&end)).norm());
                gaps.push(Gap {
                    after: ways[k - 1].0,
                    next: way,
                    distance: df.min(dl),
                });
                dl < df
            }
        };
        if reversed {
            reversed_ways += 1;
        }
        let ordered: Vec<i64> = if reversed {
            nodes.iter().rev().copied().collect()
        } else {
            nodes.to_vec()
        };
        let joins = k > 0 && touches(ordered[0], *bound.nodes.last().unwrap());
        let start = if joins {
            bound.nodes.len() - 1
        } else {
            bound.nodes.len()
        };
        for (i, id) in ordered.iter().enumerate() {
            if i == 0 && joins {
                continue; // the joint node is already there (same id or same place)
            }
            bound.push(*id, p(id));
        }
        let end = bound.nodes.len().saturating_sub(1).max(start);
        bound.pieces.push(Piece {
            way,
            reversed,
            start,
            end,
        });
    }
    Chained {
        bound,
        reversed_ways,
        gaps,
    }
}

/// Signed distance of `p` from the polyline, positive on its left, as Lanelet2's
/// `signedDistance`: the nearest segment (the first one at equal distance) decides the side,
/// with its correction when the nearest point is the segment's end vertex.
pub(crate) fn signed_distance(line: &[Point], p: Point) -> f64 {
    if line.len() == 1 {
        return (p - line[0]).norm();
    }
    let left_of = |a: Point, b: Point, q: Point| {
        let (u, v) = (b - a, q - a);
        u.x * v.y - u.y * v.x > 0.0
    };
    let mut best = (f64::INFINITY, 0usize, false);
    for i in 0..line.len() - 1 {
        let (a, b) = (line[i], line[i + 1]);
        let ab = b - a;
        let len2 = ab.norm_squared();
        let t = if len2 > 0.0 {
            ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = (p - (a + ab * t)).norm();
        if d < best.0 {
            best = (d, i, t >= 1.0);
        }
    }
    let (d, i, at_end) = best;
    let (a, b) = (line[i], line[i + 1]);
    let mut is_left = left_of(a, b, p);
    if at_end && i + 2 < line.len() {
        let c = line[i + 2];
        if is_left != left_of(b, c, p) && is_left == left_of(a, b, c) {
            is_left = !is_left;
        }
    }
    if is_left {
        d
    } else {
        -d
    }
}

fn middle_point(line: &[Point]) -> Point {
    if line.len() > 2 {
        line[line.len() / 2]
    } else {
        Point::from((line[0].coords + line[line.len() - 1].coords) * 0.5)
    }
}

/// Lanelet2's `geometry::align(left, right)`: the left border is reversed when the middle
/// point of the right border does not lie on its right; then the right border is reversed when
/// the middle point of the (possibly reversed) left border does not lie on its left. The middle
/// point is the vertex `len / 2` for more than two points, else the midpoint of the ends.
/// Returns whether (left, right) were reversed.
pub(crate) fn align(left: &mut Bound, right: &mut Bound) -> (bool, bool) {
    if (left.points.len() <= 1 && right.points.len() <= 1)
        || left.points.is_empty()
        || right.points.is_empty()
    {
        return (false, false);
    }
    let mut flipped = (false, false);
    let right_of_left = signed_distance(&left.points, middle_point(&right.points)) < 0.0;
    if !right_of_left && left.points.len() > 1 {
        *left = left.reversed();
        flipped.0 = true;
    }
    let left_of_right = signed_distance(&right.points, middle_point(&left.points)) > 0.0;
    if !left_of_right && right.points.len() > 1 {
        *right = right.reversed();
        flipped.1 = true;
    }
    flipped
}

/// Orientation of the triangle (a, b, c): > 0 counter-clockwise (c left of a→b).
fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Whether `q` lies on the segment a–b, given that the three are collinear.
fn on_segment(a: Point, b: Point, q: Point) -> bool {
    q.x >= a.x.min(b.x) && q.x <= a.x.max(b.x) && q.y >= a.y.min(b.y) && q.y <= a.y.max(b.y)
}

/// Whether two closed segments share at least one point (touching and collinear overlap
/// count, as for `boost::geometry::intersects`).
fn segments_intersect(a: (Point, Point), b: (Point, Point)) -> bool {
    let (p1, p2) = a;
    let (q1, q2) = b;
    let d1 = orient(q1, q2, p1);
    let d2 = orient(q1, q2, p2);
    let d3 = orient(p1, p2, q1);
    let d4 = orient(p1, p2, q2);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(q1, q2, p1))
        || (d2 == 0.0 && on_segment(q1, q2, p2))
        || (d3 == 0.0 && on_segment(p1, p2, q1))
        || (d4 == 0.0 && on_segment(p1, p2, q2))
}

fn midpoint(a: Point, b: Point) -> Point {
    Point::from((a.coords + b.coords) * 0.5)
}

/// The tests Lanelet2's centreline construction makes against the lanelet outline.
struct Outline<'a> {
    left: &'a [Point],
    right: &'a [Point],
    /// From the right border's start to the left border's start.
    entry: (Point, Point),
    /// From the left border's end to the right border's end.
    exit: (Point, Point),
}

impl<'a> Outline<'a> {
    fn segments(line: &'a [Point]) -> impl Iterator<Item = (Point, Point)> + 'a {
        line.windows(2).map(|w| (w[0], w[1]))
    }

    /// A centreline segment is blocked when it meets a border segment (other than one
    /// starting at the segment's own start point), or leaves through the entry or exit line
    /// (its end lying outside the lanelet there).
    fn blocks_centre(&self, seg: (Point, Point)) -> bool {
        let hits =
            |line: &'a [Point]| Self::segments(line).any(|s| s.0 != seg.0 && segments_intersect(s, seg));
        hits(self.left)
            || hits(self.right)
            || (segments_intersect(seg, self.entry) && orient(self.entry.0, self.entry.1, seg.1) > 0.0)
            || (segments_intersect(seg, self.exit) && orient(self.exit.0, self.exit.1, seg.1) > 0.0)
    }

    /// Whether `seg` crosses the given border anywhere except at a segment that has
    /// `seg.1` as an end point.
    fn crosses(&self, seg: (Point, Point), left: bool) -> bool {
        let line = if left { self.left } else { self.right };
        Self::segments(line).any(|s| s.0 != seg.1 && s.1 != seg.1 && segments_intersect(s, seg))
    }
}

/// The nearest vertex of one border (index ≥ `from`) to `other` (a vertex of the other
/// border) whose pairing with `other` is admissible: the new centreline segment from `last`
/// to their midpoint is not blocked by the outline, and the connecting segment crosses
/// neither border. Returns the index and half the distance. Ties in distance go to the
/// lower index.
fn closest_admissible(
    outline: &Outline<'_>,
    on_left: bool,
    from: usize,
    other: Point,
    last: Point,
) -> Option<(usize, f64)> {
    let line = if on_left { outline.left } else { outline.right };
    let mut order: Vec<(f64, usize)> = (from..line.len())
        .map(|i| ((line[i] - other).norm() / 2.0, i))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    order.into_iter().find_map(|(half, i)| {
        let cand = line[i];
        let centre_seg = (last, midpoint(other, cand));
        let admissible = !outline.blocks_centre(centre_seg)
            && !outline.crosses((other, cand), on_left)
            && !outline.crosses((cand, other), !on_left);
        admissible.then_some((i, half))
    })
}

/// The centreline of a lanelet from its aligned borders, as Lanelet2's
/// `calculateCenterline` builds it, and the mean width.
///
/// The centreline is a chain of midpoints of pairs (left vertex, right vertex). It starts at
/// the midpoint of the two start points (when both borders start at the same node,
/// `closed_start`, the walk starts from the left border's second vertex). At each step, with
/// current vertices (lᵢ, rⱼ): the left candidate is the left vertex after lᵢ nearest to rⱼ
/// whose pairing is admissible, the right candidate the right vertex after rⱼ nearest to lᵢ;
/// a pairing is admissible when the segment from the last centreline point to the new
/// midpoint touches neither border (except a border segment starting at that last point)
/// and does not leave the lanelet through its entry or exit line, and the segment joining the
/// two vertices crosses neither border elsewhere than at its own end points. The candidate
/// with the shorter half-distance wins (the left one at equal distance); its midpoint is
/// appended and that border advances. The walk ends when neither border has a candidate;
/// the midpoint of the two end points is appended unless the walk stopped exactly there.
///
/// The width is the outline's area (left border, then the right border backwards) divided by
/// the centreline length; the mean distance of the end-point pairs when the length is 0.
pub(crate) fn centreline(left: &[Point], right: &[Point], closed_start: bool) -> (Vec<Point>, f64) {
    let outline = Outline {
        left,
        right,
        entry: (right[0], left[0]),
        exit: (left[left.len() - 1], right[right.len() - 1]),
    };
    let mut centre = vec![midpoint(left[0], right[0])];
    let (mut li, mut ri) = (usize::from(closed_start && left.len() > 1), 0usize);
    loop {
        let last = *centre.last().unwrap();
        let lc = closest_admissible(&outline, true, li + 1, right[ri], last);
        let rc = closest_admissible(&outline, false, ri + 1, left[li], last);
        match (lc, rc) {
            (Some((i, dl)), rc) if rc.is_none_or(|(_, dr)| dl <= dr) => {
                centre.push(midpoint(left[i], right[ri]));
                li = i;
            }
            (_, Some((j, _))) => {
                centre.push(midpoint(left[li], right[j]));
                ri = j;
            }
            _ => break,
        }
    }
    if !(li == left.len() - 1 && ri == right.len() - 1) {
        centre.push(midpoint(left[left.len() - 1], right[right.len() - 1]));
    }
    let length: f64 = centre.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let width = if length > 0.0 {
        let mut poly: Vec<Point> = left.to_vec();
        poly.extend(right.iter().rev().copied());
        let n = poly.len();
        let twice: f64 = (0..n)
            .map(|k| {
                let (a, b) = (poly[k], poly[(k + 1) % n]);
                a.x * b.y - b.x * a.y
            })
            .sum();
        (twice / 2.0).abs() / length
    } else {
        0.5 * ((left[0] - right[0]).norm() + (left[left.len() - 1] - right[right.len() - 1]).norm())
    };
    (centre, width)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64)]) -> Vec<Point> {
        v.iter().map(|&(x, y)| Point::new(x, y)).collect()
    }

    #[test]
    fn chain_reverses_a_way_that_only_ends_at_the_joint() {
        let pos: HashMap<i64, Point> = [(1, (0.0, 0.0)), (2, (5.0, 0.0)), (3, (10.0, 0.0))]
            .into_iter()
            .map(|(i, (x, y))| (i, Point::new(x, y)))
            .collect();
        let w1 = [1i64, 2];
        let w2 = [3i64, 2];
        let c = chain(&[(10, &w1), (11, &w2)], &pos);
        assert_eq!(c.bound.nodes, vec![1, 2, 3]);
        assert_eq!(c.reversed_ways, 1);
        assert!(c.gaps.is_empty());
        assert!(c.bound.pieces[1].reversed);
        assert_eq!((c.bound.pieces[1].start, c.bound.pieces[1].end), (1, 2));
        // The first way is reversed when only its start meets the second.
        let c = chain(&[(11, &w2), (10, &w1)], &pos);
        assert_eq!(c.bound.nodes, vec![3, 2, 1]);
        let c = chain(&[(10, &[2i64, 1][..]), (11, &w2[..])], &pos);
        assert_eq!(c.bound.nodes, vec![1, 2, 3]);
        assert_eq!(c.reversed_ways, 2);
    }

    #[test]
    fn align_flips_the_inconsistent_bound() {
        let mut left = Bound {
            nodes: vec![1, 2, 3],
            points: pts(&[(10.0, 3.0), (5.0, 3.0), (0.0, 3.0)]),
            pieces: vec![],
        };
        let mut right = Bound {
            nodes: vec![4, 5, 6],
            points: pts(&[(0.0, 0.0), (5.0, 0.0), (10.0, 0.0)]),
            pieces: vec![],
        };
        assert_eq!(align(&mut left, &mut right), (true, false));
        assert_eq!(left.nodes, vec![3, 2, 1]);
        let mut right2 = right.reversed();
        assert_eq!(align(&mut left, &mut right2), (false, true));
        assert_eq!(right2.nodes, vec![4, 5, 6]);
    }

    fn bound(v: &[(f64, f64)]) -> Bound {
        Bound {
            nodes: (1..=v.len() as i64).collect(),
            points: pts(v),
            pieces: vec![],
        }
    }

    /// Lanelet2's degenerate cases: nothing is aligned when a border is empty or both have
    /// at most one point, but one single-point border does not stop the other from being
    /// reversed, and a single-point border is never reported reversed itself.
    #[test]
    fn align_handles_empty_and_single_point_borders_like_lanelet2() {
        let west = bound(&[(10.0, 3.0), (0.0, 3.0)]);
        let east_low = bound(&[(0.0, 0.0), (10.0, 0.0)]);
        for (l, r) in [
            (bound(&[]), east_low.clone()),
            (west.clone(), bound(&[])),
            (bound(&[(5.0, 3.0)]), bound(&[(5.0, 0.0)])),
        ] {
            let (mut l2, mut r2) = (l.clone(), r.clone());
            assert_eq!(align(&mut l2, &mut r2), (false, false), "{l:?} {r:?}");
            assert_eq!((l2, r2), (l, r));
        }
        // A two-point left border running west above a single right point: the point is on
        // the border's left, so the border is reversed; the point stays as it is.
        let (mut l, mut r) = (west.clone(), bound(&[(5.0, 0.0)]));
        assert_eq!(align(&mut l, &mut r), (true, false));
        assert_eq!(l.points, pts(&[(0.0, 3.0), (10.0, 3.0)]));
        // A single left point below a two-point right border running east: the point is on
        // the border's right, so the right border is reversed.
        let (mut l, mut r) = (bound(&[(5.0, -3.0)]), east_low.clone());
        assert_eq!(align(&mut l, &mut r), (false, true));
        assert_eq!(r.points, pts(&[(10.0, 0.0), (0.0, 0.0)]));
        // A single left point above it is on its left: nothing changes.
        let (mut l, mut r) = (bound(&[(5.0, 3.0)]), east_low.clone());
        assert_eq!(align(&mut l, &mut r), (false, false));
        // A single right point on the left border's line (distance 0, so on neither side):
        // the left border is reversed, the single point is not.
        let (mut l, mut r) = (bound(&[(0.0, 1.0), (10.0, 1.0)]), bound(&[(5.0, 1.0)]));
        assert_eq!(align(&mut l, &mut r), (true, false));
    }

    #[test]
    fn centreline_pairs_vertices_like_lanelet2() {
        // Parallel borders, vertices at different places: the walk pairs each new vertex with
        // the current vertex of the other border.
        let left = pts(&[(0.0, 3.0), (10.0, 3.0)]);
        let right = pts(&[(0.0, 0.0), (4.0, 0.0), (10.0, 0.0)]);
        let (c, w) = centreline(&left, &right, false);
        assert_eq!(c, pts(&[(0.0, 1.5), (2.0, 1.5), (7.0, 1.5), (10.0, 1.5)]));
        assert!((w - 3.0).abs() < 1e-12);
        // Two-point borders that are not parallel give a three-point centreline.
        let left = pts(&[(0.0, 4.0), (10.0, 3.0)]);
        let right = pts(&[(0.0, 0.0), (10.0, 0.0)]);
        let (c, _) = centreline(&left, &right, false);
        assert_eq!(c.len(), 3);
        assert_eq!(c[0], Point::new(0.0, 2.0));
        assert_eq!(c[2], Point::new(10.0, 1.5));
        assert!(signed_distance(&right, Point::new(5.0, 1.0)) > 0.0);
        assert!(signed_distance(&left, Point::new(5.0, 1.0)) < 0.0);
    }

    #[test]
    fn segment_intersection_counts_touching() {
        let p = |x, y| Point::new(x, y);
        assert!(segments_intersect(
            (p(0.0, 0.0), p(2.0, 2.0)),
            (p(0.0, 2.0), p(2.0, 0.0))
        ));
        assert!(segments_intersect(
            (p(0.0, 0.0), p(1.0, 0.0)),
            (p(1.0, 0.0), p(1.0, 1.0))
        ));
        assert!(segments_intersect(
            (p(0.0, 0.0), p(2.0, 0.0)),
            (p(1.0, 0.0), p(3.0, 0.0))
        ));
        assert!(!segments_intersect(
            (p(0.0, 0.0), p(1.0, 0.0)),
            (p(0.0, 1.0), p(1.0, 1.0))
        ));
        assert!(!segments_intersect(
            (p(0.0, 0.0), p(1.0, 0.0)),
            (p(2.0, 0.0), p(3.0, 0.0))
        ));
    }

    fn pt(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    /// The segment the other way round.
    fn rev(s: (Point, Point)) -> (Point, Point) {
        (s.1, s.0)
    }

    /// A proper crossing is found whichever way round each segment is given (all four
    /// orientation cases), and segments whose lines cross outside one of them do not meet.
    #[test]
    fn segment_crossings_in_every_orientation() {
        let a = (pt(0.0, 0.0), pt(2.0, 2.0));
        let b = (pt(0.0, 2.0), pt(2.0, 0.0));
        for (s, t) in [(a, b), (rev(a), b), (a, rev(b)), (rev(a), rev(b))] {
            assert!(segments_intersect(s, t), "{s:?} {t:?}");
            assert!(segments_intersect(t, s), "{t:?} {s:?}");
        }
        // b's line crosses a's segment at (1, 1), but b stops short of it.
        let short = (pt(0.0, 2.0), pt(0.9, 1.1));
        for (s, t) in [(a, short), (rev(a), short), (a, rev(short))] {
            assert!(!segments_intersect(s, t), "{s:?} {t:?}");
            assert!(!segments_intersect(t, s), "{t:?} {s:?}");
        }
    }

    /// A T touch counts whichever end does the touching: an end of either segment lying on
    /// the other, with no other end on a line.
    #[test]
    fn segment_touch_at_any_one_end() {
        let base = (pt(0.0, 0.0), pt(2.0, 0.0));
        let stem = (pt(1.0, 1.0), pt(1.0, 0.0));
        for (s, t) in [(base, stem), (base, rev(stem)), (stem, base), (rev(stem), base)] {
            assert!(segments_intersect(s, t), "{s:?} {t:?}");
        }
        let lifted = (pt(1.0, 1.0), pt(1.0, 0.1));
        assert!(!segments_intersect(base, lifted));
        assert!(!segments_intersect(lifted, base));
    }

    fn positions(v: &[(i64, (f64, f64))]) -> HashMap<i64, Point> {
        v.iter().map(|&(i, (x, y))| (i, Point::new(x, y))).collect()
    }

    /// Two ways that meet at different nodes in the same place (1 mm apart, within
    /// `JOIN_TOLERANCE`) join there: one joint, no gap; 1 cm apart is a gap.
    #[test]
    fn chain_joins_distinct_nodes_within_the_tolerance() {
        let pos = positions(&[
            (1, (-5.0, 0.0)),
            (2, (0.0, 0.0)),
            (3, (0.001, 0.0)),
            (4, (10.0, 0.0)),
            (5, (JOIN_TOLERANCE, 0.0)),
        ]);
        let c = chain(&[(10, &[1, 2][..]), (11, &[3, 4][..])], &pos);
        assert!(c.gaps.is_empty(), "{:?}", c.gaps);
        assert_eq!(
            c.bound.nodes,
            vec![1, 2, 4],
            "the joint is kept once, as the first way's node"
        );
        assert_eq!(c.reversed_ways, 0);
        assert_eq!((c.bound.pieces[1].start, c.bound.pieces[1].end), (1, 2));
        // The second way given the other way round is reversed to join.
        let c = chain(&[(10, &[1, 2][..]), (11, &[4, 3][..])], &pos);
        assert!(c.gaps.is_empty());
        assert_eq!((c.bound.nodes.clone(), c.reversed_ways), (vec![1, 2, 4], 1));
        // Exactly the tolerance apart is not joined: a gap of that distance.
        let c = chain(&[(10, &[1, 2][..]), (11, &[5, 4][..])], &pos);
        assert_eq!(
            c.gaps,
            vec![Gap {
                after: 10,
                next: 11,
                distance: JOIN_TOLERANCE
            }]
        );
        assert_eq!(c.bound.nodes, vec![1, 2, 5, 4]);
    }

    /// Ways that do not connect are joined in the orientation whose end is nearer, reported
    /// as a gap with that distance; at equal distances the way keeps its node order.
    #[test]
    fn chain_joins_a_gap_in_the_nearer_orientation() {
        let pos = positions(&[
            (1, (0.0, 0.0)),
            (2, (10.0, 0.0)),
            (3, (11.0, 0.0)),
            (4, (20.0, 0.0)),
            (5, (11.0, 1.0)),
            (6, (11.0, -1.0)),
        ]);
        // Next way's first node nearer: kept as it is.
        let c = chain(&[(10, &[1, 2][..]), (11, &[3, 4][..])], &pos);
        assert_eq!((c.bound.nodes.clone(), c.reversed_ways), (vec![1, 2, 3, 4], 0));
        assert_eq!(c.gaps.len(), 1);
        assert!((c.gaps[0].distance - 1.0).abs() < 1e-12);
        assert!(!c.bound.pieces[1].reversed);
        // Its last node nearer: reversed.
        let c = chain(&[(10, &[1, 2][..]), (11, &[4, 3][..])], &pos);
        assert_eq!((c.bound.nodes.clone(), c.reversed_ways), (vec![1, 2, 3, 4], 1));
        assert!((c.gaps[0].distance - 1.0).abs() < 1e-12);
        assert!(c.bound.pieces[1].reversed);
        // Both ends √2 away: node order kept.
        let c = chain(&[(10, &[1, 2][..]), (11, &[5, 6][..])], &pos);
        assert_eq!((c.bound.nodes.clone(), c.reversed_ways), (vec![1, 2, 5, 6], 0));
        assert_eq!(c.gaps[0].distance, 2f64.sqrt());
        let c = chain(&[(10, &[1, 2][..]), (11, &[6, 5][..])], &pos);
        assert_eq!((c.bound.nodes.clone(), c.reversed_ways), (vec![1, 2, 6, 5], 0));
    }

    /// A closed border of two ways (as around a roundabout's island): the first way's end
    /// meets the second's start and its start the second's end. Nothing is reversed.
    #[test]
    fn chain_keeps_a_ring_of_two_ways_in_order() {
        let pos = positions(&[(1, (0.0, 0.0)), (2, (10.0, 0.0)), (3, (5.0, 5.0))]);
        let c = chain(&[(10, &[1, 2][..]), (11, &[2, 3, 1][..])], &pos);
        assert_eq!(c.bound.nodes, vec![1, 2, 3, 1]);
        assert_eq!(c.reversed_ways, 0);
        assert!(c.gaps.is_empty());
        assert_eq!(
            c.bound
                .pieces
                .iter()
                .map(|p| (p.start, p.end, p.reversed))
                .collect::<Vec<_>>(),
            vec![(0, 1, false), (1, 3, false)]
        );
    }

    /// Past the tip of a polyline that turns back on itself, the nearest point is the tip
    /// vertex for both segments; Lanelet2's correction puts a point outside the turn on the
    /// right, on either side of the first segment's line.
    #[test]
    fn signed_distance_past_a_sharp_turn_is_on_the_outside() {
        // Right, then sharply back up-left: a left turn.
        let line = pts(&[(0.0, 0.0), (10.0, 0.0), (5.0, 1.0)]);
        let d = 5f64.sqrt();
        // Left of the first segment's line, right of the second's: corrected to the right.
        assert_eq!(signed_distance(&line, Point::new(12.0, 1.0)), -d);
        // Right of the first, left of the second: the first segment decides (right).
        assert_eq!(signed_distance(&line, Point::new(12.0, -1.0)), -d);
        // Inside the turn, nearest the second segment: left.
        assert!(signed_distance(&line, Point::new(7.0, 0.2)) > 0.0);
        // The mirror image (a right turn): the outside is on the left.
        let line = pts(&[(0.0, 0.0), (10.0, 0.0), (5.0, -1.0)]);
        assert_eq!(signed_distance(&line, Point::new(12.0, -1.0)), d);
        assert_eq!(signed_distance(&line, Point::new(12.0, 1.0)), d);
        // Before the first vertex there is no correction: the first segment decides.
        assert_eq!(signed_distance(&line, Point::new(-2.0, 1.0)), d);
        assert_eq!(signed_distance(&line, Point::new(-2.0, -1.0)), -d);
    }

    /// A line that doubles back exactly (its third point on the first segment's line): the
    /// turn counts as a right turn (a cross product of 0 is not "left"), so past the tip, on
    /// either side, is its outside: the left.
    #[test]
    fn signed_distance_past_a_spike_is_outside_a_right_turn() {
        let line = pts(&[(0.0, 0.0), (10.0, 0.0), (5.0, 0.0)]);
        assert_eq!(signed_distance(&line, Point::new(12.0, 1.0)), 5f64.sqrt());
        assert_eq!(signed_distance(&line, Point::new(12.0, -1.0)), 5f64.sqrt());
    }

    /// The width is the outline's area over the centreline's length, not the mean of the end
    /// widths: a trapezoid 4 m wide at its start and 2 m at its end.
    #[test]
    fn centreline_width_is_the_area_over_the_length() {
        let left = pts(&[(0.0, 4.0), (10.0, 2.0)]);
        let right = pts(&[(0.0, 0.0), (10.0, 0.0)]);
        let (c, w) = centreline(&left, &right, false);
        let length: f64 = c.windows(2).map(|p| (p[1] - p[0]).norm()).sum();
        // Area (4 + 2) / 2 · 10 = 30.
        assert!((w - 30.0 / length).abs() < 1e-12, "{w} {length}");
        assert!((w - 3.0).abs() > 0.01, "{w}: the mean end width");
    }

    /// A centreline of no length (the borders are one segment, each the other reversed): the
    /// width is the mean distance of the two end pairs (the area would divide 0 by 0).
    #[test]
    fn centreline_of_no_length_has_the_mean_end_width() {
        let left = pts(&[(1.0, 0.0), (11.0, 0.0)]);
        let right = pts(&[(11.0, 0.0), (1.0, 0.0)]);
        let (c, w) = centreline(&left, &right, false);
        assert_eq!(c, pts(&[(6.0, 0.0), (6.0, 0.0)]));
        assert_eq!(w, 10.0);
    }

    /// When the walk stops with one border at its end and the other not, the midpoint of the
    /// two end points is still appended.
    #[test]
    fn centreline_ends_at_the_end_midpoint_when_the_walk_stops_short() {
        let left = pts(&[(7.0, 7.0), (4.0, 5.0), (2.0, 4.0)]);
        let right = pts(&[(3.0, 3.0), (6.0, 1.0), (1.0, 0.0)]);
        let (c, _) = centreline(&left, &right, false);
        assert_eq!(c[0], Point::new(5.0, 5.0));
        let n = c.len();
        // The walk's last pairing: the left border's end (2, 4) with the right's middle (6, 1).
        assert_eq!(c[n - 2], Point::new(4.0, 2.5));
        // Then the end points' midpoint, (2, 4) with (1, 0).
        assert_eq!(c[n - 1], Point::new(1.5, 2.0));
    }

    /// A reversed border's pieces cover the same nodes, counted from the other end, in the
    /// other order and with their direction flipped.
    #[test]
    fn a_reversed_bound_keeps_each_ways_nodes() {
        let b = Bound {
            nodes: vec![1, 2, 3, 4, 5],
            points: pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (4.0, 0.0)]),
            pieces: vec![
                Piece {
                    way: 10,
                    reversed: false,
                    start: 0,
                    end: 1,
                },
                Piece {
                    way: 11,
                    reversed: true,
                    start: 1,
                    end: 4,
                },
            ],
        };
        let r = b.reversed();
        assert_eq!(r.nodes, vec![5, 4, 3, 2, 1]);
        assert_eq!(r.points[0], Point::new(4.0, 0.0));
        assert_eq!(
            r.pieces,
            vec![
                Piece {
                    way: 11,
                    reversed: false,
                    start: 0,
                    end: 3,
                },
                Piece {
                    way: 10,
                    reversed: true,
                    start: 3,
                    end: 4,
                },
            ]
        );
        for (p, q) in b.pieces.iter().zip(r.pieces.iter().rev()) {
            assert_eq!(b.piece_length(p), r.piece_length(q));
        }
        assert_eq!(r.reversed(), b);
    }

    /// A node repeating the last one is not appended: the same id anywhere, or another id
    /// within 1e-9 m (exactly 1e-9 m away is appended).
    #[test]
    fn push_skips_a_repeated_node_by_id_or_by_place() {
        let mut b = Bound::default();
        b.push(1, Point::new(0.0, 0.0));
        b.push(1, Point::new(5.0, 0.0));
        assert_eq!(b.nodes, vec![1], "the same id, elsewhere");
        b.push(2, Point::new(1e-10, 0.0));
        assert_eq!(b.nodes, vec![1], "another id, 1e-10 m away");
        b.push(3, Point::new(1e-9, 0.0));
        assert_eq!(b.nodes, vec![1, 3], "another id, 1e-9 m away");
        assert_eq!(b.points, pts(&[(0.0, 0.0), (1e-9, 0.0)]));
    }

    /// Lanelet2's middle point: the vertex `len / 2` of more than two points, else the
    /// midpoint of the two.
    #[test]
    fn middle_point_is_the_middle_vertex_or_the_midpoint() {
        assert_eq!(
            middle_point(&pts(&[(0.0, 0.0), (4.0, 2.0)])),
            Point::new(2.0, 1.0)
        );
        let line = pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (4.0, 0.0)]);
        assert_eq!(middle_point(&line[..3]), Point::new(1.0, 0.0));
        assert_eq!(middle_point(&line[..4]), Point::new(2.0, 0.0));
        assert_eq!(middle_point(&line), Point::new(2.0, 0.0));
    }

    /// A slanted entry (the right border starts 1 m further on): the first centreline segment
    /// starts on the entry line, at the start points' midpoint, and ends inside the lanelet,
    /// so the entry line does not block it. The left pairing wins the tie of half-distances
    /// (√13 / 2 both) at the first step; the right border's end then pairs with the left's.
    #[test]
    fn centreline_from_a_slanted_entry() {
        let left = pts(&[(0.0, 3.0), (3.0, 3.0)]);
        let right = pts(&[(1.0, 0.0), (2.0, 0.0), (3.0, 0.0)]);
        let (c, _) = centreline(&left, &right, false);
        assert_eq!(c, pts(&[(0.5, 1.5), (2.0, 1.5), (3.0, 1.5)]));
    }

    /// A slanted exit (from the left border's end (6, 5) to the right's (3, 0)): after the
    /// right border has reached its end, pairing it with the left vertex (5, 3) would put the
    /// midpoint (4, 1.5) beyond the exit line (which crosses y = 1.5 at x = 3.9), so the walk
    /// stops (the pairing with (6, 5) crosses the left border) and the end midpoint follows.
    #[test]
    fn centreline_never_leaves_through_the_exit_line() {
        let left = pts(&[(2.0, 3.0), (5.0, 3.0), (6.0, 5.0)]);
        let right = pts(&[(2.0, 0.0), (3.0, 0.0)]);
        let (c, _) = centreline(&left, &right, false);
        assert_eq!(c, pts(&[(2.0, 1.5), (2.5, 1.5), (4.5, 2.5)]));
    }
}
