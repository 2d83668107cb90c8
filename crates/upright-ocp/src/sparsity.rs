//! Triplet sparsity fixed once at set-up, and the writers that fill values into it.
//!
//! Assembly code emits `(row, column, value)` contributions in a fixed order that depends
//! only on the problem's structure. At set-up a [`PatternBuilder`] records that order and
//! merges repeated positions; at evaluation a [`ValueWriter`] replays it, adding each value
//! into its merged slot with no lookup.

use std::collections::HashMap;

/// Receives `(row, column, value)` contributions.
pub(crate) trait Sink {
    /// One contribution.
    fn put(&mut self, row: usize, col: usize, value: f64);
}

/// Records the order of contributions and assigns each distinct position a slot.
#[derive(Debug, Default)]
pub(crate) struct PatternBuilder {
    slots: HashMap<(usize, usize), usize>,
    /// Row of each slot.
    pub rows: Vec<usize>,
    /// Column of each slot.
    pub cols: Vec<usize>,
    /// Slot of each contribution, in emission order (u32 halves the memory traffic of
    /// every evaluation against usize).
    pub recipe: Vec<u32>,
}

impl Sink for PatternBuilder {
    fn put(&mut self, row: usize, col: usize, _value: f64) {
        let next = self.rows.len();
        let slot = *self.slots.entry((row, col)).or_insert(next);
        if slot == next {
            self.rows.push(row);
            self.cols.push(col);
        }
        self.recipe.push(u32::try_from(slot).unwrap_or(u32::MAX));
    }
}

/// A fixed pattern: slots and the recipe that fills them.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Pattern {
    pub rows: Vec<usize>,
    pub cols: Vec<usize>,
    pub recipe: Vec<u32>,
}

impl From<PatternBuilder> for Pattern {
    fn from(b: PatternBuilder) -> Self {
        Self {
            rows: b.rows,
            cols: b.cols,
            recipe: b.recipe,
        }
    }
}

/// Adds contributions into value slots following a recorded recipe.
pub(crate) struct ValueWriter<'a> {
    vals: &'a mut [f64],
    recipe: &'a [u32],
    pos: usize,
}

impl<'a> ValueWriter<'a> {
    /// Zeroes `vals` and starts at the first contribution.
    pub fn new(vals: &'a mut [f64], pattern: &'a Pattern) -> Self {
        vals.iter_mut().for_each(|v| *v = 0.0);
        Self {
            vals,
            recipe: &pattern.recipe,
            pos: 0,
        }
    }

    /// Number of contributions written.
    pub fn written(&self) -> usize {
        self.pos
    }
}

impl Sink for ValueWriter<'_> {
    #[inline]
    fn put(&mut self, _row: usize, _col: usize, value: f64) {
        self.vals[self.recipe[self.pos] as usize] += value;
        self.pos += 1;
    }
}
