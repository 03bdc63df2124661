//! WGS84 Universal Transverse Mercator, and Lanelet2's `UtmProjector` on top of it.
//!
//! # The projection
//!
//! Transverse Mercator on the WGS84 ellipsoid (a = 6 378 137 m, 1/f = 298.257 223 563) with the
//! UTM parameters (scale k0 = 0.9996 on the central meridian −183° + 6°·zone, false easting
//! 500 000 m, false northing 0 m in the north and 10 000 000 m in the south), evaluated with
//! Krüger's series in the third flattening n = f / (2 − f), carried to order n⁶ as given by
//! C. F. F. Karney, "Transverse Mercator with an accuracy of a few nanometers", J. Geodesy 85
//! (2011), eqs. (7)–(11) and (35)–(36). This is the series GeographicLib's `TransverseMercator`
//! (used by Lanelet2's `UtmProjector`) evaluates, accurate to about 5 nm within 3 900 km of the
//! central meridian. Forward:
//!
//! 1. conformal latitude: τ = tan φ, σ = sinh(e · atanh(e τ / √(1+τ²))),
//!    τ' = τ √(1+σ²) − σ √(1+τ²);
//! 2. Gauss–Schreiber: ξ' = atan2(τ', cos λ), η' = asinh(sin λ / √(τ'² + cos² λ));
//! 3. Krüger: ξ = ξ' + Σⱼ αⱼ sin 2jξ' cosh 2jη', η = η' + Σⱼ αⱼ cos 2jξ' sinh 2jη';
//! 4. x = k0 A η + 500 000, y = k0 A ξ (+ 10 000 000 south), with the rectifying radius
//!    A = a / (1+n) · (1 + n²/4 + n⁴/64 + n⁶/256).
//!
//! The inverse runs the βⱼ series backwards and solves step 1 for τ by Newton's method
//! (Karney eqs. (19)–(21)). The test `tests/map_lanelet2.rs` checks both directions against
//! pyproj (`EPSG:326zz` / `EPSG:327zz`) on committed reference values to well below 1 mm.
//!
//! # Lanelet2 semantics
//!
//! [`UtmProjector`] mirrors `lanelet::projection::UtmProjector(Origin(lat0, lon0))` with its
//! default `useOffset = true`: the zone and hemisphere are those of the origin
//! ([`standard_zone`]: 6° zones with the Norway and Svalbard exceptions), every point is
//! projected *in that zone* even if it lies in a neighbouring one, and the result is
//! `UTM(point) − UTM(origin)`, east and north in metres.

/// WGS84 semi-major axis, metres.
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// UTM central scale factor.
pub const UTM_K0: f64 = 0.9996;
/// UTM false easting, metres.
pub const UTM_FALSE_EASTING: f64 = 500_000.0;
/// UTM false northing in the southern hemisphere, metres.
pub const UTM_FALSE_NORTHING_SOUTH: f64 = 10_000_000.0;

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
}

/// Series constants for WGS84, computed once.
struct Series {
    /// k0 · A.
    k0a: f64,
    /// First eccentricity e.
    e: f64,
    /// e² .
    e2: f64,
    /// Forward coefficients α₁..α₆.
    alpha: [f64; 6],
    /// Inverse coefficients β₁..β₆.
    beta: [f64; 6],
}

fn series() -> &'static Series {
    static S: std::sync::OnceLock<Series> = std::sync::OnceLock::new();
    S.get_or_init(|| {
        let f = WGS84_F;
        let n = f / (2.0 - f);
        let n2 = n * n;
        let n3 = n2 * n;
        let n4 = n3 * n;
        let n5 = n4 * n;
        let n6 = n5 * n;
        let a_rect = WGS84_A / (1.0 + n) * (1.0 + n2 / 4.0 + n4 / 64.0 + n6 / 256.0);
        // Karney (2011), eq. (35).
        let alpha = [
            n / 2.0 - 2.0 * n2 / 3.0 + 5.0 * n3 / 16.0 + 41.0 * n4 / 180.0 - 127.0 * n5 / 288.0
                + 7891.0 * n6 / 37800.0,
            13.0 * n2 / 48.0 - 3.0 * n3 / 5.0 + 557.0 * n4 / 1440.0 + 281.0 * n5 / 630.0
                - 1_983_433.0 * n6 / 1_935_360.0,
            61.0 * n3 / 240.0 - 103.0 * n4 / 140.0 + 15061.0 * n5 / 26880.0 + 167_603.0 * n6 / 181_440.0,
            49561.0 * n4 / 161_280.0 - 179.0 * n5 / 168.0 + 6_601_661.0 * n6 / 7_257_600.0,
            34729.0 * n5 / 80640.0 - 3_418_889.0 * n6 / 1_995_840.0,
            212_378_941.0 * n6 / 319_334_400.0,
        ];
        // Karney (2011), eq. (36).
        let beta = [
            n / 2.0 - 2.0 * n2 / 3.0 + 37.0 * n3 / 96.0 - n4 / 360.0 - 81.0 * n5 / 512.0
                + 96199.0 * n6 / 604_800.0,
            n2 / 48.0 + n3 / 15.0 - 437.0 * n4 / 1440.0 + 46.0 * n5 / 105.0 - 1_118_711.0 * n6 / 3_870_720.0,
            17.0 * n3 / 480.0 - 37.0 * n4 / 840.0 - 209.0 * n5 / 4480.0 + 5569.0 * n6 / 90720.0,
            4397.0 * n4 / 161_280.0 - 11.0 * n5 / 504.0 - 830_251.0 * n6 / 7_257_600.0,
            4583.0 * n5 / 161_280.0 - 108_847.0 * n6 / 3_991_680.0,
            20_648_693.0 * n6 / 638_668_800.0,
        ];
        let e2 = f * (2.0 - f);
        Series {
            k0a: UTM_K0 * a_rect,
            e: e2.sqrt(),
            e2,
            alpha,
            beta,
        }
    })
}

/// Central meridian of a UTM zone, degrees.
pub fn central_meridian(zone: u8) -> f64 {
    -183.0 + 6.0 * f64::from(zone)
}

/// The standard UTM zone of a point (6° zones, with the Norway exception 32V and the Svalbard
/// zones 31X/33X/35X/37X), as GeographicLib's `UTMUPS::StandardZone` gives it for UTM
/// latitudes.
pub fn standard_zone(lat: f64, lon: f64) -> Result<u8, UtmError> {
    if !lat.is_finite()
        || !lon.is_finite()
        || !(-80.0..=84.0).contains(&lat)
        || !(-180.0..=180.0).contains(&lon)
    {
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
/// lie outside the zone (Lanelet2 projects a whole map in its origin's zone); accuracy stays
/// at the nanometre level within about 35° of longitude from the central meridian.
pub fn forward(lat: f64, lon: f64, zone: u8, north: bool) -> Result<(f64, f64), UtmError> {
    if !(1..=60).contains(&zone) {
        return Err(UtmError::BadZone(zone));
    }
    if !lat.is_finite()
        || !lon.is_finite()
        || !(-80.0..=84.0).contains(&lat)
        || !(-180.0..=180.0).contains(&lon)
    {
        return Err(UtmError::OutOfDomain { lat, lon });
    }
    let s = series();
    let mut dlon = (lon - central_meridian(zone)).rem_euclid(360.0);
    if dlon > 180.0 {
        dlon -= 360.0;
    }
    let phi = lat.to_radians();
    let lam = dlon.to_radians();
    let tau = phi.tan();
    let sigma = (s.e * (s.e * tau / tau.hypot(1.0)).atanh()).sinh();
    let taup = tau * sigma.hypot(1.0) - sigma * tau.hypot(1.0);
    let (sl, cl) = lam.sin_cos();
    let xip = taup.atan2(cl);
    let etap = (sl / taup.hypot(cl)).asinh();
    let mut xi = xip;
    let mut eta = etap;
    for (j, a) in s.alpha.iter().enumerate() {
        let k = 2.0 * (j as f64 + 1.0);
        xi += a * (k * xip).sin() * (k * etap).cosh();
        eta += a * (k * xip).cos() * (k * etap).sinh();
    }
    let x = s.k0a * eta + UTM_FALSE_EASTING;
    let y = s.k0a * xi + if north { 0.0 } else { UTM_FALSE_NORTHING_SOUTH };
    Ok((x, y))
}

/// Inverse UTM projection: (easting, northing) in metres in `zone`/hemisphere → (lat, lon) in
/// degrees, longitude in [−180°, 180°).
pub fn inverse(x: f64, y: f64, zone: u8, north: bool) -> Result<(f64, f64), UtmError> {
    if !(1..=60).contains(&zone) {
        return Err(UtmError::BadZone(zone));
    }
    if !x.is_finite() || !y.is_finite() {
        return Err(UtmError::NotFinite { x, y });
    }
    let s = series();
    let xi = (y - if north { 0.0 } else { UTM_FALSE_NORTHING_SOUTH }) / s.k0a;
    let eta = (x - UTM_FALSE_EASTING) / s.k0a;
    let mut xip = xi;
    let mut etap = eta;
    for (j, b) in s.beta.iter().enumerate() {
        let k = 2.0 * (j as f64 + 1.0);
        xip -= b * (k * xi).sin() * (k * eta).cosh();
        etap -= b * (k * xi).cos() * (k * eta).sinh();
    }
    let (sxip, cxip) = xip.sin_cos();
    let shetap = etap.sinh();
    let taup = sxip / shetap.hypot(cxip);
    let lam = shetap.atan2(cxip);
    // Newton iteration for tau from tau' (Karney eqs. 19-21).
    let mut tau = taup / (1.0 - s.e2);
    for _ in 0..8 {
        let sigma = (s.e * (s.e * tau / tau.hypot(1.0)).atanh()).sinh();
        let taupi = tau * sigma.hypot(1.0) - sigma * tau.hypot(1.0);
        let dtau = (taup - taupi) / taupi.hypot(1.0) * (1.0 + (1.0 - s.e2) * tau * tau)
            / ((1.0 - s.e2) * tau.hypot(1.0));
        tau += dtau;
        if dtau.abs() < 1e-15 * tau.abs().max(1.0) {
            break;
        }
    }
    let lat = tau.atan().to_degrees();
    let mut lon = central_meridian(zone) + lam.to_degrees();
    lon = (lon + 180.0).rem_euclid(360.0) - 180.0;
    Ok((lat, lon))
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
        assert_eq!(standard_zone(0.0, -180.0).unwrap(), 1);
        assert_eq!(standard_zone(0.0, 179.9).unwrap(), 60);
        assert!(standard_zone(85.0, 0.0).is_err());
        assert!(standard_zone(f64::NAN, 0.0).is_err());
        assert!(forward(10.0, 10.0, 0, true).is_err());
    }
}
