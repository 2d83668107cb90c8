//! Peak figures per side and the seat-off time, from a [`TimeSeries`].
//!
//! Sign conventions of upright's models: hip flexion positive, knee flexion negative,
//! ankle dorsiflexion positive. So the hip extension moment is minus the hip flexion
//! moment, the knee extension moment is plus the knee moment, and the ankle
//! plantarflexion moment is minus the ankle moment.

use super::error::{OutputError, Result};
use super::series::TimeSeries;
use super::side::Side;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The seat has let go once its vertical force stays below this fraction of body weight.
pub const SEAT_OFF_FRACTION: f64 = 0.01;

/// Peak figures of one side over the motion: the largest value of each quantity (so a
/// moment is negative only if it never acts in the named direction).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SidePeaks {
    /// Largest hip extension moment, `-M(hip_flexion)` (N·m).
    #[serde(with = "super::nullable")]
    pub hip_extension_moment: f64,
    /// Largest knee extension moment, `+M(knee_angle)` (N·m).
    #[serde(with = "super::nullable")]
    pub knee_extension_moment: f64,
    /// Largest ankle plantarflexion moment, `-M(ankle_angle)` (N·m).
    #[serde(with = "super::nullable")]
    pub ankle_plantarflexion_moment: f64,
    /// Largest vertical force on the side's foot, in body weights (NaN, `null` in JSON,
    /// when the series has no foot of that label).
    #[serde(with = "super::nullable")]
    pub grf_vertical_peak_bw: f64,
    /// Largest ankle angle (dorsiflexion, degrees).
    #[serde(with = "super::nullable")]
    pub ankle_dorsiflexion_peak_deg: f64,
    /// Largest hip angle (flexion, degrees).
    #[serde(with = "super::nullable")]
    pub hip_flexion_peak_deg: f64,
}

/// The largest of `values` (NaN if there are none).
fn max(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(f64::NAN, f64::max)
}

/// The peaks of `side` in `series`; its hip, knee and ankle coordinates and its foot
/// must be there.
pub fn side_peaks(series: &TimeSeries, side: &Side) -> Result<SidePeaks> {
    if series.rows.is_empty() {
        return Err(OutputError::EmptyTrajectory);
    }
    let find = |name: String| {
        series
            .coordinate(&name)
            .ok_or_else(|| OutputError::UnknownCoordinate {
                model: "time series".into(),
                side: side.label.clone(),
                known: series
                    .coordinates
                    .iter()
                    .map(|c| c.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
                name,
            })
    };
    let (hip, knee, ankle) = (find(side.hip())?, find(side.knee())?, find(side.ankle())?);
    let foot = series.feet.iter().position(|f| *f == side.label);
    let rows = &series.rows;
    let bw = series.body_weight_newtons;
    Ok(SidePeaks {
        hip_extension_moment: max(rows.iter().map(|r| -r.moments[hip])),
        knee_extension_moment: max(rows.iter().map(|r| r.moments[knee])),
        ankle_plantarflexion_moment: max(rows.iter().map(|r| -r.moments[ankle])),
        grf_vertical_peak_bw: match foot {
            Some(f) => max(rows.iter().map(|r| r.foot_vertical[f] / bw)),
            None => f64::NAN,
        },
        ankle_dorsiflexion_peak_deg: max(rows.iter().map(|r| r.q[ankle].to_degrees())),
        hip_flexion_peak_deg: max(rows.iter().map(|r| r.q[hip].to_degrees())),
    })
}

/// The first time after which the seat's vertical force stays below `fraction` of body
/// weight to the end: the linear-interpolated crossing after the last row at or above
/// it (the first time if no row is). `None` if the last row is still at or above it.
pub fn seat_off_time(series: &TimeSeries, fraction: f64) -> Option<f64> {
    let threshold = fraction * series.body_weight_newtons;
    let rows = &series.rows;
    let below = |f: f64| f < threshold;
    if !below(rows.last()?.seat_vertical) {
        return None;
    }
    let Some(i) = rows.iter().rposition(|r| !below(r.seat_vertical)) else {
        return Some(rows[0].time);
    };
    let (a, b) = (&rows[i], &rows[i + 1]);
    let (fa, fb) = (a.seat_vertical, b.seat_vertical);
    let s = if fa > fb && fa.is_finite() {
        ((fa - threshold) / (fa - fb)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    Some(a.time + s * (b.time - a.time))
}

/// The motion's figures for the summary.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionFigures {
    /// Body weight (N).
    pub body_weight_newtons: f64,
    /// Seat-off time with [`SEAT_OFF_FRACTION`] (s), if the seat lets go for good.
    pub seat_off_time: Option<f64>,
    /// Peaks by side label.
    pub peaks: BTreeMap<String, SidePeaks>,
}

/// Body weight, seat-off time and the peaks of every side in `sides`.
pub fn motion_figures(series: &TimeSeries, sides: &[Side]) -> Result<MotionFigures> {
    let mut peaks = BTreeMap::new();
    for s in sides {
        peaks.insert(s.label.clone(), side_peaks(series, s)?);
    }
    Ok(MotionFigures {
        body_weight_newtons: series.body_weight_newtons,
        seat_off_time: seat_off_time(series, SEAT_OFF_FRACTION),
        peaks,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::series::{SeriesCoordinate, SeriesRow};
    use upright_model::coordinate::MotionType;

    const BW: f64 = 600.0;

    /// A hand-made series: coordinates hip, knee, ankle of the left side; one foot.
    /// Per row: (time, hip rad, knee rad, ankle rad, M_hip, M_knee, M_ankle, foot N, seat N).
    fn series(rows: &[[f64; 9]]) -> TimeSeries {
        let names = ["hip_flexion_l", "knee_angle_l", "ankle_angle_l"];
        TimeSeries {
            coordinates: names
                .iter()
                .map(|n| SeriesCoordinate {
                    name: n.to_string(),
                    motion: MotionType::Rotational,
                })
                .collect(),
            feet: vec!["amputated".into()],
            body_weight_newtons: BW,
            rows: rows
                .iter()
                .map(|r| SeriesRow {
                    time: r[0],
                    q: r[1..4].to_vec(),
                    moments: r[4..7].to_vec(),
                    foot_vertical: vec![r[7]],
                    seat_vertical: r[8],
                    com_position: [0.0; 2],
                    com_velocity: [0.0; 2],
                })
                .collect(),
        }
    }

    fn rising() -> TimeSeries {
        series(&[
            [0.0, 1.4, -1.5, 0.10, -20.0, 10.0, -5.0, 150.0, 400.0],
            [0.4, 1.6, -1.4, 0.25, -95.0, 60.0, -40.0, 420.0, 120.0],
            [0.8, 1.0, -0.8, 0.20, -60.0, 110.0, -70.0, 480.0, 0.0],
            [1.2, 0.1, -0.1, 0.05, 15.0, 30.0, -25.0, 300.0, 0.0],
        ])
    }

    #[test]
    fn peaks_of_a_hand_made_trajectory() {
        let p = side_peaks(&rising(), &Side::new("amputated", "_l")).unwrap();
        assert_eq!(p.hip_extension_moment, 95.0);
        assert_eq!(p.knee_extension_moment, 110.0);
        assert_eq!(p.ankle_plantarflexion_moment, 70.0);
        assert_eq!(p.grf_vertical_peak_bw, 480.0 / BW);
        assert!((p.ankle_dorsiflexion_peak_deg - 0.25f64.to_degrees()).abs() < 1e-12);
        assert!((p.hip_flexion_peak_deg - 1.6f64.to_degrees()).abs() < 1e-12);
        let e = side_peaks(&rising(), &Side::new("intact", "_r"));
        assert!(
            matches!(e, Err(OutputError::UnknownCoordinate { ref name, .. }) if name == "hip_flexion_r")
        );
    }

    #[test]
    fn seat_off_interpolates_the_last_crossing() {
        // 120 N at 0.4 s, 0 at 0.8 s: 6 N (1 % of 600) is crossed at 0.4 + 0.95 × 0.4.
        let t = seat_off_time(&rising(), SEAT_OFF_FRACTION).unwrap();
        assert!((t - 0.78).abs() < 1e-12, "{t}");
        // Back on the seat at the end: no seat-off.
        let mut s = rising();
        s.rows[3].seat_vertical = 50.0;
        assert_eq!(seat_off_time(&s, SEAT_OFF_FRACTION), None);
        // A brief lift-off and landing before the final one does not count.
        let mut s = rising();
        s.rows[1].seat_vertical = 0.0;
        s.rows[2].seat_vertical = 300.0;
        let t = seat_off_time(&s, SEAT_OFF_FRACTION).unwrap();
        assert!((t - (0.8 + 0.4 * 294.0 / 300.0)).abs() < 1e-12, "{t}");
        // Never on the seat: seat-off at the start.
        let mut s = rising();
        s.rows.iter_mut().for_each(|r| r.seat_vertical = 1.0);
        assert_eq!(seat_off_time(&s, SEAT_OFF_FRACTION), Some(0.0));
    }

    #[test]
    fn figures_by_side() {
        let f = motion_figures(&rising(), &[Side::new("amputated", "_l")]).unwrap();
        assert_eq!(f.body_weight_newtons, BW);
        assert!(f.seat_off_time.is_some());
        assert_eq!(f.peaks["amputated"].knee_extension_moment, 110.0);
        let empty = series(&[]);
        assert!(matches!(
            side_peaks(&empty, &Side::new("amputated", "_l")),
            Err(OutputError::EmptyTrajectory)
        ));
    }
}
