//! Features plus inference per vehicle on a four-goal crossroad (issue 5 target: < 20 µs per
//! vehicle for all its goals), and the once-per-frame vehicle index.
//! Inference uses depth-7 complete trees (255 nodes) with constant priors, since only the
//! tree walk and the posterior normalisation matter for the cost.
//! Run: `cargo bench --bench features`.

#[path = "../tests/support/handmaps.rs"]
mod handmaps;

use grit_sumo::data::{AgentClass, AgentState};
use grit_sumo::features::{FeatureExtractor, FrameAgent, FrameView};
use grit_sumo::map::query::wrap_angle;
use grit_sumo::map::PreparedMap;
use grit_sumo::tree::model::{Node, Split, Tree};
use std::f64::consts::PI;

fn main() {
    divan::main();
}

fn st(x: f64, y: f64, h: f64, v: f64) -> AgentState {
    AgentState {
        frame: 0,
        x,
        y,
        heading: wrap_angle(h),
        vx: v * h.cos(),
        vy: v * h.sin(),
        ax: 0.0,
        ay: 0.0,
        v_lon: v,
        v_lat: 0.0,
        a_lon: 0.2,
        a_lat: 0.0,
    }
}

/// 16 vehicles: four per approach at r = 45, 30, 15, 9.
fn frame_agents() -> Vec<FrameAgent> {
    let mut v = Vec::new();
    for k in 0..4 {
        let a = k as f64 * PI / 2.0;
        for (i, r) in [45.0, 30.0, 15.0, 9.0].into_iter().enumerate() {
            v.push(FrameAgent {
                id: (k * 4 + i) as u32,
                class: AgentClass::Car,
                state: st(
                    r * a.cos() - 1.6 * a.sin(),
                    r * a.sin() + 1.6 * a.cos(),
                    a + PI,
                    8.0,
                ),
            });
        }
    }
    v
}

/// A complete tree of the given depth, splitting on features in turn.
fn deep_tree(depth: u32) -> Tree {
    let mut nodes = Vec::new();
    fn build(nodes: &mut Vec<Node>, d: u32, depth: u32, k: usize) -> u32 {
        let i = nodes.len() as u32;
        nodes.push(Node {
            split: None,
            n_samples: 10,
            n_goal: 5,
            weighted: [5.0, 5.0],
            impurity: 1.0,
            likelihood: 0.1 + 0.8 * ((k * 7919) % 97) as f64 / 97.0,
        });
        if d < depth {
            let t = build(nodes, d + 1, depth, 2 * k + 1);
            let f = build(nodes, d + 1, depth, 2 * k + 2);
            let feature = (d as usize) % 9;
            nodes[i as usize].split = Some(Split {
                feature,
                threshold: [20.0, 0.5, 5.0, 0.0, 0.01, 30.0, 5.0, 20.0, 5.0][feature],
                true_child: t,
                false_child: f,
            });
        }
        i
    }
    build(&mut nodes, 0, depth, 0);
    Tree { nodes }
}

fn setup() -> (PreparedMap, Vec<FrameAgent>) {
    let (map, goals) = handmaps::crossroad();
    (PreparedMap::new(map, &goals).unwrap(), frame_agents())
}

/// Once per frame (shared by all vehicles): index the 16 vehicles by lane.
#[divan::bench]
fn frame_view_16_vehicles(b: divan::Bencher) {
    let (pm, agents) = setup();
    let mut view = FrameView::new(&pm, agents.iter().copied());
    b.bench_local(|| {
        view.rebuild(&pm, divan::black_box(&agents).iter().copied());
        divan::black_box(&view);
    });
}

/// Per vehicle: reachable goals, goal types, the nine features for every goal, tree
/// likelihoods and the normalised posterior. Averaged over the 16 vehicles.
#[divan::bench]
fn features_and_inference_per_vehicle(b: divan::Bencher) {
    let (pm, agents) = setup();
    let view = FrameView::new(&pm, agents.iter().copied());
    let fx = FeatureExtractor::new(&pm);
    let tree = deep_tree(7);
    let priors = [0.25f64; 4];
    // A fresh copy of the frame's view per run: the view memoises projections and distances
    // for its frame, and a reused view would time cached answers.
    b.counter(divan::counter::ItemsCount::new(agents.len()))
        .with_inputs(|| view.clone())
        .bench_local_values(|view| {
            let mut acc = 0.0;
            for a in &agents {
                let gf = fx.features_all(a.id, &a.state, &a.state, &view);
                let mut post = [0.0f64; 4];
                let mut z = 0.0;
                for g in &gf {
                    let p = tree.likelihood(&g.features) * priors[g.goal.goal];
                    post[g.goal.goal] = p;
                    z += p;
                }
                for p in post.iter_mut() {
                    *p /= z;
                }
                acc += post[0];
            }
            divan::black_box(acc)
        });
}

/// Features only (no trees), per vehicle.
#[divan::bench]
fn features_only_per_vehicle(b: divan::Bencher) {
    let (pm, agents) = setup();
    let view = FrameView::new(&pm, agents.iter().copied());
    let fx = FeatureExtractor::new(&pm);
    b.counter(divan::counter::ItemsCount::new(agents.len()))
        .with_inputs(|| view.clone())
        .bench_local_values(|view| {
            for a in &agents {
                divan::black_box(fx.features_all(a.id, &a.state, &a.state, &view));
            }
        });
}
