//! Natural cubic splines through samples, with first derivatives.

/// A natural cubic spline (zero second derivative at both ends).
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    t: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

/// One knot interval of a [`CubicSpline`]: its ends, values and second derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start of the interval.
    pub t0: f64,
    /// End of the interval.
    pub t1: f64,
    /// Value at `t0`.
    pub y0: f64,
    /// Value at `t1`.
    pub y1: f64,
    /// Second derivative at `t0`.
    pub m0: f64,
    /// Second derivative at `t1`.
    pub m1: f64,
}

impl CubicSpline {
    /// Through the points `(t_i, y_i)`; `t` strictly increasing, at least 2 points.
    pub fn new(t: &[f64], y: &[f64]) -> Option<Self> {
        let n = t.len();
        if n < 2
            || y.len() != n
            || t.windows(2)
                .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return None;
        }
        let mut m = vec![0.0; n];
        if n > 2 {
            // Tridiagonal system for the interior second derivatives (Thomas algorithm).
            let k = n - 2;
            let mut diag = vec![0.0; k];
            let mut upper = vec![0.0; k];
            let mut rhs = vec![0.0; k];
            for i in 0..k {
                let (h0, h1) = (t[i + 1] - t[i], t[i + 2] - t[i + 1]);
                diag[i] = 2.0 * (h0 + h1);
                upper[i] = h1;
                rhs[i] = 6.0 * ((y[i + 2] - y[i + 1]) / h1 - (y[i + 1] - y[i]) / h0);
            }
            for i in 1..k {
                let lower = t[i + 1] - t[i];
                let f = lower / diag[i - 1];
                diag[i] -= f * upper[i - 1];
                rhs[i] -= f * rhs[i - 1];
            }
            m[k] = rhs[k - 1] / diag[k - 1];
            for i in (0..k - 1).rev() {
                m[i + 1] = (rhs[i] - upper[i] * m[i + 2]) / diag[i];
            }
        }
        Some(Self {
            t: t.to_vec(),
            y: y.to_vec(),
            m,
        })
    }

    fn interval(&self, x: f64) -> usize {
        match self.t.partition_point(|&ti| ti <= x) {
            0 => 0,
            p => (p - 1).min(self.t.len() - 2),
        }
    }

    /// Value and first derivative at `x` (extrapolated from the end intervals outside).
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let s = self.segment(x);
        let h = s.t1 - s.t0;
        let (a, b) = ((s.t1 - x) / h, (x - s.t0) / h);
        let v =
            a * s.y0 + b * s.y1 + ((a * a * a - a) * s.m0 + (b * b * b - b) * s.m1) * h * h / 6.0;
        let d = (s.y1 - s.y0) / h - (3.0 * a * a - 1.0) * h * s.m0 / 6.0
            + (3.0 * b * b - 1.0) * h * s.m1 / 6.0;
        (v, d)
    }

    /// The knot interval that holds `x` (the first or last one outside the knots), for
    /// evaluating the spline in another number type: on `[t0, t1]`, with `h = t1 - t0`,
    /// `a = (t1 - x) / h` and `b = (x - t0) / h`, the value is
    /// `a y0 + b y1 + ((a³ - a) m0 + (b³ - b) m1) h² / 6`.
    pub fn segment(&self, x: f64) -> Segment {
        let i = self.interval(x);
        Segment {
            t0: self.t[i],
            t1: self.t[i + 1],
            y0: self.y[i],
            y1: self.y[i + 1],
            m0: self.m[i],
            m1: self.m[i + 1],
        }
    }

    /// The first and last knots.
    pub fn span(&self) -> (f64, f64) {
        (self.t[0], self.t[self.t.len() - 1])
    }

    /// Second derivative at `x` (piecewise linear between the knots; the end intervals'
    /// lines continued outside).
    pub fn second(&self, x: f64) -> f64 {
        let i = self.interval(x);
        let h = self.t[i + 1] - self.t[i];
        let (a, b) = ((self.t[i + 1] - x) / h, (x - self.t[i]) / h);
        a * self.m[i] + b * self.m[i + 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_differentiates() {
        let t: Vec<f64> = (0..40).map(|i| i as f64 * 0.05).collect();
        let y: Vec<f64> = t.iter().map(|x| x.sin()).collect();
        let s = CubicSpline::new(&t, &y).unwrap();
        for k in 0..t.len() {
            assert!((s.eval(t[k]).0 - y[k]).abs() < 1e-12);
        }
        for x in [0.3, 0.77, 1.21] {
            assert!((s.second(x) + x.sin()).abs() < 2e-3, "{x}: {}", s.second(x));
            let (v, d) = s.eval(x);
            assert!((v - x.sin()).abs() < 1e-5, "{x}");
            assert!((d - x.cos()).abs() < 1e-3, "{x}: {d}");
        }
        // A straight line is reproduced exactly, slope included.
        let l = CubicSpline::new(&[0.0, 1.0, 3.0], &[1.0, 3.0, 7.0]).unwrap();
        let (v, d) = l.eval(2.0);
        assert!((v - 5.0).abs() < 1e-12 && (d - 2.0).abs() < 1e-12);
        assert!(CubicSpline::new(&[0.0, 0.0], &[1.0, 2.0]).is_none());
    }
}
