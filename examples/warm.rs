use grit_sumo::features::{FrameAgent, OnlineFeatures, OnlineStep};
use grit_sumo::infer::{Method, Recogniser};
use grit_sumo::scenario::Scenario;
use grit_sumo::tree::GritModel;
fn main() {
    let name = std::env::args().nth(1).unwrap();
    let dir = std::env::args().nth(2).unwrap();
    let sc = Scenario::by_name(&name).unwrap();
    let pm = grit_sumo::cosim::prepared_map(&sc).unwrap();
    let model = GritModel::load(&grit_sumo::util::repo_dir().join(format!("models/{name}.json"))).unwrap();
    let rec = grit_sumo::data::ind::read_recording(std::path::Path::new(&dir), 8).unwrap();
    let nf = rec.tracks.iter().map(|t| t.final_frame()).max().unwrap() + 1;
    let frames: Vec<Vec<FrameAgent>> = (0..nf)
        .map(|f| {
            rec.tracks
                .iter()
                .filter_map(|t| {
                    t.at(f).map(|s| FrameAgent {
                        id: t.id,
                        class: t.class,
                        state: *s,
                    })
                })
                .collect()
        })
        .collect();
    let r = Recogniser::new(&model);
    for rep in 0..3 {
        let mut online = OnlineFeatures::new(&pm)
            .with_min_goals_for_features(2)
            .with_lazy_interactions(true);
        let mut out = OnlineStep::default();
        let (mut pg, mut pn, mut gt) = (Vec::new(), Vec::new(), Vec::new());
        let mut vs = 0usize;
        let mut tf = 0.0;
        let mut ti = 0.0;
        let t0 = std::time::Instant::now();
        for fr in &frames {
            let a = std::time::Instant::now();
            online.step_into(fr, |_| true, &mut out);
            let b = std::time::Instant::now();
            vs += fr.len();
            for k in 0..out.vehicles.len() {
                let (_, g0, g1) = out.vehicles[k];
                if !out.computed[k] {
                    continue;
                }
                gt.clear();
                gt.extend(out.goals[g0..g1].iter().map(|g| (g.goal.goal, g.goal.goal_type)));
                r.probs_lazy(
                    &gt,
                    Method::Grit,
                    |j, f| online.fill(&mut out, g0 + j, f),
                    &mut pg,
                )
                .unwrap();
                r.probs_lazy(&gt, Method::NoDt, |_, _| 0.0, &mut pn).unwrap();
            }
            let c = std::time::Instant::now();
            tf += (b - a).as_secs_f64();
            ti += (c - b).as_secs_f64();
        }
        let t = t0.elapsed().as_secs_f64();
        println!("rep {rep}: {} frames {vs} vehicle-steps: total {:.4} s, features {:.4} s, infer {:.4} s, {:.3} us/veh-step", frames.len(), t, tf, ti, 1e6 * t / vs as f64);
    }
}
