//! WGS84 Universal Transverse Mercator, and Lanelet2's `UtmProjector` on top of it.
//!
//! # The projection
//!
//! The transverse Mercator itself comes from the [`proj4rs`] crate (`+proj=utm +zone=Z
//! [+south] +ellps=WGS84`), a pure-Rust port of PROJ whose UTM is the extended transverse
//! Mercator of Poder and Engsager, the algorithm PROJ (and so pyproj) uses. Nothing of the
//! projection is written here: this module only picks the zone, checks the domain and keeps
//! Lanelet2's semantics. The test `tests/map_lanelet2.rs` checks both directions against pyproj
//! (`EPSG:326zz` / `EPSG:327zz`) on committed reference values to well below 1 mm.
//!
//! # Lanelet2 semantics
//!
//! [`UtmProjector`] mirrors `lanelet::projection::UtmProjector(Origin(lat0, lon0))` with its
//! default `useOffset = true`: the zone and hemisphere are those of the origin
//! ([`standard_zone`]: 6° zones with the Norway and Svalbard exceptions), every point is
//! projected *in that zone* even if it lies in a neighbouring one, and the result is
//! `UTM(point) − UTM(origin)`, east and north in metres.

use std::sync::OnceLock;

/// An error from the projection: a coordinate outside the domain UTM is defined on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UtmError {
    /// Latitude not within [−80°, 84°] (UTM's domain), longitude not within [−180°, 180°]
    /// (checked by [`forward`]), or a coordinate that is not finite.
    #[error(
        "latitude {lat} / longitude {lon} is outside the UTM domain (lat in [-80, 84], lon in \
         [-180, 180], finite)"
    )]
    OutOfDomain {
        /// Latitude, degrees.
        lat: f64,
        /// Longitude, degrees.
        lon: f64,
    },
    /// A zone number outside 1..=60.
    #[error("UTM zone {0} does not exist (1..=60)")]
    BadZone(u8),
    /// Easting/northing not finite.
    #[error("easting {x} / northing {y} is not a finite UTM coordinate")]
    NotFinite {
        /// Easting, metres.
        x: f64,
        /// Northing, metres.
        y: f64,
    },
    /// The projection library refused a point (or the zone's definition).
    #[error("UTM zone {zone}{}: {message}", if *north { "N" } else { "S" })]
    Projection {
        /// The zone.
        zone: u8,
        /// Northern hemisphere.
        north: bool,
        /// The library's message.
        message: String,
    },
}

/// One zone and hemisphere: the UTM projection and the geographic frame it maps from.
struct Zone {
    utm: proj4rs::Proj,
    geo: proj4rs::Proj,
}

/// The zones built so far, indexed by `2 · (zone − 1) + south`; each is built once.
static ZONES: [OnceLock<Result<Zone, String>>; 120] = [const { OnceLock::new() }; 120];

fn zone(zone: u8, north: bool) -> Result<&'static Zone, UtmError> {
    if !(1..=60).contains(&zone) {
        return Err(UtmError::BadZone(zone));
    }
    let slot = &ZONES[2 * usize::from(zone - 1) + usize::from(!north)];
    let built = slot.get_or_init(|| {
        let south = if north { "" } else { " +south" };
        let utm =
            proj4rs::Proj::from_proj_string(&format!("+proj=utm +zone={zone}{south} +ellps=WGS84 +units=m"))
                .map_err(|e| e.to_string())?;
        let geo = proj4rs::Proj::from_proj_string("+proj=longlat +ellps=WGS84").map_err(|e| e.to_string())?;
        Ok(Zone { utm, geo })
    });
    built.as_ref().map_err(|message| UtmError::Projection {
        zone,
        north,
        message: message.clone(),
    })
}

/// The standard UTM zone of a point (6° zones, with the Norway exception 32V and the Svalbard
/// zones 31X/33X/35X/37X), as GeographicLib's `UTMUPS::StandardZone` gives it for UTM
/// latitudes (Lanelet2's `UtmProjector` takes its zone from there).
pub fn standard_zone(lat: f64, lon: f64) -> Result<u8, UtmError> {
    // NaN and the infinities are in neither range.
    if !(-80.0..=84.0).contains(&lat) || !(-180.0..=180.0).contains(&lon) {
        return Err(UtmError::OutOfDomain { lat, lon });
    }
    // Longitude reduced to [-180, 180).
    let lon = (lon + 180.0).rem_euclid(360.0) - 180.0;
    let mut zone = ((lon + 180.0) / 6.0).floor() as i32 + 1;
    zone = zone.clamp(1, 60);
    let band = ((lat + 80.0) / 8.0).floor() as i32 - 10; // 0 = band N (0°..8°N)
    let band = band.min(9); // band X covers 72..84
    if band == 7 && zone == 31 && lon >= 3.0 {
        zone = 32; // Norway, band V
    } else if band == 9 && (32..=36).contains(&zone) && (0.0..42.0).contains(&lon) {
        // Svalbard, band X: 31X 0..9, 33X 9..21, 35X 21..33, 37X 33..42.
        zone = if lon < 9.0 {
            31
        } else if lon < 21.0 {
            33
        } else if lon < 33.0 {
            35
        } else {
            37
        };
    }
    Ok(zone as u8)
}

/// Forward UTM projection of (lat, lon) in degrees in the given `zone` and hemisphere
/// (`north` selects the false northing), returning (easting, northing) in metres. The point may
/// lie outside the zone: Lanelet2 projects a whole map in its origin's zone.
pub fn forward(lat: f64, lon: f64, zone_number: u8, north: bool) -> Result<(f64, f64), UtmError> {
    let z = zone(zone_number, north)?;
    // NaN and the infinities are in neither range.
    if !(-80.0..=84.0).contains(&lat) || !(-180.0..=180.0).contains(&lon) {
        return Err(UtmError::OutOfDomain { lat, lon });
    }
    let mut p = (lon.to_radians(), lat.to_radians(), 0.0);
    proj4rs::transform::transform(&z.geo, &z.utm, &mut p).map_err(|e| UtmError::Projection {
        zone: zone_number,
        north,
        message: format!("latitude {lat} / longitude {lon}: {e}"),
    })?;
    Ok((p.0, p.1))
}

/// Inverse UTM projection: (easting, northing) in metres in `zone`/hemisphere → (lat, lon) in
/// degrees, longitude in [−180°, 180°).
pub fn inverse(x: f64, y: f64, zone_number: u8, north: bool) -> Result<(f64, f64), UtmError> {
    let z = zone(zone_number, north)?;
    if !x.is_finite() || !y.is_finite() {
        return Err(UtmError::NotFinite { x, y });
    }
    let mut p = (x, y, 0.0);
    proj4rs::transform::transform(&z.utm, &z.geo, &mut p).map_err(|e| UtmError::Projection {
        zone: zone_number,
        north,
        message: format!("easting {x} / northing {y}: {e}"),
    })?;
    let (lon, lat) = (p.0.to_degrees(), p.1.to_degrees());
    if !lat.is_finite() || !lon.is_finite() {
        return Err(UtmError::NotFinite { x, y });
    }
    Ok((lat, (lon + 180.0).rem_euclid(360.0) - 180.0))
}

/// Lanelet2's `UtmProjector` with an origin: local (x, y) = UTM(point) − UTM(origin), both in
/// the origin's standard zone and hemisphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UtmProjector {
    /// The origin (lat, lon), degrees.
    pub origin: [f64; 2],
    /// The origin's UTM zone, used for every point.
    pub zone: u8,
    /// Whether the origin is in the northern hemisphere (lat ≥ 0).
    pub north: bool,
    /// UTM (easting, northing) of the origin, metres.
    pub offset: [f64; 2],
}

impl UtmProjector {
    /// A projector for `origin` = (lat, lon) in degrees.
    pub fn new(origin: [f64; 2]) -> Result<Self, UtmError> {
        let [lat, lon] = origin;
        let zone = standard_zone(lat, lon)?;
        let north = lat >= 0.0;
        let (x, y) = forward(lat, lon, zone, north)?;
        Ok(Self {
            origin,
            zone,
            north,
            offset: [x, y],
        })
    }

    /// Projects (lat, lon) in degrees to local metres (east, north) relative to the origin.
    pub fn forward(&self, lat: f64, lon: f64) -> Result<[f64; 2], UtmError> {
        let (x, y) = forward(lat, lon, self.zone, self.north)?;
        Ok([x - self.offset[0], y - self.offset[1]])
    }

    /// Inverse of [`UtmProjector::forward`]: local metres → (lat, lon) in degrees.
    pub fn reverse(&self, x: f64, y: f64) -> Result<[f64; 2], UtmError> {
        let (lat, lon) = inverse(x + self.offset[0], y + self.offset[1], self.zone, self.north)?;
        Ok([lat, lon])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn central_meridian_point_has_false_easting() {
        let (x, y) = forward(0.0, 9.0, 32, true).unwrap();
        assert!((x - 500_000.0).abs() < 1e-9);
        assert!(y.abs() < 1e-9);
    }

    #[test]
    fn every_zone_and_hemisphere_has_its_own_projection() {
        // In one process, so the cache is shared: each (zone, hemisphere) puts its central
        // meridian at the false easting and the equator at its false northing.
        for zone in 1..=60u8 {
            let meridian = -183.0 + 6.0 * f64::from(zone);
            for north in [false, true] {
                let (x, y) = forward(0.0, meridian, zone, north).unwrap();
                let false_northing = if north { 0.0 } else { 10_000_000.0 };
                assert!(
                    (x - 500_000.0).abs() < 1e-6 && (y - false_northing).abs() < 1e-6,
                    "zone {zone} north {north}: ({x}, {y})"
                );
            }
        }
    }

    #[test]
    fn round_trip_is_tight() {
        for &(lat, lon) in &[(50.78, 6.07), (-33.9, 151.2), (70.0, 20.0), (0.5, 2.0)] {
            let z = standard_zone(lat, lon).unwrap();
            let (x, y) = forward(lat, lon, z, lat >= 0.0).unwrap();
            let (la, lo) = inverse(x, y, z, lat >= 0.0).unwrap();
            assert!(
                (la - lat).abs() < 1e-10 && (lo - lon).abs() < 1e-10,
                "{lat} {lon}"
            );
        }
    }

    #[test]
    fn zones_and_exceptions() {
        assert_eq!(standard_zone(50.78, 6.07).unwrap(), 32);
        assert_eq!(standard_zone(60.0, 5.0).unwrap(), 32); // Norway
        assert_eq!(standard_zone(60.0, 2.0).unwrap(), 31);
        assert_eq!(standard_zone(78.0, 15.0).unwrap(), 33); // Svalbard
                                                            // Svalbard's zone edges at 9°, 21°, 33° and 42° east, each on its eastern side.
        for (lon, zone) in [
            (0.0, 31),
            (8.999, 31),
            (9.0, 33),
            (20.999, 33),
            (21.0, 35),
            (32.999, 35),
            (33.0, 37),
            (41.999, 37),
            (42.0, 38),
        ] {
            assert_eq!(standard_zone(78.0, lon).unwrap(), zone, "78°N {lon}°E");
        }
        // Band X starts at 72°N, band V (Norway) covers 56..64°N from 3°E.
        assert_eq!(standard_zone(71.999, 15.0).unwrap(), 33);
        assert_eq!(standard_zone(72.0, 10.0).unwrap(), 33);
        assert_eq!(standard_zone(71.999, 10.0).unwrap(), 32);
        assert_eq!(standard_zone(56.0, 3.0).unwrap(), 32);
        assert_eq!(standard_zone(56.0, 2.999).unwrap(), 31);
        assert_eq!(standard_zone(55.999, 3.0).unwrap(), 31);
        assert_eq!(standard_zone(63.999, 3.0).unwrap(), 32);
        assert_eq!(standard_zone(64.0, 3.0).unwrap(), 31);
        assert_eq!(standard_zone(0.0, -180.0).unwrap(), 1);
        assert_eq!(standard_zone(0.0, 179.9).unwrap(), 60);
        // 180° is −180°, as GeographicLib reduces it: zone 1, not 61 or 60.
        assert_eq!(standard_zone(0.0, 180.0).unwrap(), 1);
        assert!(standard_zone(85.0, 0.0).is_err());
        assert!(standard_zone(f64::NAN, 0.0).is_err());
        assert!(standard_zone(0.0, f64::INFINITY).is_err());
        assert!(standard_zone(-80.0, 180.0).is_ok() && standard_zone(-80.1, 0.0).is_err());
        for (lat, lon) in [
            (f64::NAN, 9.0),
            (50.0, f64::NAN),
            (f64::INFINITY, 9.0),
            (50.0, 180.5),
        ] {
            assert!(
                matches!(forward(lat, lon, 32, true), Err(UtmError::OutOfDomain { .. })),
                "{lat} {lon}"
            );
        }
        assert!(forward(10.0, 10.0, 0, true).is_err());
    }

    #[test]
    fn points_the_projection_cannot_take_are_errors_naming_zone_and_point() {
        // 90° of longitude from zone 32's central meridian (9°E): on the projection's edge.
        let e = forward(0.0, 99.0, 32, true).unwrap_err();
        let text = e.to_string();
        assert!(
            matches!(
                e,
                UtmError::Projection {
                    zone: 32,
                    north: true,
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(
            text.starts_with("UTM zone 32N: latitude 0 / longitude 99: "),
            "{text}"
        );
        let e = inverse(1e9, 1e9, 33, false).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("UTM zone 33S: easting 1000000000 / northing 1000000000: "),
            "{e}"
        );
        assert!(matches!(
            inverse(f64::NAN, 0.0, 32, true),
            Err(UtmError::NotFinite { .. })
        ));
        assert_eq!(inverse(0.0, 0.0, 61, true), Err(UtmError::BadZone(61)));
    }

    #[test]
    fn hemispheres_differ_by_the_false_northing_only() {
        let (xn, yn) = forward(-1.0, 9.5, 32, true).unwrap();
        let (xs, ys) = forward(-1.0, 9.5, 32, false).unwrap();
        assert!((xn - xs).abs() < 1e-9, "{xn} {xs}");
        assert!((ys - yn - 10_000_000.0).abs() < 1e-6, "{yn} {ys}");
        // Longitudes come back in [-180, 180).
        let (x, y) = forward(10.0, 179.5, 60, true).unwrap();
        let (_, lon) = inverse(x + 200_000.0, y, 60, true).unwrap();
        assert!((-179.0..-178.5).contains(&lon), "{lon}");
    }
}
