//! Demand generation from scenario parameters: deterministic bytes, flows over every
//! origin–destination pair with the right rates, overrides, vehicle types, and typed errors
//! for bad parameters. Also the SUMO options of a recording run.

use grit_sumo::scenario::synthetic::{self, Arrivals, DemandParams, DepartSpeed, SimOptions, SumoOutputs};
use grit_sumo::scenario::{Scenario, ScenarioError};
use std::collections::BTreeMap;
use std::path::Path;

fn load(name: &str) -> Scenario {
    let dir = grit_sumo::util::repo_dir().join("sumo_nets").join(name);
    let path = dir.join("scenario.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut s: Scenario = toml::from_str(&text).unwrap();
    s.dir = dir;
    s
}

fn defaults(s: &Scenario) -> DemandParams {
    (*synthetic::sumo_source(s).unwrap().demand).clone()
}

/// (flow id, vehicles per hour) read back from a routes file, with its insertion attribute.
fn flows_in(xml: &str) -> BTreeMap<String, (String, f64)> {
    let doc = roxmltree::Document::parse(xml).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("flow"))
        .map(|f| {
            let id = f.attribute("id").unwrap().to_string();
            if let Some(p) = f.attribute("period") {
                let rate: f64 = p
                    .trim_start_matches("exp(")
                    .trim_end_matches(')')
                    .parse()
                    .unwrap();
                (id, ("poisson".to_string(), rate * 3600.0))
            } else {
                let p: f64 = f.attribute("probability").unwrap().parse().unwrap();
                (id, ("binomial".to_string(), p * 3600.0))
            }
        })
        .collect()
}

#[test]
fn demand_is_deterministic_and_written_atomically() {
    let s = load("crossroad_marked");
    let p = defaults(&s);
    let a = synthetic::demand_xml(&s, &p).unwrap();
    let b = synthetic::demand_xml(&s, &p).unwrap();
    assert_eq!(a, b);
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sub/demand.rou.xml");
    synthetic::write_demand(&s, &p, &out).unwrap();
    assert_eq!(std::fs::read_to_string(&out).unwrap(), a);
    // A different parameter gives different bytes.
    let mut q = p.clone();
    q.sigma = 0.2;
    assert_ne!(synthetic::demand_xml(&s, &q).unwrap(), a);
}

#[test]
fn flows_cover_every_od_pair_with_the_arm_rates() {
    for (name, pairs) in [
        ("t_junction", 6),
        ("crossroad_marked", 12),
        ("crossroad_unmarked", 12),
        ("roundabout", 16),
    ] {
        let s = load(name);
        let src = synthetic::sumo_source(&s).unwrap();
        let xml = synthetic::demand_xml(&s, &defaults(&s)).unwrap();
        let flows = flows_in(&xml);
        assert_eq!(flows.len(), pairs, "{name}");
        for arm in &src.arms {
            let total: f64 = flows
                .iter()
                .filter(|(id, _)| id.starts_with(&format!("{}_", arm.name)))
                .map(|(_, (_, v))| v)
                .sum();
            // Rates are printed with 6 decimals per second.
            assert!(
                (total - arm.vehs_per_hour).abs() < 0.02,
                "{name}: arm {} sends {total} veh/h, expected {}",
                arm.name,
                arm.vehs_per_hour
            );
            let u_turn = format!("{0}_{0}", arm.name);
            assert_eq!(
                flows.contains_key(&u_turn),
                src.u_turn_weight > 0.0,
                "{name}: U-turn flow {u_turn}"
            );
        }
        assert!(flows.values().all(|(k, _)| k == "poisson"));
    }
}

#[test]
fn shares_and_overrides_change_the_rates() {
    let s = load("t_junction");
    let mut p = defaults(&s);
    let base = synthetic::od_flows(&s, &p).unwrap();
    let rate =
        |fl: &[synthetic::OdFlow], id: &str| fl.iter().find(|f| f.id == id).map(|f| f.vehs_per_hour).unwrap();
    // west: 450 veh/h split east 1.0 : south 0.6.
    assert!((rate(&base, "west_east") - 450.0 / 1.6).abs() < 1e-9);
    assert!((rate(&base, "west_south") - 450.0 * 0.6 / 1.6).abs() < 1e-9);
    assert_eq!(base.iter().find(|f| f.id == "west_west"), None);
    assert_eq!(base.iter().find(|f| f.id == "west_east").unwrap().from, "W2C");
    assert_eq!(base.iter().find(|f| f.id == "west_east").unwrap().to, "C2E");

    p.density_scale = 2.0;
    let doubled = synthetic::od_flows(&s, &p).unwrap();
    assert!((rate(&doubled, "south_west") - 2.0 * rate(&base, "south_west")).abs() < 1e-9);

    p.density_scale = 1.0;
    p.per_arm = Some(BTreeMap::from([("south".to_string(), 0.0)]));
    p.goal_shares = Some(BTreeMap::from([("south".to_string(), 1.0)]));
    let f = synthetic::od_flows(&s, &p).unwrap();
    assert!(
        f.iter().all(|f| f.origin != "south"),
        "an arm with 0 veh/h sends nothing"
    );
    assert!((rate(&f, "west_south") - 225.0).abs() < 1e-9);
}

#[test]
fn vehicle_types_follow_the_parameters() {
    let s = load("roundabout");
    let mut p = defaults(&s);
    p.sigma = 0.3;
    p.speed_dev = 0.15;
    p.truck_share = 0.1;
    p.arrivals = Arrivals::Binomial;
    p.depart_speed = DepartSpeed::Max;
    let xml = synthetic::demand_xml(&s, &p).unwrap();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let dist = doc
        .descendants()
        .find(|n| n.has_tag_name("vTypeDistribution"))
        .unwrap();
    let types: Vec<_> = dist.children().filter(|n| n.has_tag_name("vType")).collect();
    assert_eq!(types.len(), 2);
    let car = types.iter().find(|t| t.attribute("id") == Some("car")).unwrap();
    let truck = types.iter().find(|t| t.attribute("id") == Some("truck")).unwrap();
    assert_eq!(car.attribute("sigma"), Some("0.3"));
    assert_eq!(car.attribute("probability"), Some("0.9"));
    assert_eq!(car.attribute("speedFactor"), Some("normc(1,0.15,0.2,2)"));
    assert_eq!(truck.attribute("vClass"), Some("truck"));
    assert_eq!(truck.attribute("probability"), Some("0.1"));
    for f in doc.descendants().filter(|n| n.has_tag_name("flow")) {
        assert_eq!(f.attribute("departSpeed"), Some("max"));
        assert_eq!(f.attribute("departLane"), Some("best"));
        assert_eq!(f.attribute("type"), Some("mix"));
        assert!(f.attribute("probability").is_some() && f.attribute("period").is_none());
    }
    p.truck_share = 0.0;
    let xml = synthetic::demand_xml(&s, &p).unwrap();
    assert!(!xml.contains(r#"vClass="truck""#));
}

#[test]
fn bad_parameters_are_typed_errors() {
    let s = load("t_junction");
    let p = defaults(&s);
    let cases: Vec<(DemandParams, &str)> = vec![
        (
            DemandParams {
                sigma: 1.5,
                ..p.clone()
            },
            "sigma",
        ),
        (
            DemandParams {
                density_scale: f64::NAN,
                ..p.clone()
            },
            "density_scale",
        ),
        (
            DemandParams {
                truck_share: -0.1,
                ..p.clone()
            },
            "truck_share",
        ),
        (
            DemandParams {
                end: 0.0,
                ..p.clone()
            },
            "end",
        ),
        (
            DemandParams {
                per_arm: Some(BTreeMap::from([("nowhere".to_string(), 10.0)])),
                ..p.clone()
            },
            "unknown arm 'nowhere'",
        ),
        (
            DemandParams {
                per_arm: Some(BTreeMap::from([("west".to_string(), 1e9)])),
                ..p.clone()
            },
            "per_arm.west must lie in [0, 100000]",
        ),
        (
            DemandParams {
                goal_shares: Some(BTreeMap::from([("east".to_string(), -1.0)])),
                ..p.clone()
            },
            "goal_shares.east",
        ),
        (
            DemandParams {
                density_scale: 20.0,
                arrivals: Arrivals::Binomial,
                ..p.clone()
            },
            "binomial",
        ),
        // Shares that are each finite but overflow when summed (they used to give NaN rates
        // and a SUMO run that never ended).
        (
            DemandParams {
                goal_shares: Some(
                    ["west", "east", "south"]
                        .iter()
                        .map(|a| (a.to_string(), 1e308))
                        .collect(),
                ),
                ..p.clone()
            },
            "not a finite number",
        ),
        // A positive rate too small to be written (SUMO refused `exp(0)`).
        (
            DemandParams {
                density_scale: 1e-6,
                ..p.clone()
            },
            "below the smallest rate",
        ),
    ];
    for (params, needle) in cases {
        match synthetic::demand_xml(&s, &params) {
            Err(ScenarioError::Invalid { path, message }) => {
                assert!(message.contains(needle), "'{message}' should mention '{needle}'");
                assert!(path.ends_with("t_junction/scenario.toml"));
            }
            other => panic!("expected an Invalid error mentioning {needle}, got {other:?}"),
        }
    }
}

/// The error of parsing a scenario file's text.
fn parse_err(text: &str) -> String {
    toml::from_str::<Scenario>(text).unwrap_err().to_string()
}

#[test]
fn scenario_files_reject_unknown_source_fields() {
    let text =
        std::fs::read_to_string(grit_sumo::util::repo_dir().join("sumo_nets/t_junction/scenario.toml"))
            .unwrap();
    // The error points at the key's own line (serde's tagged enum reported the `[source]`
    // header), in `[source]` and in its sub-tables.
    // The 1-based line of the needle's first character that is not a newline.
    let line_of = |t: &str, needle: &str| {
        let at = t.find(needle).unwrap() + needle.len() - needle.trim_start_matches('\n').len();
        t[..at].matches('\n').count() + 1
    };
    for (from, to, key) in [
        ("[source.demand]\n", "[source.demand]\nsigmaa = 0.3\n", "sigmaa"),
        ("\nroutes = ", "\nroutez = ", "routez"),
        ("[source.plain]\n", "[source.plain]\nnodez = \"x\"\n", "nodez"),
    ] {
        let bad = text.replacen(from, to, 1);
        assert_ne!(bad, text);
        let err = toml::from_str::<Scenario>(&bad).unwrap_err().to_string();
        let line = line_of(&bad, &format!("\n{key} ="));
        assert!(
            err.contains(&format!("unknown field `{key}`"))
                && err.contains(&format!("at line {line}, column 1")),
            "{key} on line {line}: {err}"
        );
    }
    // The same in a real site's `[source]` and its origin.
    let real =
        std::fs::read_to_string(grit_sumo::util::repo_dir().join("scenarios/heckstrasse.toml")).unwrap();
    for (from, to, key, needle) in [
        ("\nlocation_id = ", "\nlocation = ", "location", "\nlocation ="),
        ("origin = { lat = ", "origin = { latt = ", "latt", "latt"),
    ] {
        let bad = real.replacen(from, to, 1);
        assert_ne!(bad, real);
        let err = toml::from_str::<Scenario>(&bad).unwrap_err().to_string();
        let line = line_of(&bad, needle);
        assert!(
            err.contains(&format!("unknown field `{key}`"))
                && err.contains(&format!("at line {line}, column")),
            "{key} on line {line}: {err}"
        );
    }
    // JSON scenario files: `kind` first (as serde writes it) or not (a serde_json::Value
    // sorts its keys), the same scenario; an unknown key is refused there too.
    let b: Scenario = toml::from_str(&text).unwrap();
    let json = serde_json::to_string(&b).unwrap();
    assert!(json.contains("\"source\":{\"kind\":\"sumo\""), "{json}");
    assert_eq!(serde_json::from_str::<Scenario>(&json).unwrap(), b);
    let sorted = serde_json::to_string(&serde_json::from_str::<serde_json::Value>(&json).unwrap()).unwrap();
    assert!(!sorted.contains("\"source\":{\"kind\""), "{sorted}");
    assert_eq!(serde_json::from_str::<Scenario>(&sorted).unwrap(), b);
    let bad = json.replacen("\"kind\":\"sumo\",", "\"kind\":\"sumo\",\"routez\":1,", 1);
    let err = serde_json::from_str::<Scenario>(&bad).unwrap_err().to_string();
    assert!(err.contains("unknown field `routez`"), "{err}");
    // `kind` need not be the table's first key (the table is then read buffered).
    let moved = text.replacen("kind = \"sumo\"\n", "", 1).replacen(
        "[source.plain]\n",
        "kind = \"sumo\"\n\n[source.plain]\n",
        1,
    );
    assert_ne!(moved, text);
    let a: Scenario = toml::from_str(&moved).unwrap();
    let b: Scenario = toml::from_str(&text).unwrap();
    assert_eq!(a, b);
    let err = toml::from_str::<Scenario>(&moved.replacen("\nroutes = ", "\nroutez = ", 1))
        .unwrap_err()
        .to_string();
    assert!(err.contains("unknown field `routez`"), "{err}");
    // Read buffered, a value keeps its TOML meaning (`nan` is a number, which validation
    // refuses; buffered as JSON it read as null) and an error names the key it is at.
    let nan = moved.replacen("kind = \"sumo\"\n", "kind = \"sumo\"\nu_turn_weight = nan\n", 1);
    let s: Scenario = toml::from_str(&nan).unwrap();
    let grit_sumo::scenario::Source::Sumo(src) = &s.source else {
        panic!("a sumo source")
    };
    assert!(src.u_turn_weight.is_nan());
    let (_t, file) = edited_t_junction(|t| {
        t.replacen("kind = \"sumo\"\n", "", 1).replacen(
            "[source.plain]\n",
            "kind = \"sumo\"\nu_turn_weight = nan\n\n[source.plain]\n",
            1,
        )
    });
    let err = Scenario::load_validated(&file).unwrap_err().to_string();
    assert!(
        err.contains("u_turn_weight must be a finite number ≥ 0, got NaN"),
        "{err}"
    );
    let err = parse_err(&nan.replacen("u_turn_weight = nan", "u_turn_weight = \"x\"", 1));
    assert!(
        err.contains("key `source.u_turn_weight`: invalid type: string"),
        "{err}"
    );
    let err = parse_err(&moved.replacen("\nnodes = ", "\nnodez = ", 1));
    assert!(
        err.contains("key `source.plain.nodez`: unknown field `nodez`"),
        "{err}"
    );
    let no_net = moved.replacen("\nnet = \"t_junction.net.xml\"", "", 1);
    assert_ne!(no_net, moved);
    let err = parse_err(&no_net);
    assert!(err.contains("key `source`: missing field `net`"), "{err}");
    let err = toml::from_str::<Scenario>(&text.replacen("kind = \"sumo\"\n", "", 1))
        .unwrap_err()
        .to_string();
    assert!(err.contains("missing field `kind`"), "{err}");
    let err = toml::from_str::<Scenario>(&text.replacen("kind = \"sumo\"", "kind = \"fake\"", 1))
        .unwrap_err()
        .to_string();
    assert!(err.contains("unknown variant `fake`"), "{err}");
}

#[test]
fn sumo_args_of_a_recording_run() {
    let s = load("t_junction");
    let src = synthetic::sumo_source(&s).unwrap();
    let mut o = SimOptions::for_scenario(src, 7);
    o.outputs = SumoOutputs {
        statistics: Some("st.xml".into()),
        tripinfo: Some("ti.xml".into()),
        ..Default::default()
    };
    let a = synthetic::sumo_args(&s, Path::new("d.rou.xml"), &o).unwrap();
    let after = |flag: &str| {
        let i = a
            .iter()
            .position(|x| x == flag)
            .unwrap_or_else(|| panic!("{flag} missing"));
        a[i + 1].clone()
    };
    assert_eq!(after("--seed"), "7");
    assert_eq!(after("--step-length"), "0.04");
    assert_eq!(after("--end"), "300");
    assert_eq!(after("--time-to-teleport"), "-1");
    assert_eq!(after("--collision.action"), "warn");
    assert_eq!(after("--route-files"), "d.rou.xml");
    assert_eq!(after("--statistic-output"), "st.xml");
    assert_eq!(after("--tripinfo-output.write-unfinished"), "true");
    assert!(Path::new(&after("--net-file")).ends_with("sumo_nets/t_junction/t_junction.net.xml"));
    assert!(!a.iter().any(|x| x == "--summary-output"));
    o.step_length = 0.0;
    assert!(synthetic::sumo_args(&s, Path::new("d.rou.xml"), &o).is_err());
}

#[test]
fn committed_default_demand_is_up_to_date() {
    let regen = std::env::var_os("GRIT_REGEN_NETS").is_some_and(|v| v == "1");
    let mut stale = Vec::new();
    for name in [
        "t_junction",
        "crossroad_marked",
        "crossroad_unmarked",
        "roundabout",
    ] {
        let s = load(name);
        let path = synthetic::routes_path(&s)
            .unwrap()
            .expect("a committed routes file");
        let fresh = synthetic::demand_xml(&s, &defaults(&s)).unwrap();
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed != fresh {
            if regen {
                synthetic::write_demand(&s, &defaults(&s), &path).unwrap();
                eprintln!("regenerated {}", path.display());
            } else {
                stale.push(path.display().to_string());
            }
        }
    }
    assert!(
        stale.is_empty(),
        "stale demand (run sumo_nets/regen.sh): {}",
        stale.join(", ")
    );
}

/// Writes a copy of the T-junction's scenario.toml (its net by absolute path) edited by
/// `edit` into a temporary directory; returns the directory and the file.
fn edited_t_junction(edit: impl Fn(String) -> String) -> (tempfile::TempDir, std::path::PathBuf) {
    let src = grit_sumo::util::repo_dir().join("sumo_nets/t_junction");
    let text = std::fs::read_to_string(src.join("scenario.toml")).unwrap();
    let net = src.join("t_junction.net.xml");
    let text = text.replace(
        "net = \"t_junction.net.xml\"",
        &format!("net = {:?}", net.to_str().unwrap()),
    );
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("scenario.toml");
    std::fs::write(&file, edit(text)).unwrap();
    (tmp, file)
}

#[test]
fn scenario_file_keys_are_checked_on_load() {
    let (_t, ok) = edited_t_junction(|s| s);
    Scenario::load_validated(&ok).unwrap();
    // A name that is not letters, digits, '_' and '-' is refused by the plain load already
    // (file names are built from it).
    // Every case is tried; the failures are reported together.
    let mut failures = Vec::new();
    for bad in ["../../etc", "a/b", "", "t junction"] {
        let (_t, file) =
            edited_t_junction(|s| s.replacen("name = \"t_junction\"", &format!("name = {bad:?}"), 1));
        match Scenario::load(&file) {
            Err(ScenarioError::Invalid { path, message }) => {
                assert_eq!(path, file);
                assert!(
                    message.contains("name") && message.contains(&format!("'{bad}'")),
                    "{message}"
                );
            }
            other => failures.push(format!("name {bad:?}: {other:?}")),
        }
    }
    // [source.sim] keys and the arms' rates.
    let cases: [(&str, &str, &str); 9] = [
        (
            "gridlock_after = 120.0",
            "gridlock_after = -1.0",
            "source.sim.gridlock_after",
        ),
        (
            "gridlock_after = 120.0",
            "gridlock_after = nan",
            "source.sim.gridlock_after",
        ),
        (
            "lanechange_duration = 2.0",
            "lanechange_duration = nan",
            "source.sim.lanechange_duration",
        ),
        (
            "lanechange_duration = 2.0",
            "lanechange_duration = -2.0",
            "source.sim.lanechange_duration",
        ),
        (
            "step_length = 0.04",
            "step_length = 1e9",
            "source.sim.step_length",
        ),
        (
            "step_length = 0.04",
            "step_length = 0.0",
            "source.sim.step_length",
        ),
        ("duration = 300.0", "duration = 0.0", "source.sim.duration"),
        (
            "vehs_per_hour = 450.0",
            "vehs_per_hour = 1e9",
            "arm 'west' vehs_per_hour must lie in [0, 100000]",
        ),
        (
            "test = [8, 9]",
            "test = [8, 3000000000]",
            "split.test seed 3000000000 is too large",
        ),
    ];
    for (from, to, needle) in cases {
        let (_t, file) = edited_t_junction(|s| {
            assert!(s.contains(from), "{from}");
            s.replacen(from, to, 1)
        });
        match Scenario::load_validated(&file) {
            Err(ScenarioError::Invalid { path, message }) => {
                assert_eq!(path, file, "{to}");
                assert!(message.contains(needle), "{to}: '{needle}' not in '{message}'");
            }
            other => failures.push(format!("{to}: {other:?}")),
        }
    }
    // Unknown keys anywhere in the file (a typo would otherwise be ignored silently).
    for (from, to, key) in [
        (
            "goal_radius = 1.5",
            "goal_radius = 1.5\ndescripton = \"x\"",
            "descripton",
        ),
        ("name = \"G0\"", "name = \"G0\"\nradiuss = 3.0", "radiuss"),
        ("valid = [7]", "valid = [7]\ntset = [10]", "tset"),
    ] {
        let (_t, file) = edited_t_junction(|s| {
            assert!(s.contains(from), "{from}");
            s.replacen(from, to, 1)
        });
        match Scenario::load(&file) {
            Err(ScenarioError::Parse { path, message }) => {
                assert_eq!(path, file);
                assert!(message.contains(key), "'{key}' not in '{message}'");
            }
            other => failures.push(format!("{key}: {other:?}")),
        }
    }
    assert!(failures.is_empty(), "accepted:\n{}", failures.join("\n"));
}
