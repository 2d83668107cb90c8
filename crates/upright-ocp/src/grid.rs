//! The collocation grid: every point's normalised time, and what each point is.

use crate::settings::Scheme;

/// Points of a transcription in order of time: mesh points, and for Hermite-Simpson the
/// midpoints between them. Times are fractions `τ ∈ [0, 1]` of the duration.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Grid {
    /// Normalised time of every point.
    pub tau: Vec<f64>,
    /// Whether each point is a mesh point (false: a Hermite-Simpson midpoint).
    pub is_mesh: Vec<bool>,
    /// Length of each mesh interval, as a fraction of the duration.
    pub interval_fraction: Vec<f64>,
    /// Points per interval step (1, or 2 for Hermite-Simpson).
    pub stride: usize,
    /// Quadrature weight of each point, as a fraction of the duration.
    pub quadrature: Vec<f64>,
}

impl Grid {
    /// Builds the grid of `scheme` on the mesh `fractions` (checked, increasing from 0 to 1).
    pub fn new(scheme: Scheme, fractions: &[f64]) -> Self {
        let n = fractions.len() - 1;
        let interval_fraction: Vec<f64> = fractions.windows(2).map(|w| w[1] - w[0]).collect();
        let stride = if scheme == Scheme::HermiteSimpson {
            2
        } else {
            1
        };
        let npts = n * stride + 1;
        let mut tau = Vec::with_capacity(npts);
        let mut is_mesh = Vec::with_capacity(npts);
        for i in 0..n {
            tau.push(fractions[i]);
            is_mesh.push(true);
            if stride == 2 {
                tau.push(0.5 * (fractions[i] + fractions[i + 1]));
                is_mesh.push(false);
            }
        }
        tau.push(1.0);
        is_mesh.push(true);
        let mut quadrature = vec![0.0; npts];
        for (i, &h) in interval_fraction.iter().enumerate() {
            let k = i * stride;
            match scheme {
                Scheme::Euler => quadrature[k] += h,
                Scheme::Trapezoidal => {
                    quadrature[k] += 0.5 * h;
                    quadrature[k + 1] += 0.5 * h;
                }
                Scheme::HermiteSimpson => {
                    quadrature[k] += h / 6.0;
                    quadrature[k + 1] += 4.0 * h / 6.0;
                    quadrature[k + 2] += h / 6.0;
                }
            }
        }
        Self {
            tau,
            is_mesh,
            interval_fraction,
            stride,
            quadrature,
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.tau.len()
    }

    /// Number of mesh intervals.
    pub fn intervals(&self) -> usize {
        self.interval_fraction.len()
    }
}

/// One defect equation of an interval: which part of the scheme it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum DefectPart {
    /// Euler step.
    Euler,
    /// Trapezoidal step.
    Trapezoidal,
    /// Hermite interpolation at the midpoint.
    HermiteMidpoint,
    /// Simpson quadrature over the interval.
    Simpson,
}

impl DefectPart {
    /// The parts of each interval for a scheme.
    pub fn of(scheme: Scheme) -> &'static [DefectPart] {
        match scheme {
            Scheme::Euler => &[DefectPart::Euler],
            Scheme::Trapezoidal => &[DefectPart::Trapezoidal],
            Scheme::HermiteSimpson => &[DefectPart::HermiteMidpoint, DefectPart::Simpson],
        }
    }

    /// Stencil `(point offset in the interval, a, b)`: the defect is
    /// `Σ a x_{k+offset} - T h Σ b f_{k+offset}` with `T` the duration and `h` the interval
    /// fraction.
    pub fn stencil(&self) -> &'static [(usize, f64, f64)] {
        match self {
            DefectPart::Euler => &[(0, -1.0, 1.0), (1, 1.0, 0.0)],
            DefectPart::Trapezoidal => &[(0, -1.0, 0.5), (1, 1.0, 0.5)],
            DefectPart::HermiteMidpoint => &[(0, -0.5, 0.125), (1, 1.0, 0.0), (2, -0.5, -0.125)],
            DefectPart::Simpson => &[
                (0, -1.0, 1.0 / 6.0),
                (1, 0.0, 4.0 / 6.0),
                (2, 1.0, 1.0 / 6.0),
            ],
        }
    }

    /// Name in reports.
    pub fn name(&self) -> &'static str {
        match self {
            DefectPart::Euler => "Euler defect",
            DefectPart::Trapezoidal => "trapezoidal defect",
            DefectPart::HermiteMidpoint => "Hermite midpoint defect",
            DefectPart::Simpson => "Simpson defect",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadrature_sums_to_one() {
        let f = [0.0, 0.2, 0.7, 1.0];
        for s in [Scheme::Euler, Scheme::Trapezoidal, Scheme::HermiteSimpson] {
            let g = Grid::new(s, &f);
            let total: f64 = g.quadrature.iter().sum();
            assert!((total - 1.0).abs() < 1e-15, "{s:?}");
        }
        let g = Grid::new(Scheme::HermiteSimpson, &f);
        assert_eq!(g.len(), 7);
        assert!((g.tau[3] - 0.45).abs() < 1e-15);
        assert!(!g.is_mesh[3] && g.is_mesh[4]);
    }
}
