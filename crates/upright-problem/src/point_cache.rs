//! A bounded cache of per-point expansions keyed by the exact bits of the point's values,
//! shared by the threads evaluating points (the derivative passes of one point all ask
//! for the same expansion).

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Entries kept before the cache starts afresh.
pub const CACHE_LIMIT: usize = 8192;

/// Values of type `T` by the bits of a point.
#[derive(Debug)]
pub struct PointCache<T> {
    map: Mutex<HashMap<Vec<u64>, Arc<T>>>,
}

impl<T> Default for PointCache<T> {
    fn default() -> Self {
        Self {
            map: Mutex::new(HashMap::new()),
        }
    }
}

/// A clone starts empty (the cache is an optimisation, not state).
impl<T> Clone for PointCache<T> {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl<T> PointCache<T> {
    /// The value cached at `at`, or `build()` stored there (emptying the cache first when
    /// it holds [`CACHE_LIMIT`] entries).
    pub fn get_or_build(&self, at: &[f64], build: impl FnOnce() -> T) -> Arc<T> {
        let key: Vec<u64> = at.iter().map(|v| v.to_bits()).collect();
        let hit = self
            .map
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get(&key)
            .cloned();
        if let Some(t) = hit {
            return t;
        }
        let t = Arc::new(build());
        let mut map = self.map.lock().unwrap_or_else(|p| p.into_inner());
        if map.len() >= CACHE_LIMIT {
            map.clear();
        }
        map.insert(key, Arc::clone(&t));
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builds_once_per_point() {
        let c = PointCache::<f64>::default();
        let mut builds = 0;
        let a = c.get_or_build(&[1.0, 2.0], || {
            builds += 1;
            3.0
        });
        let b = c.get_or_build(&[1.0, 2.0], || {
            builds += 1;
            4.0
        });
        assert_eq!((*a, *b, builds), (3.0, 3.0, 1));
        assert_eq!(*c.get_or_build(&[1.0, -2.0], || 5.0), 5.0);
        assert_eq!(*c.clone().get_or_build(&[1.0, 2.0], || 6.0), 6.0);
    }
}
