//! Space-filling initial designs in the unit cube.

use crate::rng::Rng;

/// A Latin hypercube of `m` points in `[0, 1]^d`: each coordinate takes each of the `m`
/// strata once, jittered within its stratum.
pub fn latin_hypercube(m: usize, d: usize, rng: &mut Rng) -> Vec<Vec<f64>> {
    let mut pts = vec![vec![0.0; d]; m];
    for j in 0..d {
        let mut perm: Vec<usize> = (0..m).collect();
        for i in (1..m).rev() {
            perm.swap(i, rng.below(i + 1));
        }
        for (i, p) in pts.iter_mut().enumerate() {
            p[j] = (perm[i] as f64 + rng.uniform()) / m as f64;
        }
    }
    pts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_point_per_stratum() {
        let mut r = Rng::new(5);
        let p = latin_hypercube(10, 3, &mut r);
        for j in 0..3 {
            let mut strata: Vec<usize> = p.iter().map(|x| (x[j] * 10.0) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..10).collect::<Vec<_>>());
        }
    }
}
