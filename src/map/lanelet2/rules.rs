//! Lanelet2's traffic rules for `Germany` / `vehicle` (`lanelet2_traffic_rules`,
//! `GenericTrafficRules` + `GermanVehicle`), re-implemented on plain tag maps: which lanelets a
//! vehicle may use and in which direction, which lines it may cross to change lanes, speed
//! limits, and the [`Marking`] of a border.

use super::osm::Tags;
use crate::map::Marking;

/// Lanelet2's `Attribute::asBool`: `yes`/`true` and `no`/`false`, or an integer (non-zero =
/// true); anything else is not a boolean.
pub(crate) fn as_bool(v: &str) -> Option<bool> {
    match v.trim() {
        "yes" | "true" => Some(true),
        "no" | "false" => Some(false),
        other => other.parse::<i64>().ok().map(|i| i != 0),
    }
}

/// Lanelet2's override lookup (`getOverride`): among the tags whose key starts with `prefix`,
/// the one whose key is a prefix of `wanted` (e.g. `participant:vehicle` for the wanted
/// `participant:vehicle`; Lanelet2 forbids overrides on several hierarchy levels, and when a
/// map has them anyway the longest matching key wins here). Its value as a boolean, or
/// `default` when there is no matching key or the value is not a boolean.
fn override_bool(tags: &Tags, prefix: &str, wanted: &str, default: bool) -> bool {
    tags.iter()
        .filter(|(k, _)| k.len() >= prefix.len() && wanted.starts_with(k.as_str()))
        .max_by_key(|(k, _)| k.len())
        .and_then(|(_, v)| as_bool(v))
        .unwrap_or(default)
}

fn has_override(tags: &Tags, prefix: &str) -> bool {
    tags.keys().any(|k| k.starts_with(prefix))
}

/// `GenericTrafficRules::canPass(type, location)` for a vehicle: the lanelet subtypes a
/// vehicle may use. `None` for subtypes Lanelet2 does not know (which it treats as
/// impassable).
///
/// Passable: no subtype, `road`, `highway`, `play_street`, `exit` (Lanelet2 lists `exit` for
/// pedestrians, bicycles and vehicles). Impassable: `bicycle_lane`, `walkway`, `crosswalk`,
/// `stairs`, `shared_walkway`, `emergency_lane` (only `vehicle:emergency`); `bus_lane` and
/// anything else (e.g. `rail`) are unknown to this table and so impassable for a plain vehicle.
pub(crate) fn subtype_passable(subtype: &str) -> Option<bool> {
    match subtype {
        "" | "road" | "highway" | "play_street" | "exit" => Some(true),
        "bicycle_lane" | "walkway" | "crosswalk" | "stairs" | "shared_walkway" | "emergency_lane" => {
            Some(false)
        }
        _ => None,
    }
}

/// Whether a vehicle may use the lanelet in its own direction (`canPass(lanelet)` for a
/// non-inverted lanelet): a `participant:*` override decides if the lanelet has any
/// (`participant:vehicle=yes` passes; overrides that name only other participants make it
/// impassable, as in Lanelet2), otherwise the subtype table [`subtype_passable`].
pub(crate) fn can_pass(tags: &Tags) -> bool {
    if has_override(tags, "participant") {
        return override_bool(tags, "participant", "participant:vehicle", false);
    }
    let subtype = tags.get("subtype").map(String::as_str).unwrap_or("");
    subtype_passable(subtype).unwrap_or(false)
}

/// Whether a vehicle may drive the lanelet against its own direction (`isDrivingDir` of the
/// inverted lanelet): `one_way` as a boolean decides (`no` = two-way); otherwise a
/// `one_way:vehicle` override; otherwise not (vehicles drive one way by default).
pub(crate) fn inverted_is_driving_dir(tags: &Tags) -> bool {
    if let Some(one_way) = tags.get("one_way").and_then(|v| as_bool(v)) {
        return !one_way;
    }
    if has_override(tags, "one_way") {
        return !override_bool(tags, "one_way", "one_way:vehicle", true);
    }
    false
}

/// Which way a line may be crossed, seen from a lanelet that has it as a bound
/// (`LaneChangeType`): `to_left` = a lanelet whose *left* bound it is may cross it;
/// `to_right` = a lanelet whose *right* bound it is may cross it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct LaneChange {
    pub to_left: bool,
    pub to_right: bool,
}

impl LaneChange {
    const NONE: Self = Self {
        to_left: false,
        to_right: false,
    };
    const BOTH: Self = Self {
        to_left: true,
        to_right: true,
    };
    const LEFT: Self = Self {
        to_left: true,
        to_right: false,
    };
    const RIGHT: Self = Self {
        to_left: false,
        to_right: true,
    };
}

/// `laneChangeType(boundary)` for a vehicle, for a way used in its own direction
/// (`inverted = false`) or against it (`inverted = true`, which swaps left and right).
///
/// 1. Hard-coded tags on the way win: `lane_change=yes|no`; else `lane_change:left` (yes →
///    left, or both when `lane_change:right=yes` too; no → none); else `lane_change:right`.
/// 2. `virtual` lines when `virtual_passable` (the project's default; Lanelet2's vehicle rules
///    themselves only pass virtual lines between lanelets and areas).
/// 3. `line_thin`/`line_thick` with subtype `dashed` → both; `solid_dashed` → to the left
///    (the dashed half is on the right of the line in its direction, so a lanelet lying there,
///    whose left bound the line is, may cross); `dashed_solid` → to the right. Anything else
///    (solid, solid_solid, kerbs, walls, virtual when not passable, ...) → none.
pub(crate) fn lane_change(tags: &Tags, inverted: bool, virtual_passable: bool) -> LaneChange {
    let flag = |k: &str| tags.get(k).map(|v| as_bool(v).unwrap_or(false));
    let hard = if let Some(all) = flag("lane_change") {
        Some(if all { LaneChange::BOTH } else { LaneChange::NONE })
    } else if let Some(left) = flag("lane_change:left") {
        Some(if !left {
            LaneChange::NONE
        } else if flag("lane_change:right") == Some(true) {
            LaneChange::BOTH
        } else {
            LaneChange::LEFT
        })
    } else {
        flag("lane_change:right").map(|right| {
            if right {
                LaneChange::RIGHT
            } else {
                LaneChange::NONE
            }
        })
    };
    let ty = tags.get("type").map(String::as_str).unwrap_or("");
    let change = match hard {
        Some(c) => c,
        None if virtual_passable && ty == "virtual" => LaneChange::BOTH,
        None => {
            let sub = tags.get("subtype").map(String::as_str).unwrap_or("");
            match (ty, sub) {
                ("line_thin" | "line_thick", "dashed") => LaneChange::BOTH,
                ("line_thin" | "line_thick", "solid_dashed") => LaneChange::LEFT,
                ("line_thin" | "line_thick", "dashed_solid") => LaneChange::RIGHT,
                _ => LaneChange::NONE,
            }
        }
    };
    if inverted {
        LaneChange {
            to_left: change.to_right,
            to_right: change.to_left,
        }
    } else {
        change
    }
}

/// The marking a way presents to a lanelet that has it as its left (`left = true`) or right
/// bound, used in its own direction or `inverted`:
/// `virtual` → [`Marking::Virtual`]; `line_thin`/`line_thick` `dashed` → Dashed, `solid` /
/// `solid_solid` → Solid, `solid_dashed` / `dashed_solid` → Dashed on the dashed side and Solid
/// on the other (as [`lane_change`] sees them); `curbstone`, `road_border`, `fence`, `wall`,
/// `guard_rail`, `jersey_barrier`, `keepout` → Kerb; anything else (stop lines, zebra and
/// pedestrian markings, unknown types, lines without a subtype) → Unknown.
pub(crate) fn marking(tags: &Tags, left: bool, inverted: bool) -> Marking {
    let ty = tags.get("type").map(String::as_str).unwrap_or("");
    let sub = tags.get("subtype").map(String::as_str).unwrap_or("");
    match ty {
        "virtual" => Marking::Virtual,
        "line_thin" | "line_thick" => match sub {
            "dashed" => Marking::Dashed,
            "solid" | "solid_solid" => Marking::Solid,
            "solid_dashed" | "dashed_solid" => {
                let mut plain = tags.clone();
                plain.retain(|k, _| k == "type" || k == "subtype");
                let c = lane_change(&plain, inverted, false);
                if (left && c.to_left) || (!left && c.to_right) {
                    Marking::Dashed
                } else {
                    Marking::Solid
                }
            }
            _ => Marking::Unknown,
        },
        "curbstone" | "road_border" | "fence" | "wall" | "guard_rail" | "jersey_barrier" | "keepout" => {
            Marking::Kerb
        }
        _ => Marking::Unknown,
    }
}

/// Lanelet2's `Attribute::asVelocity`: a number with an optional unit `km/h` (the default),
/// `kmh`, `mph`, `m/s` or `mps`; metres per second.
pub(crate) fn parse_velocity(v: &str) -> Option<f64> {
    let v = v.trim();
    let split = v
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == '+'))
        .unwrap_or(v.len());
    let (num, unit) = v.split_at(split);
    let x: f64 = num.trim().parse().ok()?;
    let factor = match unit.trim() {
        "" | "km/h" | "kmh" => 1.0 / 3.6,
        "mph" => 0.447_04,
        "m/s" | "mps" => 1.0,
        _ => return None,
    };
    (x.is_finite() && x >= 0.0).then_some(x * factor)
}

/// `GermanVehicle`'s `trafficSignToVelocity`: the speed of a German speed-limit sign subtype
/// (`de274` = 30 km/h, `de274-NN` = NN km/h, `de310` (town entry) = 50 km/h), else the subtype
/// read as a velocity; m/s.
pub(crate) fn sign_velocity(sign: &str) -> Option<f64> {
    match sign {
        "de274" => Some(30.0 / 3.6),
        "de310" => Some(50.0 / 3.6),
        s => match s.strip_prefix("de274-") {
            Some(n) => n.parse::<f64>().ok().map(|k| k / 3.6),
            None => parse_velocity(s),
        },
    }
}

/// The speed limit of a lanelet for a vehicle, m/s, after a speed-limit regulatory element
/// (handled by the caller): a `speed_limit` (or `speed_limit:vehicle`) tag, otherwise the
/// German defaults by (location, subtype) with Lanelet2's defaults `urban` and `road` for
/// missing tags: urban road or exit 50 km/h, non-urban road 100 km/h, highway 130 km/h
/// (advisory), play street 7 km/h; `None` for other combinations (e.g. `location=city`).
pub(crate) fn default_speed_limit(tags: &Tags) -> Option<f64> {
    if let Some(v) = tags
        .get("speed_limit:vehicle")
        .or_else(|| tags.get("speed_limit"))
        .and_then(|v| parse_velocity(v))
    {
        return Some(v);
    }
    let location = tags.get("location").map(String::as_str).unwrap_or("urban");
    let subtype = tags.get("subtype").map(String::as_str).unwrap_or("road");
    let kmh = match (location, subtype) {
        ("urban", "road") | ("urban", "exit") => 50.0,
        ("nonurban", "road") => 100.0,
        ("urban" | "nonurban", "highway") => 130.0,
        ("urban" | "nonurban", "play_street") => 7.0,
        _ => return None,
    };
    Some(kmh / 3.6)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tags(kv: &[(&str, &str)]) -> Tags {
        kv.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect()
    }

    #[test]
    fn passability_follows_lanelet2() {
        assert!(can_pass(&tags(&[("subtype", "road")])));
        assert!(can_pass(&tags(&[("subtype", "exit")])));
        assert!(can_pass(&tags(&[])));
        assert!(!can_pass(&tags(&[("subtype", "walkway")])));
        assert!(!can_pass(&tags(&[("subtype", "bus_lane")])));
        assert!(!can_pass(&tags(&[("subtype", "no_such_thing")])));
        assert!(!can_pass(&tags(&[
            ("subtype", "road"),
            ("participant:bicycle", "yes")
        ])));
        assert!(can_pass(&tags(&[
            ("subtype", "bus_lane"),
            ("participant:vehicle", "yes")
        ])));
    }

    #[test]
    fn one_way_default_and_tag() {
        assert!(!inverted_is_driving_dir(&tags(&[])));
        assert!(inverted_is_driving_dir(&tags(&[("one_way", "no")])));
        assert!(inverted_is_driving_dir(&tags(&[("one_way", "false")])));
        assert!(!inverted_is_driving_dir(&tags(&[("one_way", "yes")])));
        assert!(inverted_is_driving_dir(&tags(&[("one_way:vehicle", "no")])));
    }

    #[test]
    fn lane_change_types_and_inversion() {
        let dashed = tags(&[("type", "line_thin"), ("subtype", "dashed")]);
        assert_eq!(lane_change(&dashed, false, false), LaneChange::BOTH);
        let solid = tags(&[("type", "line_thin"), ("subtype", "solid")]);
        assert_eq!(lane_change(&solid, false, true), LaneChange::NONE);
        let sd = tags(&[("type", "line_thick"), ("subtype", "solid_dashed")]);
        assert_eq!(lane_change(&sd, false, false), LaneChange::LEFT);
        assert_eq!(lane_change(&sd, true, false), LaneChange::RIGHT);
        let virt = tags(&[("type", "virtual")]);
        assert_eq!(lane_change(&virt, false, true), LaneChange::BOTH);
        assert_eq!(lane_change(&virt, false, false), LaneChange::NONE);
        let forced = tags(&[
            ("type", "line_thin"),
            ("subtype", "solid"),
            ("lane_change", "yes"),
        ]);
        assert_eq!(lane_change(&forced, false, false), LaneChange::BOTH);
        assert_eq!(marking(&sd, true, false), Marking::Dashed);
        assert_eq!(marking(&sd, false, false), Marking::Solid);
        assert_eq!(marking(&sd, true, true), Marking::Solid);
    }

    #[test]
    fn velocities() {
        assert!((parse_velocity("50").unwrap() - 13.888_888_9).abs() < 1e-6);
        assert!((parse_velocity("30 mph").unwrap() - 13.4112).abs() < 1e-9);
        assert_eq!(parse_velocity("10m/s"), Some(10.0));
        assert_eq!(parse_velocity("fast"), None);
        assert!((sign_velocity("de274-70").unwrap() - 70.0 / 3.6).abs() < 1e-12);
        assert_eq!(
            default_speed_limit(&tags(&[("location", "city")])),
            None,
            "unknown location"
        );
    }

    /// Lanelet2's `asBool`: yes/true and no/false, integers as non-zero = true, surrounding
    /// blanks ignored, anything else not a boolean.
    #[test]
    fn booleans_follow_lanelet2s_as_bool() {
        for (v, b) in [
            ("yes", Some(true)),
            ("true", Some(true)),
            (" no ", Some(false)),
            ("false", Some(false)),
            ("1", Some(true)),
            ("-2", Some(true)),
            ("0", Some(false)),
            ("maybe", None),
            ("", None),
        ] {
            assert_eq!(as_bool(v), b, "{v:?}");
        }
    }

    /// The subtype table itself: known passable, known impassable, and unknown (`None`)
    /// subtypes are three different answers.
    #[test]
    fn the_subtype_table_tells_impassable_from_unknown() {
        for s in ["", "road", "highway", "play_street", "exit"] {
            assert_eq!(subtype_passable(s), Some(true), "{s}");
        }
        for s in [
            "bicycle_lane",
            "walkway",
            "crosswalk",
            "stairs",
            "shared_walkway",
            "emergency_lane",
        ] {
            assert_eq!(subtype_passable(s), Some(false), "{s}");
        }
        for s in ["bus_lane", "rail", "Road"] {
            assert_eq!(subtype_passable(s), None, "{s}");
        }
    }

    /// Hard-coded `lane_change:left` / `lane_change:right` on a solid line: left=yes alone →
    /// to the left only; with right=yes too → both; left=no → none, whatever right says;
    /// right alone → right or none. Inverting the way swaps the sides.
    #[test]
    fn hard_coded_lane_change_tags() {
        let solid = |extra: &[(&str, &str)]| {
            let mut t = tags(&[("type", "line_thin"), ("subtype", "solid")]);
            t.extend(tags(extra));
            t
        };
        let lc = |t: &Tags, inv: bool| lane_change(t, inv, false);
        for (extra, inverted, want) in [
            (&[("lane_change:left", "yes")][..], false, LaneChange::LEFT),
            (&[("lane_change:left", "yes")][..], true, LaneChange::RIGHT),
            (
                &[("lane_change:left", "yes"), ("lane_change:right", "yes")][..],
                false,
                LaneChange::BOTH,
            ),
            (
                &[("lane_change:left", "no"), ("lane_change:right", "yes")][..],
                false,
                LaneChange::NONE,
            ),
            (&[("lane_change:right", "yes")][..], false, LaneChange::RIGHT),
            (&[("lane_change:right", "no")][..], false, LaneChange::NONE),
        ] {
            assert_eq!(lc(&solid(extra), inverted), want, "{extra:?} inverted {inverted}");
        }
        let dashed = tags(&[
            ("type", "line_thin"),
            ("subtype", "dashed"),
            ("lane_change", "no"),
        ]);
        assert_eq!(lc(&dashed, false), LaneChange::NONE);
    }

    /// `dashed_solid` is crossable by the lanelet on its left side only, i.e. the lanelet
    /// whose right bound it is (the mirror of `solid_dashed`), also on `line_thick`; the
    /// marking follows; an unknown line subtype is not crossable.
    #[test]
    fn dashed_solid_is_crossable_to_the_right() {
        let ds = tags(&[("type", "line_thin"), ("subtype", "dashed_solid")]);
        assert_eq!(lane_change(&ds, false, true), LaneChange::RIGHT);
        assert_eq!(lane_change(&ds, true, true), LaneChange::LEFT);
        assert_eq!(marking(&ds, false, false), Marking::Dashed);
        assert_eq!(marking(&ds, true, false), Marking::Solid);
        assert_eq!(marking(&ds, false, true), Marking::Solid);
        assert_eq!(marking(&ds, true, true), Marking::Dashed);
        let thick = tags(&[("type", "line_thick"), ("subtype", "dashed")]);
        assert_eq!(lane_change(&thick, false, false), LaneChange::BOTH);
        let odd = tags(&[("type", "line_thin"), ("subtype", "zigzag")]);
        assert_eq!(lane_change(&odd, false, true), LaneChange::NONE);
        // A hard-coded tag does not change what the paint looks like.
        let mut sd_no = tags(&[("type", "line_thin"), ("subtype", "solid_dashed")]);
        sd_no.insert("lane_change".into(), "no".into());
        assert_eq!(marking(&sd_no, true, false), Marking::Dashed);
    }

    /// Velocities: km/h by default and with `km/h`/`kmh`, `mph` (0.44704 m/s), `m/s`/`mps`;
    /// decimals and a leading sign are part of the number; negative values and unknown units
    /// are not velocities.
    #[test]
    fn velocity_units_signs_and_decimals() {
        let close = |v: Option<f64>, x: f64| v.is_some_and(|v| (v - x).abs() < 1e-9);
        assert!(close(parse_velocity("36 km/h"), 10.0));
        assert!(close(parse_velocity("36kmh"), 10.0));
        assert!(close(parse_velocity("+36"), 10.0));
        assert!(close(parse_velocity("12.5 m/s"), 12.5));
        assert!(close(parse_velocity("2mps"), 2.0));
        assert!(close(parse_velocity("10 mph"), 4.4704));
        assert!(close(parse_velocity("0"), 0.0));
        assert_eq!(parse_velocity("-36"), None);
        assert_eq!(parse_velocity("-0.5 m/s"), None);
        assert_eq!(parse_velocity("36 knots"), None);
        assert_eq!(parse_velocity(""), None);
    }

    /// German sign subtypes: de274 is 30 km/h, de310 (town entry) 50 km/h, de274-NN is NN
    /// km/h; other subtypes are read as velocities.
    #[test]
    fn german_speed_signs() {
        let close = |v: Option<f64>, kmh: f64| v.is_some_and(|v| (v - kmh / 3.6).abs() < 1e-9);
        assert!(close(sign_velocity("de274"), 30.0));
        assert!(close(sign_velocity("de310"), 50.0));
        assert!(close(sign_velocity("de274-120"), 120.0));
        assert!(close(sign_velocity("60"), 60.0));
        assert_eq!(sign_velocity("de274-fast"), None);
        assert_eq!(sign_velocity("de999"), None);
    }

    /// Default speed limits: a `speed_limit:vehicle` tag before `speed_limit`, then by
    /// location and subtype with the defaults urban and road: urban road / exit 50 km/h,
    /// non-urban road 100, highway 130, play street 7; a tag that is no velocity falls back
    /// to the defaults.
    #[test]
    fn default_speed_limits_follow_the_german_rules() {
        let kmh = |kv: &[(&str, &str)]| default_speed_limit(&tags(kv)).map(|v| v * 3.6);
        let close = |v: Option<f64>, x: f64| v.is_some_and(|v| (v - x).abs() < 1e-9);
        assert!(close(kmh(&[]), 50.0));
        assert!(close(kmh(&[("subtype", "exit")]), 50.0));
        assert!(close(kmh(&[("location", "urban"), ("subtype", "road")]), 50.0));
        assert!(close(kmh(&[("location", "nonurban")]), 100.0));
        assert!(close(kmh(&[("subtype", "highway")]), 130.0));
        assert!(close(
            kmh(&[("location", "nonurban"), ("subtype", "highway")]),
            130.0
        ));
        assert!(close(kmh(&[("subtype", "play_street")]), 7.0));
        assert!(close(
            kmh(&[("location", "nonurban"), ("subtype", "play_street")]),
            7.0
        ));
        assert_eq!(kmh(&[("location", "nonurban"), ("subtype", "exit")]), None);
        assert_eq!(kmh(&[("subtype", "walkway")]), None);
        assert!(close(kmh(&[("speed_limit", "30")]), 30.0));
        assert!(close(
            kmh(&[("speed_limit", "30"), ("speed_limit:vehicle", "20")]),
            20.0
        ));
        assert!(close(
            kmh(&[("speed_limit", "fast"), ("location", "nonurban")]),
            100.0
        ));
    }
}
