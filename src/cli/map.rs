//! `grit map info` and `grit map render`.

use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use grit_sumo::map::render::GoalMark;
use grit_sumo::map::{ConflictKind, LaneMap, Point};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Lane maps: print facts and problems, or draw them.
#[derive(Debug, Args)]
pub struct MapArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: MapCommand,
}

/// `grit map` subcommands.
#[derive(Debug, Subcommand)]
pub enum MapCommand {
    /// Print counts (lanes, junction and roundabout lanes, links, conflicts) and problems.
    Info(InfoArgs),
    /// Draw the map (and optionally a scenario's goals) as SVG.
    Render(RenderArgs),
}

/// `grit map info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// A SUMO `.net.xml` or a Lanelet2 `.osm` file.
    pub file: PathBuf,
    /// Projection origin for Lanelet2 maps, `LAT,LON` in degrees.
    #[arg(long, value_parser = parse_origin)]
    pub origin: Option<[f64; 2]>,
    /// Also list every lane with its flags, successors, neighbours and conflicts.
    #[arg(long)]
    pub lanes: bool,
}

/// `grit map render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// A SUMO `.net.xml` or a Lanelet2 `.osm` file.
    pub file: PathBuf,
    /// The SVG to write (a name ending in `.svg`: the drawing is SVG only).
    #[arg(long, value_parser = svg_out_arg)]
    pub out: PathBuf,
    /// A scenario file (TOML or JSON) whose `goals` are drawn.
    #[arg(long)]
    pub goals: Option<PathBuf>,
    /// Projection origin for Lanelet2 maps, `LAT,LON` in degrees (default: the origin of the
    /// `--goals` scenario file, when it is a real site's).
    #[arg(long, value_parser = parse_origin)]
    pub origin: Option<[f64; 2]>,
}

/// `grit map render --out`: a file name ending in `.svg` (any case). The drawing is SVG, and
/// a `.png` (or any other) name would get SVG bytes under a name that says otherwise.
fn svg_out_arg(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    match p.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("svg") => Ok(p),
        Some(e) => Err(format!(
            "the map is drawn as SVG only: give a name ending in .svg, not .{}",
            grit_sumo::util::escape_unprintable(e)
        )),
        None => Err("the map is drawn as SVG only: give a name ending in .svg".into()),
    }
}

/// Runs `grit map ...`.
pub fn run(args: MapArgs) -> anyhow::Result<()> {
    match args.command {
        MapCommand::Info(a) => info(a),
        MapCommand::Render(a) => render(a),
    }
}

// A clap value parser: its `String` error is the message clap shows.
fn parse_origin(s: &str) -> Result<[f64; 2], String> {
    let parts: Vec<&str> = s.split(',').collect();
    let bad = || format!("expected LAT,LON in degrees, got '{s}'");
    if parts.len() != 2 {
        return Err(bad());
    }
    let lat: f64 = parts[0].trim().parse().map_err(|_| bad())?;
    let lon: f64 = parts[1].trim().parse().map_err(|_| bad())?;
    if !(-90.0..=90.0).contains(&lat) || !(-180.0..=180.0).contains(&lon) {
        return Err(format!("origin {lat},{lon} is out of range"));
    }
    Ok([lat, lon])
}

/// Loads a map by file extension: `.net.xml` → SUMO, `.osm` → Lanelet2 (which needs the
/// projection origin). For Lanelet2 the loader's report of what it tolerated comes back too.
pub fn load_map_with_report(
    path: &Path,
    origin: Option<[f64; 2]>,
) -> anyhow::Result<(LaneMap, Option<grit_sumo::map::Lanelet2Report>)> {
    let name = path.to_string_lossy().to_ascii_lowercase();
    if name.ends_with(".net.xml") {
        if origin.is_some() {
            eprintln!("note: --origin is ignored for SUMO networks (they carry their own netOffset)");
        }
        Ok((grit_sumo::map::load_sumo_net(path)?, None))
    } else if name.ends_with(".osm") {
        let origin = origin.ok_or_else(|| {
            anyhow::anyhow!(
                "{}: a Lanelet2 map needs its projection origin: pass --origin LAT,LON \
                 (the real-site scenario files in scenarios/ give it)",
                path.display()
            )
        })?;
        let (map, report) =
            grit_sumo::map::load_lanelet2_with(path, origin, &grit_sumo::map::Lanelet2Options::default())?;
        Ok((map, Some(report)))
    } else if path.is_dir() {
        bail!(
            "{}: is a directory (expected a SUMO .net.xml or a Lanelet2 .osm file)",
            path.display()
        )
    } else {
        bail!(
            "{}: unknown map format (expected a SUMO .net.xml or a Lanelet2 .osm file)",
            path.display()
        )
    }
}

/// Loads a map by file extension (see [`load_map_with_report`]).
pub fn load_map(path: &Path, origin: Option<[f64; 2]>) -> anyhow::Result<LaneMap> {
    Ok(load_map_with_report(path, origin)?.0)
}

fn info(a: InfoArgs) -> anyhow::Result<()> {
    let (map, report) = load_map_with_report(&a.file, a.origin)?;
    out!("{}", info_text(&map, report.as_ref()))?;
    if a.lanes {
        out!("{}", lanes_text(&map))?;
    }
    Ok(())
}

/// The text `grit map info` prints: the lane map's facts, for a Lanelet2 map what its loader
/// read ([`grit_sumo::map::Lanelet2Report::facts`]), then all problems, the loader's first.
fn info_text(map: &LaneMap, report: Option<&grit_sumo::map::Lanelet2Report>) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let lanes = &map.lanes;
    let count = |f: &dyn Fn(&grit_sumo::map::Lane) -> bool| lanes.iter().filter(|l| f(l)).count();
    let _ = writeln!(s, "map:              {}", map.meta.path.display());
    let _ = writeln!(
        s,
        "source:           {}",
        match map.source {
            grit_sumo::map::MapSource::SumoNet => "SUMO network",
            grit_sumo::map::MapSource::Lanelet2 => "Lanelet2 map",
        }
    );
    let _ = writeln!(s, "lefthand:         {}", map.meta.lefthand);
    if map.meta.net_offset != [0.0, 0.0] {
        let _ = writeln!(
            s,
            "netOffset:        {:.2},{:.2}",
            map.meta.net_offset[0], map.meta.net_offset[1]
        );
    }
    if let Some([lat, lon]) = map.meta.origin {
        let _ = writeln!(s, "origin:           {lat},{lon}");
    }
    let _ = writeln!(s, "lanes:            {}", lanes.len());
    let _ = writeln!(s, "  drivable:       {}", count(&|l| l.drivable));
    let _ = writeln!(s, "  in junctions:   {}", count(&|l| l.in_junction));
    if map.source == grit_sumo::map::MapSource::Lanelet2 {
        let _ = writeln!(s, "  roundabout:     n/a (Lanelet2 maps do not mark roundabouts)");
    } else {
        let _ = writeln!(s, "  roundabout:     {}", count(&|l| l.roundabout));
    }
    let _ = writeln!(s, "  yielding:       {}", count(&|l| l.yields));
    // `+ 0.0`: an empty sum is −0.0.
    let total: f64 = lanes.iter().map(|l| l.length()).sum::<f64>() + 0.0;
    let _ = writeln!(s, "  total length:   {total:.1} m");
    let succ: usize = lanes.iter().map(|l| l.successors.len()).sum();
    let _ = writeln!(s, "successor links:  {succ}");
    let nb = lanes
        .iter()
        .flat_map(|l| [l.left, l.right])
        .flatten()
        .collect::<Vec<_>>();
    let _ = writeln!(
        s,
        "neighbour links:  {} ({} with lane change allowed)",
        nb.len(),
        nb.iter().filter(|n| n.change_allowed).count()
    );
    let mut by_kind: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, cs) in map.conflicts.iter().enumerate() {
        for c in cs.iter().filter(|c| c.other as usize > i) {
            let k = match c.kind {
                ConflictKind::Crossing => "crossing",
                ConflictKind::Merge => "merge",
                ConflictKind::Overlap => "overlap",
            };
            *by_kind.entry(k).or_default() += 1;
        }
    }
    let total_conf: usize = by_kind.values().sum();
    let detail: Vec<String> = by_kind.iter().map(|(k, n)| format!("{n} {k}")).collect();
    let _ = writeln!(
        s,
        "conflicts:        {total_conf} ({})",
        list_or_none(&detail, ", ")
    );
    if let Some(r) = report {
        s.push_str(&r.facts());
    }
    let mut problems: Vec<String> = report.map_or(vec![], |r| r.problems.clone());
    problems.extend(map.problems().iter().map(|p| p.to_string()));
    if lanes.is_empty() {
        // No lanes is a problem too, and the first.
        problems.insert(0, "the map has no lanes".into());
    }
    if problems.is_empty() {
        let _ = writeln!(s, "problems:         none");
    } else {
        let _ = writeln!(s, "problems:         {}", problems.len());
        for p in &problems {
            let _ = writeln!(s, "  {p}");
        }
    }
    s
}

/// One block per lane: flags, successors, neighbours, conflicts.
fn lanes_text(map: &LaneMap) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let name = |i: u32| map.lanes[i as usize].name.as_str();
    for (i, l) in map.lanes.iter().enumerate() {
        let mut flags = Vec::new();
        for (on, f) in [
            (l.in_junction, "junction"),
            (l.roundabout, "roundabout"),
            (l.yields, "yields"),
            (!l.drivable, "not-drivable"),
        ] {
            if on {
                flags.push(f);
            }
        }
        let _ = writeln!(
            s,
            "lane {} (#{i}) length {:.2} m width {:.2} m{}{}",
            l.name,
            l.length(),
            l.width,
            if flags.is_empty() { "" } else { " " },
            flags.join(" ")
        );
        let succ: Vec<&str> = l.successors.iter().map(|&j| name(j)).collect();
        let _ = writeln!(s, "  successors: {}", list_or_none(&succ, " "));
        for (side, nb) in [("left", l.left), ("right", l.right)] {
            if let Some(nb) = nb {
                let _ = writeln!(
                    s,
                    "  {side}: {}{}",
                    name(nb.lane),
                    if nb.change_allowed {
                        ""
                    } else {
                        " (no lane change)"
                    }
                );
            }
        }
        for c in &map.conflicts[i] {
            let _ = writeln!(
                s,
                "  {:?} with {} at ({:.2}, {:.2}), s {:.2} / {:.2}",
                c.kind,
                name(c.other),
                c.point.x,
                c.point.y,
                c.s_self,
                c.s_other
            );
        }
    }
    s
}

/// The parts of a scenario file that `render` needs.
#[derive(Debug, serde::Deserialize)]
struct GoalsFile {
    #[serde(default)]
    goal_radius: Option<f64>,
    goals: Vec<grit_sumo::scenario::Goal>,
    #[serde(default)]
    source: Option<GoalsSource>,
}

/// A real site's projection origin, from its `[source]`.
#[derive(Debug, serde::Deserialize)]
struct GoalsSource {
    #[serde(default)]
    origin: Option<grit_sumo::scenario::real::Origin>,
}

/// The projection origin a scenario file gives (a real site's `[source] origin`), if any.
fn scenario_origin(path: &Path) -> anyhow::Result<Option<[f64; 2]>> {
    Ok(parse_goals_file(path)?
        .source
        .and_then(|s| s.origin)
        .map(|o| [o.lat, o.lon]))
}

fn parse_goals_file(path: &Path) -> anyhow::Result<GoalsFile> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    let is_json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    Ok(if is_json {
        let goals = serde_json::from_str(&text)
            .with_context(|| format!("{}: not a scenario file", path.display()))?;
        if let Some(d) = grit_sumo::util::json_duplicate_key(&text) {
            anyhow::bail!(
                "{}: {}: given twice in one object (line {}, column {})",
                path.display(),
                d.path,
                d.line,
                d.column
            );
        }
        goals
    } else {
        toml::from_str(&text).with_context(|| format!("{}: not a scenario file", path.display()))?
    })
}

fn read_goals(path: &Path) -> anyhow::Result<Vec<GoalMark>> {
    let file = parse_goals_file(path)?;
    let default = file
        .goal_radius
        .unwrap_or(grit_sumo::scenario::DEFAULT_GOAL_RADIUS);
    file.goals
        .iter()
        .map(|g| {
            if !(g.x.is_finite() && g.y.is_finite()) {
                bail!("{}: goal {} has a non-finite position", path.display(), g.name);
            }
            Ok(GoalMark {
                name: g.name.clone(),
                point: Point::new(g.x, g.y),
                radius: g.radius_or(default),
            })
        })
        .collect()
}

fn render(a: RenderArgs) -> anyhow::Result<()> {
    // A real site's scenario file gives the origin its map is projected with.
    let is_osm = a.file.to_string_lossy().to_ascii_lowercase().ends_with(".osm");
    let origin = match (a.origin, &a.goals) {
        (Some(o), _) => Some(o),
        (None, Some(g)) if is_osm => scenario_origin(g)?,
        (None, _) => None,
    };
    let map = load_map(&a.file, origin)?;
    let goals = match &a.goals {
        Some(p) => read_goals(p)?,
        None => Vec::new(),
    };
    // Goals off the drivable lanes are drawn, and named: no vehicle could reach them.
    for g in &goals {
        let goal = grit_sumo::scenario::Goal {
            name: g.name.clone(),
            x: g.point.x,
            y: g.point.y,
            radius: Some(g.radius),
            types: vec![grit_sumo::scenario::GoalType::StraightOn],
        };
        if let Err(e) = grit_sumo::map::query::goal_lanes(&map, std::slice::from_ref(&goal)) {
            eprintln!("warning: {e} (drawn all the same; is the map or its origin the scenario's?)");
        }
    }
    grit_sumo::map::render::write_svg(&map, &goals, &a.out)?;
    outln!(
        "wrote {} ({} lanes, {} goals)",
        a.out.display(),
        map.lanes.len(),
        goals.len()
    )?;
    Ok(())
}

/// `items` joined by `sep`, or `none` when there are none.
fn list_or_none<T: AsRef<str>>(items: &[T], sep: &str) -> String {
    if items.is_empty() {
        "none".to_string()
    } else {
        items.iter().map(AsRef::as_ref).collect::<Vec<_>>().join(sep)
    }
}
