//! The Earth's field at a place and date ([`earth_field`]). The model is evaluated in single
//! precision by the crate, about 0.01 nT against fields of 20,000–65,000 nT: far below the
//! model's own error (about 150 nT in intensity, NOAA's error model), which the result
//! carries as `intensity_sigma_gauss`.

use serde::{Deserialize, Serialize};
use ts_rs::TS;
use world_magnetic_model::time::{Date, Month};
use world_magnetic_model::uom::si::angle::degree;
use world_magnetic_model::uom::si::f32::{Angle, Length};
use world_magnetic_model::uom::si::length::meter;
use world_magnetic_model::uom::si::magnetic_flux_density::nanotesla;
use world_magnetic_model::GeomagneticField;

/// 1 gauss = 100,000 nT.
const NT_PER_GAUSS: f64 = 1e5;

/// Where and when: WGS 84 latitude and longitude (degrees, north and east positive), height
/// above the ellipsoid (m), and the UTC date.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct Place {
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub height_m: f64,
    pub year: u16,
    pub month: u8,
    pub day: u8,
}

/// The field the model gives at a [`Place`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct EarthField {
    /// North, east and down components (gauss).
    pub ned_gauss: [f64; 3],
    /// `|B|` (gauss) and its 1σ from NOAA's error model.
    pub intensity_gauss: f64,
    pub intensity_sigma_gauss: f64,
    /// Declination (east of true north) and inclination (below the horizontal), degrees.
    pub declination_deg: f64,
    pub inclination_deg: f64,
}

crate::messages! {
    /// Why the model cannot be evaluated at a place.
    #[derive(Debug, Clone, PartialEq)]
    pub enum WmmError about Options impl Error {
        BadDate { year: u16, month: u8, day: u8 } => "wmm.bad_date",
            en: "{year}-{month:02}-{day:02} is not a date: give the log's date as year, month and day",
            zh: "{year}-{month:02}-{day:02} 不是有效日期：请按年、月、日给出日志的日期";
        OutOfRange { what: &'static str, value: f64 } => "wmm.out_of_range",
            let what_zh = match *what { "latitude" => "纬度", "longitude" => "经度", _ => "高度" };
            en: "the {what} {value} is outside the World Magnetic Model's range (latitude −90…90°, longitude −180…180°, height −1…850 km)",
            zh: "{what_zh} {value} 超出世界地磁模型的范围（纬度 −90…90°，经度 −180…180°，高度 −1…850 km）";
        OutsideEpochs { year: u16 } => "wmm.outside_epochs",
            en: "the World Magnetic Model covers 2020 to 2029, not {year}: check the date (the log's GPS time, or the one given); a flight from another year cannot be compared with the model, but the magnetometer's norm fit does not need it",
            zh: "世界地磁模型覆盖 2020 至 2029 年，不含 {year} 年：请检查日期（日志的 GPS 时间或所给日期）；其他年份的飞行无法与该模型比较，但磁力计的范数拟合不需要它";
    }
}

/// The model's field at `place`.
pub fn earth_field(place: &Place) -> Result<EarthField, WmmError> {
    let Place { latitude_deg, longitude_deg, height_m, year, month, day } = *place;
    let bad_date = WmmError::BadDate { year, month, day };
    let date = Month::try_from(month)
        .ok()
        .and_then(|m| Date::from_calendar_date(i32::from(year), m, day).ok())
        .ok_or(bad_date)?;
    for (what, value, lo, hi) in [
        ("latitude", latitude_deg, -90.0, 90.0),
        ("longitude", longitude_deg, -180.0, 180.0),
        ("height", height_m, -1_000.0, 850_000.0),
    ] {
        if !(lo..=hi).contains(&value) {
            return Err(WmmError::OutOfRange { what, value });
        }
    }
    let field = GeomagneticField::new(
        Length::new::<meter>(height_m as f32),
        Angle::new::<degree>(latitude_deg as f32),
        Angle::new::<degree>(longitude_deg as f32),
        date,
    )
    .map_err(|_| WmmError::OutsideEpochs { year })?;
    let gauss = |b: world_magnetic_model::uom::si::f32::MagneticFluxDensity| {
        f64::from(b.get::<nanotesla>()) / NT_PER_GAUSS
    };
    Ok(EarthField {
        ned_gauss: [gauss(field.x()), gauss(field.y()), gauss(field.z())],
        intensity_gauss: gauss(field.f()),
        intensity_sigma_gauss: gauss(field.f_uncertainty()),
        declination_deg: f64::from(field.declination().get::<degree>()),
        inclination_deg: f64::from(field.inclination().get::<degree>()),
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::lang::Bilingual;

    fn at(year: u16, month: u8, day: u8, lat: f64, lon: f64, height_km: f64) -> EarthField {
        earth_field(&Place {
            latitude_deg: lat,
            longitude_deg: lon,
            height_m: height_km * 1e3,
            year,
            month,
            day,
        })
        .unwrap()
    }

    #[test]
    fn gives_noaas_published_test_values() {
        // WMM2025_TestValues.txt (NOAA NCEI): 2025.0, 65 km, 43° N 93° E:
        // X 24299.852822, Y 210.517066, Z 50037.923998 nT; D 0.50°, I 64.10°.
        let f = at(2025, 1, 1, 43.0, 93.0, 65.0);
        for (got, nt) in f.ned_gauss.iter().zip([24299.852822, 210.517066, 50037.923998]) {
            assert!((got * NT_PER_GAUSS - nt).abs() < 0.5, "{} nT against NOAA's {nt}", got * NT_PER_GAUSS);
        }
        assert!(
            (f.declination_deg - 0.50).abs() < 0.006 && (f.inclination_deg - 64.10).abs() < 0.006,
            "{f:?}"
        );
        // Declinations NOAA prints to 0.01° for (decimal year, km, lat, lon); 2025.5 is 2 July.
        for (year, month, day, km, lat, lon, d) in [
            (2025, 1, 1, 51.0, -33.0, 109.0, -5.49),
            (2025, 1, 1, 39.0, -59.0, -8.0, -15.75),
            (2025, 1, 1, 3.0, -50.0, -103.0, 27.96),
            (2025, 1, 1, 94.0, -29.0, -110.0, 15.74),
            (2025, 1, 1, 66.0, 14.0, 143.0, -0.19),
            (2025, 1, 1, 18.0, 0.0, 21.0, 1.29),
            (2025, 7, 2, 6.0, -36.0, -137.0, 20.28),
            (2025, 7, 2, 63.0, 26.0, 81.0, 0.51),
            (2025, 7, 2, 69.0, 38.0, -144.0, 12.93),
            (2025, 7, 2, 44.0, 33.0, -118.0, 11.10),
            (2026, 1, 1, 46.0, -24.0, -122.0, 14.01),
            (2026, 1, 1, 69.0, 23.0, 63.0, 1.17),
            (2026, 1, 1, 33.0, -3.0, -147.0, 9.71),
        ] {
            let got = at(year, month, day, lat, lon, km).declination_deg;
            assert!(
                (got - d).abs() < 0.01,
                "{lat}, {lon} at {year}-{month}: D {got:.3}° against NOAA's {d}°"
            );
        }
    }

    #[test]
    fn says_why_a_place_or_date_cannot_be_evaluated() {
        let place = Place {
            latitude_deg: 30.5,
            longitude_deg: 114.4,
            height_m: 30.0,
            year: 2026,
            month: 12,
            day: 24,
        };
        let field = earth_field(&place).unwrap();
        // Wuhan: about 0.50 gauss, dipping about 46°.
        assert!(
            (0.45..0.55).contains(&field.intensity_gauss) && (40.0..52.0).contains(&field.inclination_deg),
            "{field:?}"
        );
        let err = |p: Place| earth_field(&p).unwrap_err().code();
        assert_eq!(err(Place { month: 13, ..place }), "wmm.bad_date");
        assert_eq!(err(Place { day: 30, month: 2, ..place }), "wmm.bad_date");
        assert_eq!(err(Place { latitude_deg: 91.0, ..place }), "wmm.out_of_range");
        assert_eq!(err(Place { longitude_deg: f64::NAN, ..place }), "wmm.out_of_range");
        assert_eq!(err(Place { year: 2035, ..place }), "wmm.outside_epochs");
        let note = crate::Note::of(&WmmError::OutsideEpochs { year: 2035 });
        assert!(note.en.contains("2035") && note.zh.contains("2035"));
    }
}
