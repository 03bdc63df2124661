//! Spatial index over lane geometry for point queries: a uniform grid.
//!
//! Every centreline and border segment of a lane is registered in all grid cells its bounding
//! box touches after padding the box by `pad` metres (the largest query radius plus the lane's
//! half width). A point query then reads the lanes of the single cell containing the point: any
//! lane whose geometry lies within `pad` of the point is guaranteed to be listed there. Cells
//! list each lane once, in increasing [`LaneIdx`] order, so results are deterministic.

use super::{LaneIdx, LaneMap, Point};

/// Uniform grid over lane segments (compressed sparse rows: `cell_start[c]..cell_start[c+1]`
/// indexes `cell_lanes`).
#[derive(Debug, Clone)]
pub struct LaneIndex {
    min: [f64; 2],
    cell: f64,
    nx: usize,
    ny: usize,
    cell_start: Vec<u32>,
    cell_lanes: Vec<LaneIdx>,
}

/// Default cell size in metres: small cells list fewer lanes per query, so fewer lanes go
/// through the exact tests (on the roundabout profile run, 2 m cells instead of 8 m took the
/// lane scan from 43 M to 40 M instructions).
pub const DEFAULT_CELL: f64 = 2.0;

/// About the most cells a grid may have: a larger map gets cells larger than asked for, so the
/// grid of a city-sized net stays small (its cell table a few megabytes).
pub const MAX_CELLS: usize = 1 << 20;

impl LaneIndex {
    /// Builds the grid for `map` with cells of `cell` metres (larger for a map that would need
    /// more than [`MAX_CELLS`]). Each lane is padded by `query_radius + width/2`.
    pub fn new(map: &LaneMap, query_radius: f64, cell: f64) -> Self {
        let mut min = [f64::INFINITY; 2];
        let mut max = [f64::NEG_INFINITY; 2];
        let mut max_pad: f64 = query_radius;
        for lane in &map.lanes {
            let pad = query_radius + 0.5 * lane.width.max(0.0);
            max_pad = max_pad.max(pad);
            for p in lane_points(lane) {
                min[0] = min[0].min(p.x);
                min[1] = min[1].min(p.y);
                max[0] = max[0].max(p.x);
                max[1] = max[1].max(p.y);
            }
        }
        if !min[0].is_finite() {
            return LaneIndex {
                min: [0.0, 0.0],
                cell,
                nx: 0,
                ny: 0,
                cell_start: vec![0],
                cell_lanes: Vec::new(),
            };
        }
        min[0] -= max_pad;
        min[1] -= max_pad;
        max[0] += max_pad;
        max[1] += max_pad;
        // Cells of at least `cell` metres, and about `MAX_CELLS` of them at most.
        let area = (max[0] - min[0]) * (max[1] - min[1]);
        let cell = cell.max((area / MAX_CELLS as f64).sqrt() * 1.01);
        let nx = (((max[0] - min[0]) / cell).ceil() as usize).max(1);
        let ny = (((max[1] - min[1]) / cell).ceil() as usize).max(1);
        let mut cells: Vec<Vec<LaneIdx>> = vec![Vec::new(); nx * ny];
        for (li, lane) in map.lanes.iter().enumerate() {
            let pad = query_radius + 0.5 * lane.width.max(0.0);
            let li = li as LaneIdx;
            let mut add_seg = |a: &Point, b: &Point, pad: f64| {
                let x0 = a.x.min(b.x) - pad;
                let x1 = a.x.max(b.x) + pad;
                let y0 = a.y.min(b.y) - pad;
                let y1 = a.y.max(b.y) + pad;
                let cx0 = (((x0 - min[0]) / cell).floor().max(0.0) as usize).min(nx - 1);
                let cx1 = (((x1 - min[0]) / cell).floor().max(0.0) as usize).min(nx - 1);
                let cy0 = (((y0 - min[1]) / cell).floor().max(0.0) as usize).min(ny - 1);
                let cy1 = (((y1 - min[1]) / cell).floor().max(0.0) as usize).min(ny - 1);
                for cy in cy0..=cy1 {
                    for cx in cx0..=cx1 {
                        let c = &mut cells[cy * nx + cx];
                        if c.last() != Some(&li) {
                            c.push(li);
                        }
                    }
                }
            };
            for w in lane.centreline.points.windows(2) {
                add_seg(&w[0], &w[1], pad);
            }
            for border in [&lane.left_border, &lane.right_border] {
                for w in border.windows(2) {
                    add_seg(&w[0], &w[1], query_radius);
                }
            }
        }
        let mut cell_start = Vec::with_capacity(cells.len() + 1);
        let mut cell_lanes = Vec::new();
        cell_start.push(0u32);
        for mut c in cells {
            c.sort_unstable();
            c.dedup();
            cell_lanes.extend_from_slice(&c);
            cell_start.push(cell_lanes.len() as u32);
        }
        LaneIndex {
            min,
            cell,
            nx,
            ny,
            cell_start,
            cell_lanes,
        }
    }

    /// The lanes that may lie within the indexed radius of `p` (a superset; callers test the
    /// exact geometry). Empty outside the map's padded bounding box.
    pub fn lanes_near(&self, p: &Point) -> &[LaneIdx] {
        if self.nx == 0 || !p.x.is_finite() || !p.y.is_finite() {
            return &[];
        }
        let fx = (p.x - self.min[0]) / self.cell;
        let fy = (p.y - self.min[1]) / self.cell;
        if fx < 0.0 || fy < 0.0 {
            return &[];
        }
        let (cx, cy) = (fx as usize, fy as usize);
        if cx >= self.nx || cy >= self.ny {
            return &[];
        }
        let c = cy * self.nx + cx;
        &self.cell_lanes[self.cell_start[c] as usize..self.cell_start[c + 1] as usize]
    }

    /// Number of grid cells.
    pub fn num_cells(&self) -> usize {
        self.nx * self.ny
    }
}

fn lane_points(lane: &super::Lane) -> impl Iterator<Item = &Point> {
    lane.centreline
        .points
        .iter()
        .chain(&lane.left_border)
        .chain(&lane.right_border)
}
