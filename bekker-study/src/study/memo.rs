//! The study engine's memos of the model's stages, two policies for two ways of moving
//! through inputs. A sweep walks an odometer: [`Stage`] keeps a slot per value of the
//! innermost axis for a stage that depends on it, and a generation count that forgets every
//! slot at once when an outer input of the stage moves ([`StagePlan`] says which). A risk
//! analysis evaluating sample by sample revisits one set of inputs, A's, between Saltelli's
//! rows that each move one of them: [`Recent`] keeps the value of A's inputs (pinned) and
//! of the last ones, keyed by their bits. Both are layers over the stages, never computations
//! of their own: the sweep's differential test and the risk analysis's engines test prove
//! them transparent.

/// One stage's values for one vehicle: a slot per value of the innermost axis when the stage
/// depends on it (so that the values survive while the outer axes it does not depend on
/// change), else one slot. A slot holds the generation it was computed in; a change of an
/// input starts a new generation, which empties every slot at once.
#[derive(Debug, Clone)]
pub(crate) struct Stage<T> {
    generation: u64,
    slots: Vec<(u64, Option<T>)>,
    /// How many slots hold a value of the current generation.
    filled: usize,
}

impl<T: Clone> Stage<T> {
    pub(crate) fn new(slots: usize) -> Stage<T> {
        Stage {
            generation: 1,
            slots: vec![(0, None); slots],
            filled: 0,
        }
    }

    /// Forgets every slot.
    pub(crate) fn invalidate(&mut self) {
        self.generation += 1;
        self.filled = 0;
    }

    /// The current generation: it moves exactly when every slot is forgotten.
    #[inline]
    pub(crate) fn generation(&self) -> u64 {
        self.generation
    }

    /// Whether every slot holds a value of the current generation.
    #[inline]
    pub(crate) fn complete(&self) -> bool {
        self.filled == self.slots.len()
    }

    /// The values of the slots `range`, which must all be filled (see [`Stage::complete`]).
    #[inline]
    pub(crate) fn values(
        &self,
        range: std::ops::Range<usize>,
    ) -> impl Iterator<Item = Option<&T>> + '_ {
        debug_assert!(range.clone().all(|slot| self.filled(slot)));
        self.slots[range].iter().map(|(_, value)| value.as_ref())
    }

    /// Whether `slot` holds a value of the current generation.
    #[inline]
    pub(crate) fn filled(&self, slot: usize) -> bool {
        self.slots[slot].0 == self.generation
    }

    /// The value in `slot` when it holds one of the current generation.
    #[inline]
    pub(crate) fn value(&self, slot: usize) -> Option<&T> {
        match &self.slots[slot] {
            (generation, value) if *generation == self.generation => value.as_ref(),
            _ => None,
        }
    }

    /// The value in `slot`, computed when the slot is empty.
    #[inline]
    pub(crate) fn get(&mut self, slot: usize, compute: impl FnOnce() -> Option<T>) -> Option<&T> {
        let entry = &mut self.slots[slot];
        if entry.0 != self.generation {
            *entry = (self.generation, compute());
            self.filled += 1;
        }
        entry.1.as_ref()
    }
}

/// How one stage of one vehicle depends on the iteration: `inner` when it depends on the
/// innermost axis and keeps a slot per value of it; `last` the innermost position (in the
/// iteration order) of the other axes it depends on. A step of the odometer changes the axes
/// from some position inwards: the stage is stale when that position is at or before `last`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StagePlan {
    pub(crate) inner: bool,
    pub(crate) last: Option<usize>,
}

impl StagePlan {
    /// The plan of a stage that depends on the axes at `positions`, in an iteration of
    /// `axes` axes whose innermost one has `inner_count` values; a slot per value is kept only
    /// up to `max_slots` values (beyond, the stage is recomputed at every step).
    pub(crate) fn new(
        positions: impl Iterator<Item = usize>,
        axes: usize,
        inner_count: usize,
        max_slots: usize,
    ) -> StagePlan {
        let positions: Vec<usize> = positions.collect();
        let innermost = axes.checked_sub(1);
        let inner = inner_count <= max_slots && innermost.is_some_and(|i| positions.contains(&i));
        let last = positions
            .into_iter()
            .filter(|&p| !(inner && Some(p) == innermost))
            .max();
        StagePlan { inner, last }
    }

    /// How many slots the stage needs.
    pub(crate) fn slots(&self, inner_count: usize) -> usize {
        if self.inner { inner_count } else { 1 }
    }

    /// The slot for the innermost axis's value `k`.
    pub(crate) fn slot(&self, k: usize) -> usize {
        if self.inner { k } else { 0 }
    }

    /// Whether a step that changed the axes from position `from` inwards makes it stale.
    pub(crate) fn stale(&self, from: usize) -> bool {
        self.last.is_some_and(|last| last >= from)
    }
}

/// A stage's value for the inputs it reads, remembered for two sets of them: the A sample's
/// (pinned while its Saltelli rows A_B^i are evaluated, each of which moves one input of A's)
/// and the last one computed. A cached value is the value the stage gives for those inputs
/// (the stages are pure functions of them), so the memo changes no result, only how often a
/// stage runs.
#[derive(Debug, Clone)]
pub(crate) struct Recent<K, V> {
    pinned: Option<(K, V)>,
    last: Option<(K, V)>,
}

impl<K: PartialEq + Copy, V> Recent<K, V> {
    /// A memo that holds nothing.
    pub(crate) const EMPTY: Recent<K, V> = Recent {
        pinned: None,
        last: None,
    };

    /// The value for `key`: the pinned one or the last one where their key is `key`, else
    /// `compute`'s, which becomes the last one.
    #[inline]
    pub(crate) fn get(&mut self, key: K, compute: impl FnOnce() -> V) -> &V {
        if let Some((k, v)) = &self.pinned
            && *k == key
        {
            return v;
        }
        if !self.last.as_ref().is_some_and(|(k, _)| *k == key) {
            self.last = None;
        }
        &self.last.get_or_insert_with(|| (key, compute())).1
    }

    /// Keeps the value for `key`, the last one computed or looked up, as the pinned one.
    pub(crate) fn pin(&mut self, key: K) {
        if self.last.as_ref().is_some_and(|(k, _)| *k == key) {
            self.pinned = self.last.take();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stage_keeps_a_slot_per_inner_value_only_when_it_depends_on_it() {
        // Three axes; the innermost (position 2) has 5 values.
        let weight_like = StagePlan::new([0, 2].into_iter(), 3, 5, 4096);
        assert_eq!(
            weight_like,
            StagePlan {
                inner: true,
                last: Some(0)
            }
        );
        assert_eq!(weight_like.slots(5), 5);
        assert!(weight_like.stale(0) && !weight_like.stale(1));
        let slip_like = StagePlan::new([1].into_iter(), 3, 5, 4096);
        assert_eq!(slip_like.slot(3), 0);
        assert!(slip_like.stale(1) && !slip_like.stale(2));
        // Too many inner values: no slots, recomputed at every step.
        let big = StagePlan::new([0, 2].into_iter(), 3, 5000, 4096);
        assert!(!big.inner && big.stale(2));
        // No dependence: never stale (computed once).
        assert!(!StagePlan::new([].into_iter(), 3, 5, 4096).stale(0));
    }

    #[test]
    fn a_new_generation_empties_every_slot() {
        let mut stage = Stage::<u32>::new(2);
        assert!(!stage.filled(1));
        assert_eq!(stage.get(1, || Some(7)), Some(&7));
        assert_eq!(stage.get(1, || Some(8)), Some(&7));
        assert!(stage.filled(1) && !stage.filled(0));
        assert_eq!((stage.value(1), stage.value(0)), (Some(&7), None));
        assert!(!stage.complete());
        assert_eq!(stage.get(0, || None), None);
        assert!(stage.complete());
        assert_eq!(stage.values(0..2).collect::<Vec<_>>(), [None, Some(&7)]);
        stage.invalidate();
        assert!(!stage.complete() && stage.value(1).is_none());
        assert_eq!(stage.get(1, || None), None);
        assert_eq!(stage.get(1, || Some(9)), None);
    }

    /// The pinned value survives other keys; the last one is replaced by the next key's; a
    /// pin keeps only the key looked up last.
    #[test]
    fn the_pinned_value_survives_and_the_last_is_replaced() {
        let mut memo = Recent::<u32, u32>::EMPTY;
        let mut runs = 0;
        let mut get = |memo: &mut Recent<u32, u32>, key: u32| {
            *memo.get(key, || {
                runs += 1;
                key * 10
            })
        };
        assert_eq!(get(&mut memo, 1), 10);
        memo.pin(1);
        assert_eq!(
            (get(&mut memo, 2), get(&mut memo, 1), get(&mut memo, 2)),
            (20, 10, 20)
        );
        assert_eq!(get(&mut memo, 3), 30);
        assert_eq!(get(&mut memo, 2), 20);
        // 1 once, 2 twice (3 came between), 3 once; pinning a key not last keeps the pin.
        memo.pin(7);
        assert_eq!(get(&mut memo, 1), 10);
        assert_eq!(runs, 4);
    }
}
