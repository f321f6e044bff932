//! One process-wide cache of surfaces, keyed by shape. A surface holds its
//! arc-length table, which costs far more to build (0.3–1.2 ms) than a plan
//! or an analysis; a page or a batch reuses a few shapes many times.

use super::Surface;
use crate::shape::{Shape, ShapeError};
use std::sync::{Arc, Mutex};

/// Shapes kept: a page shows a few bodies at a time.
const CAPACITY: usize = 8;

static CACHE: Mutex<Cache> = Mutex::new(Cache {
    entries: Vec::new(),
    capacity: CAPACITY,
});

/// The surface of `shape` for planning ([`Surface::new`]: validated,
/// strictly convex, with its arc-length table), built once per shape.
pub fn shared_surface(shape: &Shape) -> Result<Arc<Surface>, ShapeError> {
    global().get(shape, true)
}

/// The surface of `shape` for the controllability analysis
/// ([`Surface::analysable`]: any shape whose dimensions are valid, convex
/// or not). A planning surface of the same shape serves as well.
pub fn analysable_surface(shape: &Shape) -> Result<Arc<Surface>, ShapeError> {
    global().get(shape, false)
}

fn global() -> std::sync::MutexGuard<'static, Cache> {
    // A panic elsewhere while the lock was held leaves valid data behind.
    CACHE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Surfaces by shape, least recently used first.
struct Cache {
    entries: Vec<Arc<Surface>>,
    capacity: usize,
}

impl Cache {
    fn get(&mut self, shape: &Shape, plannable: bool) -> Result<Arc<Surface>, ShapeError> {
        let hit = self
            .entries
            .iter()
            .position(|s| &s.shape == shape && (s.is_plannable() || !plannable));
        if let Some(i) = hit {
            let s = self.entries.remove(i);
            self.entries.push(s.clone());
            return Ok(s);
        }
        let s = Arc::new(if plannable {
            Surface::new(shape)?
        } else {
            Surface::analysable(shape)?
        });
        // A planning surface replaces an analysis-only one of the same shape.
        self.entries.retain(|c| &c.shape != shape);
        if self.entries.len() >= self.capacity {
            self.entries.remove(0);
        }
        self.entries.push(s.clone());
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cache() -> Cache {
        Cache {
            entries: vec![],
            capacity: 2,
        }
    }

    #[test]
    fn one_surface_per_shape_and_analysis_reuses_the_planning_one() {
        let mut cache = cache();
        let shape = Shape::Spheroid {
            equatorial: 1.0,
            polar: 1.2345,
        };
        let a = cache.get(&shape, true).unwrap();
        let b = cache.get(&shape, false).unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        // Alternating between shapes keeps both (a one-entry cache did not).
        let other = Shape::Sphere { radius: 0.75 };
        let c = cache.get(&other, true).unwrap();
        assert!(Arc::ptr_eq(&cache.get(&shape, true).unwrap(), &a));
        assert!(Arc::ptr_eq(&cache.get(&other, true).unwrap(), &c));
        // A third shape evicts the least recently used.
        cache.get(&Shape::Sphere { radius: 2.0 }, true).unwrap();
        assert!(!Arc::ptr_eq(&cache.get(&shape, true).unwrap(), &a));
    }

    #[test]
    fn an_analysis_surface_is_upgraded_for_planning() {
        let mut cache = cache();
        let shape = Shape::Egg {
            equatorial: 1.0,
            polar: 1.1,
            taper: 0.123,
        };
        let a = cache.get(&shape, false).unwrap();
        assert!(!a.is_plannable());
        let p = cache.get(&shape, true).unwrap();
        assert!(p.is_plannable());
        assert!(Arc::ptr_eq(&cache.get(&shape, false).unwrap(), &p));
        assert_eq!(cache.entries.len(), 1);
    }
}
