//! Evaluation metrics with hand-computed values, tables and plots.

use grit_sumo::eval::plot::{plot_fraction_observed, plot_settings, plot_timing, SettingBars};
use grit_sumo::eval::{
    evaluate, mean_sem, mean_sem_clustered, timing_stats, write_comparison_csv, write_metrics_csv,
    write_predictions_csv, write_timing_csv, EvalError, SamplePosterior, PROB_FLOOR,
};
use grit_sumo::scenario::GoalType;
use rand::{RngExt, SeedableRng};
use std::path::PathBuf;

/// The goal type these tests give goal `g`.
fn ty(g: usize) -> GoalType {
    GoalType::ALL[g % GoalType::ALL.len()]
}

fn s(agent: u32, frac: f64, true_goal: usize, goals: &[usize], probs: &[f64]) -> SamplePosterior {
    SamplePosterior {
        episode: 30,
        agent_id: agent,
        frame_id: (frac * 100.0).round() as u32,
        fraction_observed: frac,
        true_goal,
        true_goal_type: ty(true_goal),
        goals: goals.to_vec(),
        goal_types: goals.iter().map(|&g| ty(g)).collect(),
        probs: probs.to_vec(),
    }
}

/// A: right, B: wrong, C: a tie resolved to the lowest goal index (right), D: true goal not
/// reachable, E: true goal reachable with probability 0.
fn samples() -> Vec<SamplePosterior> {
    vec![
        s(1, 0.0, 0, &[0, 1], &[0.75, 0.25]),
        s(2, 0.0, 2, &[0, 1, 2], &[0.2, 0.5, 0.3]),
        s(3, 0.0, 1, &[2, 1], &[0.5, 0.5]),
        s(4, 0.5, 3, &[0, 1], &[1.0, 0.0]),
        s(5, 0.5, 0, &[0, 1], &[0.0, 1.0]),
    ]
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn a_stat_reads_numbers_and_null_as_nan() {
    let st: grit_sumo::eval::Stat = serde_json::from_str(r#"{"mean": 0.25, "sem": null}"#).unwrap();
    assert_eq!(st.mean, 0.25);
    assert!(st.sem.is_nan());
    let st: grit_sumo::eval::Stat = serde_json::from_str(r#"{"mean": -2.5, "sem": 0.125}"#).unwrap();
    assert_eq!((st.mean, st.sem), (-2.5, 0.125));
}

#[test]
fn per_sample_values() {
    let v = samples();
    // Ties go to the lowest goal index, not the first listed: listed in either order, and
    // three ways after a lower probability.
    assert_eq!(v[2].predicted(), Some(1));
    assert_eq!(v[1].predicted(), Some(1));
    assert_eq!(s(6, 0.0, 1, &[1, 2], &[0.5, 0.5]).predicted(), Some(1));
    assert_eq!(
        s(7, 0.0, 1, &[0, 3, 1, 2], &[0.1, 0.3, 0.3, 0.3]).predicted(),
        Some(1)
    );
    // H(0.75, 0.25) = 0.75·ln(4/3) + 0.25·ln 4 = 0.5623351446188083; / ln 2 = 0.8112781244591328.
    assert!(close(v[0].entropy(), 0.5623351446188083));
    assert!(close(v[0].norm_entropy(), 0.8112781244591328));
    // H(0.2, 0.5, 0.3) = 1.0296530140645737; / ln 3 = 0.9372305632161296.
    assert!(close(v[1].entropy(), 1.0296530140645737));
    assert!(close(v[1].norm_entropy(), 0.9372305632161296));
    // A uniform posterior has normalised entropy 1; a certain one 0 (0 ln 0 = 0).
    assert!(close(v[2].norm_entropy(), 1.0));
    assert_eq!(v[3].entropy(), 0.0);
    // True goal not reachable → p_true = 0; CE uses the floor: −ln 1e-6 = 13.815510557964274.
    assert_eq!(v[3].true_prob(), 0.0);
    assert!(close(v[3].cross_entropy(), 13.815510557964274));
    assert!(close(v[4].cross_entropy(), -PROB_FLOOR.ln()));
    // CE is −ln p(true goal), not −ln max p (the reference's bug): 1.2039728043259361.
    assert!(close(v[1].cross_entropy(), -(0.3f64.ln())));
    assert!(!close(v[1].cross_entropy(), -(0.5f64.ln())));
}

#[test]
fn sem_uses_ddof_one() {
    // [1, 0, 1]: mean 2/3, s = √(1/3), SEM = √(1/3)/√3 = 1/3.
    let st = mean_sem(&[1.0, 0.0, 1.0]);
    assert!(close(st.mean, 2.0 / 3.0));
    assert!(close(st.sem, 1.0 / 3.0));
    // [1, 2, 3, 4]: s = √(5/3) = 1.2909944487358056, SEM = 0.6454972243679028.
    assert!(close(mean_sem(&[1.0, 2.0, 3.0, 4.0]).sem, 0.6454972243679028));
    assert!(mean_sem(&[3.0]).sem.is_nan());
    assert!(mean_sem(&[]).mean.is_nan());
}

#[test]
fn max_and_min_probability_and_the_overall_sem_is_clustered_by_vehicle() {
    let e = evaluate("GRIT", &samples()).unwrap();
    // Bin 0: max [0.75, 0.5, 0.5], min [0.25, 0.2, 0.5].
    assert!(close(e.bins[0].max_prob.mean, 1.75 / 3.0));
    assert!(close(e.bins[0].min_prob.mean, 0.95 / 3.0));
    // Three vehicles, three fractions each; accuracy A [1, 1, 1], B [0, 0, 0], C [1, 0, 1].
    let right = |a: u32, f: f64| s(a, f, 0, &[0, 1], &[0.9, 0.1]);
    let wrong = |a: u32, f: f64| s(a, f, 1, &[0, 1], &[0.9, 0.1]);
    let v = vec![
        right(1, 0.0),
        right(1, 0.5),
        right(1, 1.0),
        wrong(2, 0.0),
        wrong(2, 0.5),
        wrong(2, 1.0),
        right(3, 0.0),
        wrong(3, 0.5),
        right(3, 1.0),
    ];
    let e = evaluate("GRIT", &v).unwrap();
    // Mean 5/9; cluster residual sums 4/3, −5/3, 1/3: Σ² = 14/3; SEM = √(3/2 · 14/3) / 9 = √7/9,
    // where treating the 9 samples as independent would give √(5/162) = 0.1757.
    assert!(close(e.overall.accuracy.mean, 5.0 / 9.0));
    assert!(
        close(e.overall.accuracy.sem, 7f64.sqrt() / 9.0),
        "{}",
        e.overall.accuracy.sem
    );
    // In a bin each vehicle has one sample: the plain SEM (bin 0.5: [1, 0, 0]).
    assert!(close(e.bins[5].accuracy.sem, mean_sem(&[1.0, 0.0, 0.0]).sem));
    // One vehicle: no SEM over all samples.
    let e = evaluate("GRIT", &v[..3]).unwrap();
    assert!(e.overall.accuracy.sem.is_nan() && close(e.overall.accuracy.mean, 1.0));
    // Singleton clusters: exactly `mean_sem`, bit for bit.
    let vals = [0.3, 0.1, 0.7, 0.25];
    assert_eq!(mean_sem_clustered(&vals, &[1, 2, 3, 4]), mean_sem(&vals));
}

#[test]
fn bins_and_overall() {
    let e = evaluate("GRIT", &samples()).unwrap();
    assert_eq!(e.bins.len(), 11);
    let b0 = &e.bins[0];
    assert_eq!(b0.n, 3);
    assert!(close(b0.accuracy.mean, 2.0 / 3.0));
    assert!(close(b0.accuracy.sem, 1.0 / 3.0));
    // p_true [0.75, 0.3, 0.5]: mean 0.5166666666666667; s² = 0.10166666666666667 / 2, SEM =
    // √(0.050833333333333335 / 3) = 0.13017082793177758.
    assert!(close(b0.true_goal_prob.mean, 1.55 / 3.0));
    assert!(close(b0.true_goal_prob.sem, 0.130_170_827_931_777_6));
    // Normalised entropy [0.8112781244591328, 0.9372305632161296, 1]: mean 0.9161695625584208.
    assert!(close(b0.norm_entropy.mean, 0.9161695625584208));
    // CE [−ln .75, −ln .3, ln 2] = [0.2876820724517809, 1.2039728043259361, 0.6931471805599453].
    assert!(close(b0.cross_entropy.mean, 0.7282673524458875));
    assert_eq!(b0.n_true_prob_zero, 0);

    let b5 = &e.bins[5];
    assert_eq!(b5.n, 2);
    assert_eq!(b5.accuracy.mean, 0.0);
    assert_eq!(b5.accuracy.sem, 0.0);
    assert_eq!(b5.n_true_prob_zero, 2);
    assert!(close(b5.cross_entropy.mean, 13.815510557964274));
    assert_eq!(b5.true_goal_prob.mean, 0.0);

    for k in [1, 2, 3, 4, 6, 7, 8, 9, 10] {
        assert_eq!(e.bins[k].n, 0);
        assert!(e.bins[k].accuracy.mean.is_nan());
    }
    // Overall: accuracy [1, 0, 1, 0, 0]: 0.4, s = √0.3, SEM = √0.3/√5 = 0.2449489742783178.
    assert_eq!(e.overall.n, 5);
    assert!(close(e.overall.accuracy.mean, 0.4));
    assert!(close(e.overall.accuracy.sem, 0.2449489742783178));
    assert_eq!(e.overall.n_true_prob_zero, 2);
    // Mean over non-empty bins: (2/3 + 0) / 2.
    assert!(close(e.bin_average(|m| m.accuracy), 1.0 / 3.0));
}

#[test]
fn results_do_not_depend_on_sample_order() {
    let v = samples();
    let mut r = v.clone();
    r.reverse();
    r.swap(0, 2);
    // Debug text: NaN fields of empty bins compare unequal with ==.
    assert_eq!(
        format!("{:?}", evaluate("x", &v).unwrap()),
        format!("{:?}", evaluate("x", &r).unwrap())
    );
}

#[test]
fn malformed_samples_are_errors() {
    let check = |mutate: &dyn Fn(&mut SamplePosterior), needle: &str| {
        let mut v = samples();
        mutate(&mut v[1]);
        let e = evaluate("GRIT", &v).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, EvalError::Sample { .. }), "{msg}");
        assert!(
            msg.contains("agent 2") && msg.contains(needle),
            "'{needle}' not in '{msg}'"
        );
    };
    check(&|s| s.probs[0] = 0.1, "sum to");
    check(&|s| s.probs = vec![-0.5, 1.0, 0.5], "not a finite non-negative");
    check(&|s| s.probs[2] = f64::NAN, "not a finite non-negative");
    check(
        &|s| s.probs.pop().map(|_| ()).unwrap_or(()),
        "3 goals but 2 probabilities",
    );
    check(
        &|s| s.goal_types.pop().map(|_| ()).unwrap_or(()),
        "3 goals but 2 goal types",
    );
    check(&|s| s.goals[2] = 0, "goal 0 listed twice");
    check(&|s| s.fraction_observed = 0.35, "fraction_observed 0.35");
    check(
        &|s| {
            s.goals.clear();
            s.goal_types.clear();
            s.probs.clear()
        },
        "no reachable goals",
    );
    let mut v = samples();
    v[0].agent_id = 2;
    v[0].frame_id = 0;
    let e = evaluate("GRIT", &v).unwrap_err();
    assert!(e.to_string().contains("listed twice"), "{e}");
    assert!(matches!(evaluate("GRIT", &[]).unwrap_err(), EvalError::Empty(_)));
}

#[test]
fn timing_statistics() {
    let t = timing_stats(&[4.0, 1.0, 3.0, 2.0]).unwrap();
    assert_eq!(t.n, 4);
    assert_eq!(t.mean, 2.5);
    assert!(close(t.sem, 0.6454972243679028));
    assert_eq!(t.p50, 2.5);
    // numpy.percentile([1, 2, 3, 4], 99) = 3.97.
    assert!(close(t.p99, 3.97));
    assert_eq!(t.max, 4.0);
    assert!(timing_stats(&[]).is_none());
    assert!(timing_stats(&[1.0, -1.0]).is_none());
}

/// Posteriors of a recogniser that sharpens with the fraction observed, and of a prior-only one.
fn synthetic_methods() -> (Vec<SamplePosterior>, Vec<SamplePosterior>) {
    let mut rng = rand_xoshiro::SplitMix64::seed_from_u64(7);
    let (mut grit, mut prior) = (Vec::new(), Vec::new());
    for agent in 0..80u32 {
        let n_goals = 2 + (agent % 3) as usize;
        let true_goal = (agent as usize * 7) % n_goals;
        for k in 0..=10usize {
            let f = k as f64 / 10.0;
            let goals: Vec<usize> = (0..n_goals).collect();
            let mut w: Vec<f64> = (0..n_goals).map(|_| 0.2 + rng.random::<f64>()).collect();
            w[true_goal] += 3.0 * f * f + 0.4 * rng.random::<f64>();
            let sum: f64 = w.iter().sum();
            let probs: Vec<f64> = w.iter().map(|x| x / sum).collect();
            let base = SamplePosterior {
                episode: 30,
                agent_id: agent,
                frame_id: 100 + 10 * k as u32,
                fraction_observed: f,
                true_goal,
                true_goal_type: ty(true_goal),
                goal_types: goals.iter().map(|&g| ty(g)).collect(),
                goals: goals.clone(),
                probs,
            };
            let mut p: Vec<f64> = (0..n_goals).map(|g| 1.0 + (g == 0) as u8 as f64).collect();
            let ps: f64 = p.iter().sum();
            p.iter_mut().for_each(|x| *x /= ps);
            prior.push(SamplePosterior {
                probs: p,
                ..base.clone()
            });
            grit.push(base);
        }
    }
    (grit, prior)
}

fn out_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("eval_metrics");
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn tables_are_written() {
    let tmp = tempfile::tempdir().unwrap();
    let a = evaluate("GRIT", &samples()).unwrap();
    let mut nodt = samples();
    for s in &mut nodt {
        let n = s.goals.len() as f64;
        s.probs = vec![1.0 / n; s.goals.len()];
    }
    let b = evaluate("GRIT-no-DT", &nodt).unwrap();
    let p = tmp.path().join("metrics.csv");
    write_metrics_csv(&p, &[a.clone(), b.clone()]).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 2 * 12);
    assert_eq!(
        lines[0],
        "method,fraction_observed,n,accuracy,accuracy_sem,norm_entropy,norm_entropy_sem,entropy,entropy_sem,true_goal_prob,true_goal_prob_sem,cross_entropy,cross_entropy_sem,n_true_prob_zero,prob_floor,max_prob,max_prob_sem,min_prob,min_prob_sem"
    );
    assert!(
        lines[1].starts_with("GRIT,0,3,0.6666666666666666,0.3333333333333333"),
        "{}",
        lines[1]
    );
    // An empty bin: NaN written as empty fields.
    assert_eq!(lines[2], "GRIT,0.1,0,,,,,,,,,,,0,0.000001,,,,");
    assert!(lines[12].starts_with("GRIT,all,5,0.4,"), "{}", lines[12]);
    // Uniform posteriors: normalised entropy exactly 1 in every sample.
    assert!(lines[13].starts_with("GRIT-no-DT,0,3,"), "{}", lines[13]);
    let f: Vec<&str> = lines[13].split(',').collect();
    assert_eq!(f[5], "1");

    let p = tmp.path().join("comparison.csv");
    write_comparison_csv(&p, &[a.clone(), b]).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert_eq!(header[0], "fraction_observed");
    assert_eq!(header[2], "GRIT_accuracy");
    assert_eq!(header[11], "GRIT-no-DT_accuracy");
    assert_eq!(text.lines().count(), 13);
    // Per-bin rows hold the bin's metrics (bin 0: 3 samples; bin 0.1: none), the last the
    // overall ones.
    let rows: Vec<&str> = text.lines().collect();
    assert!(rows[1].starts_with("0,3,0.6666666666666666,"), "{}", rows[1]);
    assert!(rows[2].starts_with("0.1,0,,"), "{}", rows[2]);
    assert!(text.lines().last().unwrap().starts_with("all,5,0.4,"));

    let p = tmp.path().join("predictions.csv");
    write_predictions_csv(&p, &samples()).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "episode,agent_id,frame_id,fraction_observed,true_goal,true_goal_type,predicted_goal,predicted_goal_type,true_goal_prob,max_prob,min_prob,entropy,norm_entropy,cross_entropy,goals,goal_types,probs"
    );
    // Agent 3: a tie between goals 2 and 1 goes to goal 1, whose type is written beside it.
    assert_eq!(
        text.lines().nth(3).unwrap(),
        "30,3,0,0,1,turn_left,1,turn_left,0.5,0.5,0.5,0.6931471805599453,1,0.6931471805599453,2;1,turn_right;turn_left,0.5;0.5"
    );
    // Agent 5: predicted goal 1 (P = 1), true goal 0.
    assert_eq!(
        text.lines()
            .nth(5)
            .unwrap()
            .split(',')
            .take(8)
            .collect::<Vec<_>>(),
        ["30", "5", "50", "0.5", "0", "straight_on", "1", "turn_left"]
    );

    let p = tmp.path().join("timing.csv");
    let t = timing_stats(&[1e-5, 2e-5, 3e-5]).unwrap();
    write_timing_csv(&p, &[("GRIT".into(), t)]).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "label,n,mean_s,sem_s,p50_s,p99_s,max_s"
    );
    assert!(text.lines().nth(1).unwrap().starts_with("GRIT,3,"), "{text}");
}

#[test]
fn plots_are_written_deterministically() {
    let (grit, prior) = synthetic_methods();
    let a = evaluate("GRIT", &grit).unwrap();
    let b = evaluate("GRIT-no-DT", &prior).unwrap();
    // The synthetic recogniser improves with the fraction observed; the prior does not.
    assert!(a.bins[10].accuracy.mean > a.bins[0].accuracy.mean + 0.3);
    assert!(a.bin_average(|m| m.accuracy) > b.bin_average(|m| m.accuracy));

    let dir = out_dir();
    let [svg, png] = plot_fraction_observed(
        &dir.join("fraction"),
        "synthetic test data",
        &[a.clone(), b.clone()],
    )
    .unwrap();
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.starts_with("<svg"));
    for needle in [
        "Accuracy",
        "Normalised entropy",
        "GRIT-no-DT",
        "Fraction of trajectory observed",
        "<polygon",
        // The legend says what the bands are.
        "shaded: ± SEM",
    ] {
        assert!(svg_text.contains(needle), "{needle} missing from the SVG");
    }
    let png_bytes = std::fs::read(&png).unwrap();
    assert_eq!(&png_bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(u32::from_be_bytes(png_bytes[16..20].try_into().unwrap()), 1400);
    assert_eq!(u32::from_be_bytes(png_bytes[20..24].try_into().unwrap()), 600);

    let tmp = tempfile::tempdir().unwrap();
    let [svg2, png2] =
        plot_fraction_observed(&tmp.path().join("fraction"), "synthetic test data", &[a, b]).unwrap();
    assert_eq!(std::fs::read(&svg2).unwrap(), svg_text.as_bytes());
    assert_eq!(std::fs::read(&png2).unwrap(), png_bytes);
    // Only the two outputs, no temporary files.
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 2);

    let rows = vec![
        (
            "GRIT".to_string(),
            timing_stats(&[2e-5, 3e-5, 2.5e-5, 9e-5]).unwrap(),
        ),
        (
            "GRIT-no-DT".to_string(),
            timing_stats(&[1e-6, 1.2e-6, 0.9e-6, 3e-6]).unwrap(),
        ),
    ];
    let [svg, png] = plot_timing(&dir.join("timing"), "Inference time per vehicle", &rows).unwrap();
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.contains("GRIT-no-DT") && svg_text.contains("Inference time per vehicle"));
    // In µs, as the tables, on a linear axis from 0: bar heights are in the ratio of the
    // means (41.25 µs and 1.525 µs), and each bar carries its mean.
    assert!(svg_text.contains("Inference time per vehicle (µs)"), "{svg_text}");
    assert!(
        svg_text.contains("\n0\n") && svg_text.contains("\n20\n"),
        "no ticks 0 and 20"
    );
    assert!(
        svg_text.contains("41.25 µs") && svg_text.contains("1.52 µs"),
        "{svg_text}"
    );
    let height = |fill: &str| {
        rects(&svg_text, fill)
            .iter()
            .map(|r| (attr(r, "width"), attr(r, "height")))
            .filter(|(w, _)| *w > 30.0)
            .map(|(_, h)| h)
            .next()
            .unwrap()
    };
    let ratio = height("#0072B2") / height("#E69F00");
    // 27 up to the pixel rounding of the short bar (a log axis from 0.1 gives about 2).
    assert!((20.0..40.0).contains(&ratio), "bar heights {ratio}");
    assert!(
        !svg_text.contains("e-0") && !svg_text.contains("e-1"),
        "ticks in exponent notation"
    );
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    // A single bar works too.
    plot_timing(&tmp.path().join("one"), "one", &rows[..1]).unwrap();
    assert!(plot_timing(&tmp.path().join("none"), "none", &[]).is_err());
    assert!(plot_fraction_observed(&tmp.path().join("none"), "none", &[]).is_err());
}

/// A numeric attribute of an SVG start tag's text.
fn attr(tag: &str, name: &str) -> f64 {
    let k = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
    tag[k..k + tag[k..].find('"').unwrap()].parse().unwrap()
}

/// The `<rect>` start tags of an SVG whose fill is `fill`.
fn rects(svg: &str, fill: &str) -> Vec<String> {
    svg.split("<rect")
        .skip(1)
        .map(|r| r[..r.find('>').unwrap()].to_string())
        .filter(|r| r.contains(&format!("fill=\"{fill}\"")))
        .collect()
}

/// `(x, width)` of every `<rect>` whose fill is `fill`.
fn rects_with_fill(svg: &str, fill: &str) -> Vec<(f64, f64)> {
    rects(svg, fill)
        .iter()
        .map(|r| (attr(r, "x"), attr(r, "width")))
        .collect()
}

/// `(y, height)` of every `<rect>` whose fill is `fill`.
fn rect_heights(svg: &str, fill: &str) -> Vec<(f64, f64)> {
    rects(svg, fill)
        .iter()
        .map(|r| (attr(r, "y"), attr(r, "height")))
        .collect()
}

/// `(x, font size)` of every text element holding exactly `text`, in document order.
fn texts_at(svg: &str, text: &str) -> Vec<(f64, f64)> {
    svg.split("<text")
        .skip(1)
        .filter(|t| {
            let body = &t[t.find('>').unwrap() + 1..];
            body[..body.find("</text>").unwrap()].trim() == text
        })
        .map(|t| (attr(t, "x"), attr(t, "font-size")))
        .collect()
}

/// The x and font size of the first text element holding exactly `text`.
fn text_at(svg: &str, text: &str) -> (f64, f64) {
    *texts_at(svg, text)
        .first()
        .unwrap_or_else(|| panic!("no text {text}"))
}

#[test]
fn timing_bars_sit_over_their_labels_and_titles_fit() {
    let tmp = tempfile::tempdir().unwrap();
    let stats = |v: &[f64]| timing_stats(v).unwrap();
    let rows = [
        ("first".to_string(), stats(&[2e-5, 3e-5, 2.5e-5])),
        ("second".to_string(), stats(&[1e-6, 1.2e-6, 0.9e-6])),
        ("third".to_string(), stats(&[4e-6, 5e-6, 6e-6])),
    ];
    // One bar (cosim's plot) and three: each bar has a positive width, lies inside the
    // 900 px figure, is centred under its label, and the bars do not overlap.
    for n in [1, 3] {
        let [svg, _] = plot_timing(&tmp.path().join(format!("t{n}")), "short", &rows[..n]).unwrap();
        let svg = std::fs::read_to_string(svg).unwrap();
        for (i, (label, _)) in rows[..n].iter().enumerate() {
            let fill = ["#0072B2", "#E69F00", "#009E73"][i];
            // (The legend's 20 px swatch of the first colour is not a bar.)
            let bars: Vec<(f64, f64)> = rects_with_fill(&svg, fill)
                .into_iter()
                .filter(|r| r.1 > 30.0)
                .collect();
            assert_eq!(bars.len(), 1, "{n} rows: bar {i}");
            let (x, w) = bars[0];
            assert!(
                w > 100.0 && x >= 0.0 && x + w <= 900.0,
                "{n} rows: bar {i} at {x} width {w}"
            );
            let (lx, _) = text_at(&svg, label);
            assert!(
                (x + w / 2.0 - lx).abs() <= 2.0,
                "{n} rows: bar {i} centre {} label {lx}",
                x + w / 2.0
            );
            if i > 0 {
                let (px, pw) = *rects_with_fill(&svg, ["#0072B2", "#E69F00"][i - 1])
                    .iter()
                    .find(|r| r.1 > 30.0)
                    .unwrap();
                assert!(px + pw < x, "bars {} and {i} overlap", i - 1);
            }
        }
    }
    // A title too long for the figure at the default size is drawn smaller.
    let long = "crossroad_unmarked online (cosim), seeds [8, 9, 10, 11]: inference time per vehicle";
    let [short_svg, _] = plot_timing(&tmp.path().join("s"), "short", &rows[..1]).unwrap();
    let [long_svg, _] = plot_timing(&tmp.path().join("l"), long, &rows[..1]).unwrap();
    let (_, short_size) = text_at(&std::fs::read_to_string(short_svg).unwrap(), "short");
    let (_, long_size) = text_at(&std::fs::read_to_string(long_svg).unwrap(), long);
    assert!(
        long_size < short_size * 0.9,
        "title sizes {long_size} and {short_size}"
    );
}

#[test]
fn setting_bars_are_as_high_as_their_means_and_sit_over_their_labels() {
    use grit_sumo::eval::Stat;
    let st = |mean: f64| Stat { mean, sem: 0.02 };
    let rows: Vec<SettingBars> = [(0.8, 0.5), (0.4, 0.9), (f64::NAN, f64::NAN), (0.6, 0.2)]
        .iter()
        .enumerate()
        .map(|(i, &(acc, ent))| SettingBars {
            label: format!("d={i}\nσ=0.{i}"),
            accuracy: st(acc),
            norm_entropy: st(ent),
            baseline: Some((0.5, 0.95)),
        })
        .collect();
    let tmp = tempfile::tempdir().unwrap();
    let [svg, png] = plot_settings(&tmp.path().join("s"), "settings", ("GRIT", "GRIT-no-DT"), &rows).unwrap();
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let svg = std::fs::read_to_string(svg).unwrap();
    // Per panel: the legend's swatch plus one bar per setting with a value (the NaN one has
    // none), in setting order from left to right.
    let bars: Vec<(f64, f64)> = rects_with_fill(&svg, "#0072B2")
        .into_iter()
        .zip(rect_heights(&svg, "#0072B2"))
        .map(|((x, w), (_, h))| (x + w / 2.0, h))
        .filter(|&(_, h)| h > 20.0)
        .collect();
    assert_eq!(bars.len(), 6, "{bars:?}");
    for (panel, means) in [(0, [0.8, 0.4, 0.6]), (1, [0.5, 0.9, 0.2])] {
        let b = &bars[3 * panel..3 * panel + 3];
        // Heights in proportion to the means (one pixel of rounding).
        let unit = b[0].1 / means[0];
        for (k, &(_, h)) in b.iter().enumerate() {
            assert!(
                (h - unit * means[k]).abs() <= 1.5,
                "panel {panel} bar {k}: {h} vs {}",
                unit * means[k]
            );
        }
        // Centred over the labels of settings 0, 1 and 3 of this panel.
        let label_x = |text: &str, nth: usize| texts_at(&svg, text)[nth].0;
        for (k, setting) in [0, 1, 3].into_iter().enumerate() {
            for line in [format!("d={setting}"), format!("σ=0.{setting}")] {
                let lx = label_x(&line, panel);
                assert!(
                    (b[k].0 - lx).abs() <= 2.0,
                    "panel {panel}: bar {k} at {} label {line} at {lx}",
                    b[k].0
                );
            }
        }
    }
    assert!(plot_settings(&tmp.path().join("none"), "none", ("a", "b"), &[]).is_err());
}

#[test]
fn summary_table_and_report_directory() {
    let a = evaluate("GRIT", &samples()).unwrap();
    let t = grit_sumo::eval::summary_table(std::slice::from_ref(&a));
    println!("{t}");
    let lines: Vec<&str> = t.lines().collect();
    assert_eq!(lines.len(), 2 + 12 + 1 + 1);
    assert!(
        lines[15].contains("in the `all` row it is clustered by vehicle"),
        "{t}"
    );
    assert!(lines[0].contains("GRIT accuracy") && lines[0].contains("GRIT norm. entropy"));
    // The rule under the header is exactly as wide as the columns with their two-space gaps
    // (mutation testing: its length's arithmetic was unchecked); no row is wider, and the
    // columns are right-aligned on its end.
    let width = lines[0].chars().count();
    assert_eq!(lines[1], "-".repeat(width), "{t}");
    for l in &lines[2..15] {
        assert!(l.chars().count() <= width, "{l}");
    }
    assert_eq!(lines[13].chars().count(), width, "{t}");
    assert!(
        lines[2].starts_with("     0.0") && lines[2].contains("0.667 ± 0.333"),
        "{t}"
    );
    // The sample count of each bin is its second column.
    let n_of = |line: &str| line.split_whitespace().nth(1).unwrap().to_string();
    assert_eq!(n_of(lines[0]), "n");
    assert_eq!(n_of(lines[2]), a.bins[0].n.to_string());
    assert_eq!(n_of(lines[13]), a.overall.n.to_string());
    // Empty bin shown as '-'.
    assert!(lines[3].contains(" -  "), "{t}");
    assert!(
        lines[13].starts_with("     all") && lines[13].contains("0.400 ± 0.245"),
        "{t}"
    );
    assert!(
        lines[14].starts_with("bin mean") && lines[14].contains("0.333"),
        "{t}"
    );

    let tmp = tempfile::tempdir().unwrap();
    let timing = vec![("GRIT".to_string(), timing_stats(&[1e-5, 2e-5]).unwrap())];
    let written =
        grit_sumo::eval::write_evaluation(tmp.path(), "heckstrasse", std::slice::from_ref(&a), &timing)
            .unwrap();
    let mut names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut expected: Vec<String> = grit_sumo::eval::REPORT_FILES
        .iter()
        .map(|s| s.to_string())
        .collect();
    expected.sort();
    assert_eq!(names, expected);
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 8);
    // The list a command checks before writing is the files written, in order.
    assert_eq!(written, grit_sumo::eval::evaluation_files(tmp.path(), true));
    let summary = std::fs::read_to_string(tmp.path().join("summary.txt")).unwrap();
    assert!(summary.starts_with("heckstrasse\n\n"));
    // Without timings no timing files.
    let tmp2 = tempfile::tempdir().unwrap();
    let written = grit_sumo::eval::write_evaluation(tmp2.path(), "x", std::slice::from_ref(&a), &[]).unwrap();
    assert_eq!(written.len(), 5);
    assert_eq!(written, grit_sumo::eval::evaluation_files(tmp2.path(), false));
    assert_eq!(std::fs::read_dir(tmp2.path()).unwrap().count(), 5);
    // Into the directory of the run with timings: its timing files are not this run's, and go;
    // a file of the user's stays.
    std::fs::write(tmp.path().join("notes.txt"), "mine").unwrap();
    let written = grit_sumo::eval::write_evaluation(tmp.path(), "x", &[a], &[]).unwrap();
    let mut left: Vec<String> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    let mut expected: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .chain(["notes.txt".to_string()])
        .collect();
    expected.sort();
    assert_eq!(left, expected);
}

#[test]
fn many_settings_get_a_wider_figure_with_labels_apart() {
    // 27 settings (3 × 3 × 3, as a full `grit stress` sweep): the figure widens so that the
    // labels under neighbouring bars do not run into each other.
    use grit_sumo::eval::Stat;
    let mut rows = Vec::new();
    for d in [0.5, 1.0, 1.5] {
        for sigma in [0.1, 0.5, 0.9] {
            for sd in [0.05, 0.1, 0.25] {
                rows.push(SettingBars {
                    label: format!("d={d}\nσ={sigma}\nsd={sd}"),
                    accuracy: Stat { mean: 0.7, sem: 0.05 },
                    norm_entropy: Stat { mean: 0.4, sem: 0.05 },
                    baseline: None,
                });
            }
        }
    }
    let tmp = tempfile::tempdir().unwrap();
    let [svg, _] = plot_settings(
        &tmp.path().join("many"),
        "27 settings",
        ("GRIT", "GRIT-no-DT"),
        &rows,
    )
    .unwrap();
    let svg = std::fs::read_to_string(svg).unwrap();
    let width = attr(&svg[..svg.find('>').unwrap()], "width");
    assert!(width > 1400.0, "width {width}");
    // The "sd=0.25" lines (the widest, about 70 px at 18 px) of one panel, left to right.
    let xs: Vec<f64> = texts_at(&svg, "sd=0.25").into_iter().map(|t| t.0).collect();
    assert_eq!(xs.len(), 18, "9 per panel");
    let mut all: Vec<f64> = rows
        .iter()
        .flat_map(|r| r.label.lines().last().map(str::to_string))
        .flat_map(|line| texts_at(&svg, &line).into_iter().map(|t| t.0).collect::<Vec<_>>())
        .collect();
    all.sort_by(f64::total_cmp);
    all.dedup();
    assert_eq!(all.len(), 54, "27 label positions per panel");
    for w in all.windows(2) {
        assert!(w[1] - w[0] >= 75.0, "labels {} px apart", w[1] - w[0]);
    }
}

#[test]
fn clustered_sem_with_two_vehicles() {
    // Vehicle 1: [1, 0], vehicle 2: [0, 0, 0]. n = 5, mean 0.2; cluster residual sums
    // 0.8 − 0.2 = 0.6 and 3 · (−0.2) = −0.6, Σ² = 0.72; C = 2: SEM = √(2/1 · 0.72) / 5 = 0.24.
    let st = mean_sem_clustered(&[1.0, 0.0, 0.0, 0.0, 0.0], &[1, 1, 2, 2, 2]);
    assert!(close(st.mean, 0.2) && close(st.sem, 0.24), "{st:?}");
    // The same through `evaluate`: the `all` row's accuracy SEM.
    let right = |a: u32, f: f64| s(a, f, 0, &[0, 1], &[0.9, 0.1]);
    let wrong = |a: u32, f: f64| s(a, f, 1, &[0, 1], &[0.9, 0.1]);
    let v = vec![
        right(1, 0.0),
        wrong(1, 0.5),
        wrong(2, 0.0),
        wrong(2, 0.5),
        wrong(2, 1.0),
    ];
    let e = evaluate("GRIT", &v).unwrap();
    assert!(close(e.overall.accuracy.mean, 0.2) && close(e.overall.accuracy.sem, 0.24));
}

#[test]
fn zero_durations_are_timings() {
    // Only negative or non-finite durations are refused; 0 s is a measurement.
    let t = timing_stats(&[0.0, 0.0, 3.0]).unwrap();
    assert_eq!((t.n, t.mean, t.p50, t.max), (3, 1.0, 0.0, 3.0));
}
