//! Plots like the paper's figures, as SVG and PNG (plotters; text with the bundled DejaVu Sans,
//! `assets/fonts/`, registered with `ab_glyph` so no system font is needed).
//!
//! - [`plot_fraction_observed`]: accuracy and normalised entropy against the fraction of the
//!   trajectory observed, one line per method with a shaded ±SEM band (paper Fig. "fraction
//!   observed"). The entropy panel shows the *normalised* entropy (the reference plotted the raw
//!   entropy under that title, §8.3).
//! - [`plot_timing`]: mean inference time per vehicle (in µs) as bars on a linear axis from 0,
//!   each with its mean written over it, SEM error bars (paper Fig. "inference time"), the
//!   median and the p99 as markers.
//!
//! - [`plot_settings`]: accuracy and normalised entropy per setting (one bar per setting, ±SEM,
//!   a second method as a marker), for `grit stress`: where predictions degrade.
//!
//! All write `<stem>.svg` and `<stem>.png` atomically (a temporary file renamed into place).

use super::{bin_fraction, EvalError, MethodEval, Metrics, Stat, TimingStats};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// The bundled font (DejaVu Sans), see `assets/fonts/README.md`.
pub static FONT_TTF: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The font family name plots use.
pub const FONT: &str = "sans-serif";

static REGISTER: Once = Once::new();

/// Registers the bundled font with plotters under [`FONT`] (idempotent).
pub fn register_font() {
    REGISTER.call_once(|| {
        // The bytes are a valid TrueType font committed with the crate; a failure would mean
        // a corrupted asset, which the plot tests catch (text would be missing).
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_TTF);
    });
}

/// Line colours per method, in order (colour-blind-safe Okabe–Ito palette).
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(213, 94, 0),
];

/// Size of the fraction-observed figure in pixels (SVG user units).
pub const FRACTION_SIZE: (u32, u32) = (1400, 600);
/// Size of the timing figure.
pub const TIMING_SIZE: (u32, u32) = (900, 600);

pub(crate) type DrawResult = Result<(), String>;

/// The largest font size up to `max` (and at least 12) at which `text` fits in the width of
/// `area` less 40 px (a title that would otherwise run off the figure's edges).
pub(crate) fn fitted_font_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    max: f64,
) -> f64 {
    let room = area.dim_in_pixel().0.saturating_sub(40);
    let mut size = max;
    while size > 12.0 {
        match area.estimate_text_size(text, &TextStyle::from((FONT, size).into_font())) {
            Ok((w, _)) if w > room => size -= 1.0,
            _ => break,
        }
    }
    size
}

/// White figure with a title fitted to its width; returns the area below the title.
fn titled_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, String> {
    root.fill(&WHITE).map_err(e2s)?;
    let size = fitted_font_size(&root, title, 34.0);
    root.margin(12, 0, 0, 0).titled(title, (FONT, size)).map_err(e2s)
}

/// Black text of `size` px anchored at its top centre (labels under bars).
fn centred_top(size: u32) -> TextStyle<'static> {
    TextStyle::from((FONT, size).into_font())
        .color(&BLACK)
        .pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Top,
        ))
}

/// The legend of an accuracy or entropy panel.
fn panel_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    pos: SeriesLabelPosition,
) -> DrawResult {
    chart
        .configure_series_labels()
        .position(pos)
        .margin(12)
        .legend_area_size(40)
        .label_font((FONT, 22))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(160, 160, 160))
        .draw()
        .map_err(e2s)
}

/// A titled figure of two panels side by side, accuracy left and normalised entropy right;
/// `panel(area, name, is_accuracy)` draws one.
fn accuracy_and_entropy<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    mut panel: impl FnMut(&DrawingArea<DB, Shift>, &str, bool) -> DrawResult,
) -> DrawResult {
    let root = titled_figure(root, title)?;
    let panels = root.split_evenly((1, 2));
    panel(&panels[0], "Accuracy", true)?;
    panel(&panels[1], "Normalised entropy", false)?;
    root.present().map_err(e2s)
}

/// A ±SEM whisker at `x` from `low` to `high`, with caps `cap` px to each side.
fn whisker<DB: DrawingBackend, CT: plotters::coord::CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, CT>,
    x: f64,
    (low, high): (f64, f64),
    cap: i32,
) -> DrawResult {
    let style = BLACK.stroke_width(2);
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(x, low), (x, high)],
            style,
        )))
        .map_err(e2s)?;
    chart
        .draw_series(
            [low, high]
                .into_iter()
                .map(|y| EmptyElement::at((x, y)) + PathElement::new(vec![(-cap, 0), (cap, 0)], style)),
        )
        .map_err(e2s)?;
    Ok(())
}

fn e2s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn draw_metric_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    evals: &[MethodEval],
    name: &str,
    metric: &dyn Fn(&Metrics) -> Stat,
    legend_pos: SeriesLabelPosition,
) -> DrawResult {
    let mut chart = ChartBuilder::on(area)
        .margin(20)
        .caption(name, (FONT, 30))
        .x_label_area_size(70)
        .y_label_area_size(80)
        .build_cartesian_2d(-0.02f64..1.02f64, 0f64..1.05f64)
        .map_err(e2s)?;
    chart
        .configure_mesh()
        .x_desc("Fraction of trajectory observed")
        .y_desc(name)
        .x_labels(11)
        .y_labels(11)
        .x_label_formatter(&|x| format!("{x:.1}"))
        .y_label_formatter(&|y| format!("{y:.1}"))
        .label_style((FONT, 20))
        .axis_desc_style((FONT, 24))
        .max_light_lines(1)
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(e2s)?;
    for (i, e) in evals.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let pts: Vec<(f64, Stat)> = e
            .bins
            .iter()
            .enumerate()
            .filter(|(_, m)| m.n > 0)
            .map(|(k, m)| (bin_fraction(k), metric(m)))
            .filter(|(_, s)| s.mean.is_finite())
            .collect();
        let banded: Vec<&(f64, Stat)> = pts.iter().filter(|(_, s)| s.sem.is_finite()).collect();
        if banded.len() >= 2 {
            let mut poly: Vec<(f64, f64)> = banded
                .iter()
                .map(|(x, s)| (*x, (s.mean + s.sem).min(1.05)))
                .collect();
            poly.extend(banded.iter().rev().map(|(x, s)| (*x, (s.mean - s.sem).max(0.0))));
            chart
                .draw_series(std::iter::once(Polygon::new(poly, color.mix(0.22).filled())))
                .map_err(e2s)?;
        }
        let line: Vec<(f64, f64)> = pts.iter().map(|(x, s)| (*x, s.mean)).collect();
        chart
            .draw_series(LineSeries::new(line.clone(), color.stroke_width(3)))
            .map_err(e2s)?
            .label(e.method.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], color.stroke_width(4)));
        chart
            .draw_series(line.iter().map(|&p| Circle::new(p, 5, color.filled())))
            .map_err(e2s)?;
    }
    // What the bands are: one legend entry, a band of the first colour.
    if !evals.is_empty() {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(e2s)?
            .label("shaded: ± SEM")
            .legend(|(x, y)| Rectangle::new([(x, y - 8), (x + 30, y + 8)], PALETTE[0].mix(0.22).filled()));
    }
    panel_legend(&mut chart, legend_pos)
}

fn draw_fraction<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    evals: &[MethodEval],
) -> DrawResult {
    accuracy_and_entropy(root, title, |area, name, acc| {
        if acc {
            draw_metric_panel(
                area,
                evals,
                name,
                &|m| m.accuracy,
                SeriesLabelPosition::LowerRight,
            )
        } else {
            draw_metric_panel(
                area,
                evals,
                name,
                &|m| m.norm_entropy,
                SeriesLabelPosition::LowerLeft,
            )
        }
    })
}

/// Renders with an SVG and a PNG backend and writes `<stem>.svg` and `<stem>.png` atomically.
pub(crate) fn render_both(
    stem: &Path,
    size: (u32, u32),
    draw_svg: impl FnOnce(DrawingArea<SVGBackend, Shift>) -> DrawResult,
    draw_png: impl FnOnce(DrawingArea<BitMapBackend, Shift>) -> DrawResult,
) -> Result<[PathBuf; 2], EvalError> {
    register_font();
    let svg_path = stem.with_extension("svg");
    let png_path = stem.with_extension("png");
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw_svg(root).map_err(|message| EvalError::Plot {
            path: svg_path.clone(),
            message,
        })?;
    }
    crate::util::write_bytes_atomic(&svg_path, svg.as_bytes())?;

    // PNG: plotters encodes when the backend is presented; draw into a temporary file next to
    // the target and rename it into place.
    let tmp = crate::util::temp_beside(&png_path, ".png")?;
    {
        let root = BitMapBackend::new(tmp.path(), size).into_drawing_area();
        draw_png(root).map_err(|message| EvalError::Plot {
            path: png_path.clone(),
            message,
        })?;
    }
    crate::util::persist(tmp, &png_path)?;
    Ok([svg_path, png_path])
}

/// Draws accuracy and normalised entropy against the fraction observed for several methods
/// (GRIT, GRIT-no-DT, ...), with shaded ±SEM bands, to `<stem>.svg` and `<stem>.png`.
/// Returns the two paths.
pub fn plot_fraction_observed(
    stem: &Path,
    title: &str,
    evals: &[MethodEval],
) -> Result<[PathBuf; 2], EvalError> {
    if evals.is_empty() {
        return Err(EvalError::Empty("no methods to plot".into()));
    }
    render_both(
        stem,
        FRACTION_SIZE,
        |r| draw_fraction(r, title, evals),
        |r| draw_fraction(r, title, evals),
    )
}

fn draw_timing<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    rows: &[(String, TimingStats)],
) -> DrawResult {
    root.fill(&WHITE).map_err(e2s)?;
    // Drawn in µs, the unit of the tables beside the figure.
    let rows: Vec<(String, TimingStats)> = rows
        .iter()
        .map(|(label, t)| {
            let us = |v: f64| v * 1e6;
            (
                label.clone(),
                TimingStats {
                    n: t.n,
                    mean: us(t.mean),
                    sem: us(t.sem),
                    p50: us(t.p50),
                    p99: us(t.p99),
                    max: us(t.max),
                },
            )
        })
        .collect();
    let rows = rows.as_slice();
    // A linear axis from 0, so that bar lengths compare (a log axis made a bar's length
    // depend on where the axis starts); each bar carries its mean as text, which keeps a
    // short bar readable beside a long one.
    let hi_val = rows
        .iter()
        // The maximum is not drawn: it would only stretch the axis.
        .flat_map(|(_, t)| [t.mean + t.sem.max(0.0), t.p99])
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let (lo, hi) = (0.0, if hi_val > 0.0 { hi_val * 1.35 } else { 1.0 });
    // Row i occupies x in [i, i + 1] and is drawn around i + 0.5. A plain numeric axis, with
    // the labels placed under the bars by hand: plotters' segmented axis maps a single
    // segment (0..0) onto a bar of negative width.
    let n = rows.len() as f64;
    let mut chart = ChartBuilder::on(&root)
        .margin(20)
        .caption(title, (FONT, fitted_font_size(&root, title, 30.0)))
        .x_label_area_size(60)
        .y_label_area_size(110)
        .build_cartesian_2d(0.0..n, lo..hi)
        .map_err(e2s)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_labels(8)
        // As many decimals as the tick spacing needs (about hi / 8): 0, 10, 20 or 0.0, 0.5.
        .y_label_formatter(&|y| {
            let decimals = (-(hi / 8.0).log10()).ceil().max(0.0) as usize;
            format!("{:.*}", decimals, y.abs())
        })
        .y_desc("Inference time per vehicle (µs)")
        .label_style((FONT, 20))
        .axis_desc_style((FONT, 22))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()
        .map_err(e2s)?;
    let label_style = centred_top(20);
    for (i, (label, _)) in rows.iter().enumerate() {
        let (x, y) = chart.backend_coord(&(i as f64 + 0.5, lo));
        root.draw(&Text::new(label.clone(), (x, y + 10), label_style.clone()))
            .map_err(e2s)?;
    }
    for (i, (_, t)) in rows.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let x = i as f64 + 0.5;
        if t.mean > 0.0 {
            let bar = Rectangle::new([(x - 0.38, lo), (x + 0.38, t.mean)], color.mix(0.8).filled());
            chart.draw_series(std::iter::once(bar)).map_err(e2s)?;
        }
        if t.sem.is_finite() && t.mean > 0.0 {
            whisker(&mut chart, x, ((t.mean - t.sem).max(lo), t.mean + t.sem), 12)?;
        }
        if t.mean.is_finite() {
            // The mean, left of the bar's top (the p99 marker sits above its centre).
            let (px, py) = chart.backend_coord(&(x - 0.36, t.mean));
            root.draw(&Text::new(
                format!("{} µs", crate::util::fixed_or_sig(t.mean, 2)),
                (px, py - 26),
                (FONT, 20).into_font().color(&BLACK),
            ))
            .map_err(e2s)?;
        }
    }
    let p99: Vec<(f64, f64)> = rows
        .iter()
        .enumerate()
        .filter(|(_, (_, t))| t.p99 > 0.0)
        .map(|(i, (_, t))| (i as f64 + 0.5, t.p99))
        .collect();
    chart
        .draw_series(p99.into_iter().map(|p| TriangleMarker::new(p, 9, BLACK.filled())))
        .map_err(e2s)?
        .label("p99")
        .legend(|(x, y)| TriangleMarker::new((x + 10, y), 9, BLACK.filled()));
    // The bars' legend entry: the mean with its ±SEM whisker.
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(e2s)?
        .label("mean ± SEM")
        .legend(|(x, y)| {
            EmptyElement::at((x, y))
                + Rectangle::new([(0, -7), (20, 7)], PALETTE[0].mix(0.8).filled())
                + PathElement::new(vec![(10, -10), (10, 10)], BLACK.stroke_width(2))
        });
    let p50: Vec<(f64, f64)> = rows
        .iter()
        .enumerate()
        .filter(|(_, (_, t))| t.p50 > 0.0)
        .map(|(i, (_, t))| (i as f64 + 0.5, t.p50))
        .collect();
    chart
        .draw_series(p50.into_iter().map(|p| Cross::new(p, 7, BLACK.stroke_width(2))))
        .map_err(e2s)?
        .label("median")
        .legend(|(x, y)| Cross::new((x + 10, y), 7, BLACK.stroke_width(2)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .margin(12)
        .label_font((FONT, 20))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(160, 160, 160))
        .draw()
        .map_err(e2s)?;
    root.present().map_err(e2s)?;
    Ok(())
}

/// Draws the mean inference time per label (method and/or scenario) as bars on a linear axis
/// from 0, each with its mean written over it, SEM error bars, the median as a cross and the p99 as a triangle, to `<stem>.svg` and
/// `<stem>.png`. Returns the two paths.
pub fn plot_timing(
    stem: &Path,
    title: &str,
    rows: &[(String, TimingStats)],
) -> Result<[PathBuf; 2], EvalError> {
    if rows.is_empty() {
        return Err(EvalError::Empty("no timings to plot".into()));
    }
    render_both(
        stem,
        TIMING_SIZE,
        |r| draw_timing(r, title, rows),
        |r| draw_timing(r, title, rows),
    )
}

/// One setting (one group of bars) of [`plot_settings`].
#[derive(Debug, Clone)]
pub struct SettingBars {
    /// The label under the bars; `\n` starts a new line.
    pub label: String,
    /// The first method's accuracy and normalised entropy (drawn as bars with ±SEM).
    pub accuracy: Stat,
    /// See [`Self::accuracy`].
    pub norm_entropy: Stat,
    /// The second method's accuracy and normalised entropy (drawn as diamonds), if any.
    pub baseline: Option<(f64, f64)>,
}

fn draw_settings_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    name: &str,
    methods: (&str, &str),
    rows: &[SettingBars],
    value: &dyn Fn(&SettingBars) -> (Stat, Option<f64>),
    legend_pos: SeriesLabelPosition,
) -> DrawResult {
    let n = rows.len() as f64;
    let lines = rows.iter().map(|r| r.label.lines().count()).max().unwrap_or(1) as u32;
    let mut chart = ChartBuilder::on(area)
        .margin(20)
        .caption(name, (FONT, 30))
        .x_label_area_size(20 + 24 * lines)
        .y_label_area_size(80)
        // Room above 1 for the legend, which then covers no bar or marker.
        .build_cartesian_2d(0.0..n, 0f64..1.3f64)
        .map_err(e2s)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_labels(14)
        .y_label_formatter(&|y| {
            if *y <= 1.0 + 1e-9 {
                format!("{y:.1}")
            } else {
                String::new()
            }
        })
        .y_desc(name)
        .label_style((FONT, 20))
        .axis_desc_style((FONT, 24))
        .max_light_lines(1)
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(e2s)?;
    let style = centred_top(SETTING_LABEL_FONT as u32);
    // `backend_coord` is in the figure's pixels, `area.draw` in the panel's.
    let (bx, by) = area.get_base_pixel();
    for (i, r) in rows.iter().enumerate() {
        let (x, y) = chart.backend_coord(&(i as f64 + 0.5, 0.0));
        let (x, y) = (x - bx, y - by);
        for (k, line) in r.label.lines().enumerate() {
            area.draw(&Text::new(
                line.to_string(),
                (x, y + 8 + 22 * k as i32),
                style.clone(),
            ))
            .map_err(e2s)?;
        }
    }
    let color = PALETTE[0];
    let bars: Vec<(f64, Stat)> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| (i as f64 + 0.5, value(r).0))
        .filter(|(_, s)| s.mean.is_finite())
        .collect();
    chart
        .draw_series(
            bars.iter().map(|&(x, s)| {
                Rectangle::new([(x - 0.35, 0.0), (x + 0.35, s.mean)], color.mix(0.8).filled())
            }),
        )
        .map_err(e2s)?
        .label(methods.0.to_string())
        .legend(move |(x, y)| Rectangle::new([(x, y - 8), (x + 24, y + 8)], color.mix(0.8).filled()));
    for &(x, s) in bars.iter().filter(|(_, s)| s.sem.is_finite()) {
        whisker(
            &mut chart,
            x,
            ((s.mean - s.sem).max(0.0), (s.mean + s.sem).min(1.0)),
            8,
        )?;
    }
    let base: Vec<(f64, f64)> = rows
        .iter()
        .enumerate()
        .filter_map(|(i, r)| value(r).1.filter(|v| v.is_finite()).map(|v| (i as f64 + 0.5, v)))
        .collect();
    if !base.is_empty() {
        let c = PALETTE[1];
        let diamond = move |(x, y): (i32, i32)| {
            Polygon::new(vec![(x, y - 8), (x + 8, y), (x, y + 8), (x - 8, y)], c.filled())
        };
        chart
            .draw_series(base.into_iter().map(|p| EmptyElement::at(p) + diamond((0, 0))))
            .map_err(e2s)?
            .label(methods.1.to_string())
            .legend(move |(x, y)| diamond((x + 12, y)));
    }
    panel_legend(&mut chart, legend_pos)
}

fn draw_settings<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    methods: (&str, &str),
    rows: &[SettingBars],
) -> DrawResult {
    accuracy_and_entropy(root, title, |area, name, acc| {
        let value = |r: &SettingBars| {
            if acc {
                (r.accuracy, r.baseline.map(|b| b.0))
            } else {
                (r.norm_entropy, r.baseline.map(|b| b.1))
            }
        };
        draw_settings_panel(area, name, methods, rows, &value, SeriesLabelPosition::UpperRight)
    })
}

/// The size of a [`plot_settings`] figure: [`FRACTION_SIZE`], widened so that each setting's
/// slot is wider than its widest label line (many settings would otherwise overlap their
/// labels).
fn settings_size(rows: &[SettingBars]) -> (u32, u32) {
    register_font();
    let mut scratch = String::new();
    let probe = SVGBackend::with_string(&mut scratch, (10, 10)).into_drawing_area();
    let style = TextStyle::from((FONT, SETTING_LABEL_FONT).into_font());
    let widest = rows
        .iter()
        .flat_map(|r| r.label.lines())
        .map(|line| {
            probe
                .estimate_text_size(line, &style)
                .map(|(w, _)| w)
                .unwrap_or(0)
        })
        .max()
        .unwrap_or(0);
    let slot = (widest + 16).max(40);
    // Per panel: the slots plus the y-label area and margins (as in `draw_settings_panel`).
    let panel = rows.len() as u32 * slot + 140;
    (FRACTION_SIZE.0.max(2 * panel), FRACTION_SIZE.1)
}

/// Font size of the setting labels under the bars.
const SETTING_LABEL_FONT: f64 = 18.0;

/// Draws accuracy and normalised entropy per setting, side by side: one bar (±SEM) per setting
/// for the first of `methods`, a diamond for the second, to `<stem>.svg` and `<stem>.png`.
/// Returns the two paths.
pub fn plot_settings(
    stem: &Path,
    title: &str,
    methods: (&str, &str),
    rows: &[SettingBars],
) -> Result<[PathBuf; 2], EvalError> {
    if rows.is_empty() {
        return Err(EvalError::Empty("no settings to plot".into()));
    }
    render_both(
        stem,
        settings_size(rows),
        |r| draw_settings(r, title, methods, rows),
        |r| draw_settings(r, title, methods, rows),
    )
}
