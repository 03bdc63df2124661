//! Problems found in a lane map, for `grit map info` and loader tests.
//!
//! [`check_lanes`] works on any lane list (also one that [`LaneMap::new`] would refuse, e.g. with
//! out-of-range references); [`LaneMap::problems`] checks a built map.

use super::{Lane, LaneIdx, LaneMap};
use serde::Serialize;
use std::collections::VecDeque;

/// Length (metres) below which a lane counts as zero-length.
pub const ZERO_LENGTH: f64 = 1e-3;

/// The kind of a [`Problem`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ProblemKind {
    /// A successor, predecessor or neighbour index that is not a lane of the map.
    Dangling,
    /// A relation that is not mirrored: `b` is a successor of `a` but `a` is not a predecessor
    /// of `b`; or `b` is the left neighbour of `a` but `a` is not the right neighbour of `b`.
    Asymmetric,
    /// A drivable lane with neither successors nor predecessors (lanes not for vehicles, such
    /// as walkways, have none by design and are not reported).
    Disconnected,
    /// A drivable lane that cannot be reached from any entry (a drivable lane without drivable
    /// predecessors) by driving on or by allowed lane changes. Not reported for maps without
    /// any entry (closed networks).
    Unreachable,
    /// A drivable lane from which no exit (a drivable lane without drivable successors) can be
    /// reached. Not reported for maps without any exit.
    NoExit,
    /// A lane whose centreline is shorter than [`ZERO_LENGTH`].
    ZeroLength,
}

impl ProblemKind {
    /// The snake_case name.
    pub fn as_str(self) -> &'static str {
        match self {
            ProblemKind::Dangling => "dangling",
            ProblemKind::Asymmetric => "asymmetric",
            ProblemKind::Disconnected => "disconnected",
            ProblemKind::Unreachable => "unreachable",
            ProblemKind::NoExit => "no_exit",
            ProblemKind::ZeroLength => "zero_length",
        }
    }
}

/// One problem in a map.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Problem {
    /// What kind of problem.
    pub kind: ProblemKind,
    /// The lane concerned (index into the lane list).
    pub lane: LaneIdx,
    /// The lane's source id.
    pub lane_name: String,
    /// A sentence for people.
    pub message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: lane {}: {}",
            self.kind.as_str(),
            self.lane_name,
            self.message
        )
    }
}

impl LaneMap {
    /// The problems of this map (see [`check_lanes`]).
    pub fn problems(&self) -> Vec<Problem> {
        check_lanes(&self.lanes)
    }
}

/// All problems of a lane list, ordered by lane index, then kind.
pub fn check_lanes(lanes: &[Lane]) -> Vec<Problem> {
    let n = lanes.len();
    let mut out = Vec::new();
    let name = |i: usize| lanes[i].name.clone();
    let ok = |r: LaneIdx| (r as usize) < n;
    let mut dangling = vec![false; n];
    for (i, lane) in lanes.iter().enumerate() {
        let mut push = |kind, message: String| {
            out.push(Problem {
                kind,
                lane: i as LaneIdx,
                lane_name: name(i),
                message,
            })
        };
        let refs = [
            ("successor", &lane.successors),
            ("predecessor", &lane.predecessors),
        ];
        for (what, list) in refs {
            for &r in list.iter() {
                if !ok(r) {
                    dangling[i] = true;
                    push(ProblemKind::Dangling, format!("{what} index {r} is not a lane"));
                }
            }
        }
        for (what, nb) in [("left", lane.left), ("right", lane.right)] {
            if let Some(nb) = nb {
                if !ok(nb.lane) {
                    dangling[i] = true;
                    push(
                        ProblemKind::Dangling,
                        format!("{what} neighbour index {} is not a lane", nb.lane),
                    );
                }
            }
        }
        for &s in lane.successors.iter().filter(|&&s| ok(s)) {
            if !lanes[s as usize].predecessors.contains(&(i as LaneIdx)) {
                push(
                    ProblemKind::Asymmetric,
                    format!("successor {} does not list it as predecessor", name(s as usize)),
                );
            }
        }
        for &p in lane.predecessors.iter().filter(|&&p| ok(p)) {
            if !lanes[p as usize].successors.contains(&(i as LaneIdx)) {
                push(
                    ProblemKind::Asymmetric,
                    format!("predecessor {} does not list it as successor", name(p as usize)),
                );
            }
        }
        if let Some(nb) = lane.left.filter(|nb| ok(nb.lane)) {
            if lanes[nb.lane as usize].right.map(|r| r.lane) != Some(i as LaneIdx) {
                push(
                    ProblemKind::Asymmetric,
                    format!(
                        "left neighbour {} does not have it as right neighbour",
                        name(nb.lane as usize)
                    ),
                );
            }
        }
        if let Some(nb) = lane.right.filter(|nb| ok(nb.lane)) {
            if lanes[nb.lane as usize].left.map(|r| r.lane) != Some(i as LaneIdx) {
                push(
                    ProblemKind::Asymmetric,
                    format!(
                        "right neighbour {} does not have it as left neighbour",
                        name(nb.lane as usize)
                    ),
                );
            }
        }
        // Only drivable lanes: a walkway or crosswalk has no vehicle successors by design.
        if lane.drivable && lane.successors.is_empty() && lane.predecessors.is_empty() {
            push(
                ProblemKind::Disconnected,
                "no successors and no predecessors".into(),
            );
        }
        if lane.length() < ZERO_LENGTH {
            push(
                ProblemKind::ZeroLength,
                format!("centreline length {:.4} m", lane.length()),
            );
        }
    }

    // Reachability over drivable lanes (forward: successors and allowed lane changes).
    let drivable = |i: usize| lanes[i].drivable;
    let forward = |i: usize| -> Vec<usize> {
        let l = &lanes[i];
        l.successors
            .iter()
            .map(|&s| s as usize)
            .chain(
                [l.left, l.right]
                    .into_iter()
                    .flatten()
                    .filter(|nb| nb.change_allowed)
                    .map(|nb| nb.lane as usize),
            )
            .filter(|&j| j < n && drivable(j))
            .collect()
    };
    let mut backward: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in (0..n).filter(|&i| drivable(i)) {
        for j in forward(i) {
            backward[j].push(i);
        }
    }
    let bfs = |starts: Vec<usize>, next: &dyn Fn(usize) -> Vec<usize>| -> Vec<bool> {
        let mut seen = vec![false; n];
        let mut q: VecDeque<usize> = VecDeque::new();
        for s in starts {
            if !seen[s] {
                seen[s] = true;
                q.push_back(s);
            }
        }
        while let Some(i) = q.pop_front() {
            for j in next(i) {
                if !seen[j] {
                    seen[j] = true;
                    q.push_back(j);
                }
            }
        }
        seen
    };
    let has_drivable = |list: &[LaneIdx]| list.iter().any(|&r| ok(r) && drivable(r as usize));
    let entries: Vec<usize> = (0..n)
        .filter(|&i| drivable(i) && !has_drivable(&lanes[i].predecessors))
        .collect();
    let exits: Vec<usize> = (0..n)
        .filter(|&i| drivable(i) && !has_drivable(&lanes[i].successors))
        .collect();
    // A closed network (a ring or a grid without fringe) has no entries or no exits; then
    // reachability from them means nothing and is not reported.
    let (check_entries, check_exits) = (!entries.is_empty(), !exits.is_empty());
    let reached = bfs(entries, &forward);
    let to_exit = bfs(exits, &|i| backward[i].clone());
    for i in (0..n).filter(|&i| drivable(i) && !dangling[i]) {
        if check_entries && !reached[i] {
            out.push(Problem {
                kind: ProblemKind::Unreachable,
                lane: i as LaneIdx,
                lane_name: name(i),
                message: "cannot be reached from any entry lane".into(),
            });
        }
        if check_exits && !to_exit[i] {
            out.push(Problem {
                kind: ProblemKind::NoExit,
                lane: i as LaneIdx,
                lane_name: name(i),
                message: "no exit lane can be reached from it".into(),
            });
        }
    }
    out.sort_by(|a, b| a.lane.cmp(&b.lane).then(a.kind.cmp(&b.kind)));
    out
}
