//! Assembling a [`LaneMap`] from loaded lanes: validation and the per-map precomputation.

use super::{Lane, LaneMap, MapError, MapMeta, MapSource};

impl LaneMap {
    /// Builds a lane map from lanes produced by a loader: checks that every lane reference is in
    /// range and every centreline has at least two points, fills predecessors from successors
    /// where missing, and computes everything that depends on the map alone (conflicts, see
    /// [`super::conflicts`]).
    pub fn new(source: MapSource, meta: MapMeta, mut lanes: Vec<Lane>) -> Result<Self, MapError> {
        let n = lanes.len() as u32;
        for lane in &lanes {
            if lane.centreline.points.len() < 2 {
                return Err(MapError::Invalid {
                    path: meta.path.clone(),
                    element: "lane",
                    id: lane.name.clone(),
                    message: "centreline has fewer than two points".into(),
                });
            }
            if lane.centreline.arc.len() != lane.centreline.points.len() {
                return Err(MapError::Invalid {
                    path: meta.path.clone(),
                    element: "lane",
                    id: lane.name.clone(),
                    message: "centreline arc lengths do not match its points".into(),
                });
            }
            let finite = |p: &super::Point| p.x.is_finite() && p.y.is_finite();
            if !(lane.centreline.points.iter().all(finite)
                && lane.left_border.iter().all(finite)
                && lane.right_border.iter().all(finite)
                && lane.width.is_finite())
            {
                return Err(MapError::Invalid {
                    path: meta.path.clone(),
                    element: "lane",
                    id: lane.name.clone(),
                    message: "non-finite coordinate or width".into(),
                });
            }
            let refs = lane
                .successors
                .iter()
                .chain(&lane.predecessors)
                .copied()
                .chain(lane.left.map(|nb| nb.lane))
                .chain(lane.right.map(|nb| nb.lane));
            for r in refs {
                if r >= n {
                    return Err(MapError::Dangling {
                        path: meta.path.clone(),
                        element: "lane",
                        id: lane.name.clone(),
                        missing: format!("lane index {r}"),
                    });
                }
            }
        }
        // Predecessors are the inverse of successors.
        let mut preds: Vec<Vec<u32>> = vec![Vec::new(); lanes.len()];
        for (i, lane) in lanes.iter().enumerate() {
            for &s in &lane.successors {
                if !preds[s as usize].contains(&(i as u32)) {
                    preds[s as usize].push(i as u32);
                }
            }
        }
        for (lane, p) in lanes.iter_mut().zip(preds) {
            let mut p = p;
            p.sort_unstable();
            lane.predecessors = p;
        }
        let conflicts = super::conflicts::compute(&lanes);
        Ok(LaneMap {
            source,
            meta,
            lanes,
            conflicts,
        })
    }
}
