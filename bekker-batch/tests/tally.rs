//! `tally` against the plain loop it replaces, on both instruction sets: lanes finite or not,
//! cone indices near the limits at which a margin overflows, pulls of either sign (zeros of
//! both signs among them), lengths that are not a whole number of vectors.

use bekker_batch::{Isa, RowLanes, accepted, tally};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/tally.txt",
        ))),
        ..ProptestConfig::default()
    }
}

/// A value of a row: ordinary, zero of either sign, huge, or not finite.
fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0..10.0_f64,
        Just(0.0),
        Just(-0.0),
        Just(1.7e308),
        Just(-1.7e308),
        Just(f64::INFINITY),
        Just(f64::NAN),
    ]
}

/// The counts and the highest DP/W of the accepted lanes, one lane at a time.
fn by_lane(rows: &RowLanes, lanes: usize, vci: Option<[f64; 2]>) -> (u64, u64, f64) {
    let (mut count, mut pulling, mut highest) = (0, 0, f64::NEG_INFINITY);
    for i in 0..lanes {
        if accepted(rows, i, vci) {
            count += 1;
            pulling += u64::from(rows.drawbar_pull[i] > 0.0);
            highest = highest.max(rows.dp_per_weight[i]);
        }
    }
    (count, pulling, highest)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn a_tally_counts_what_a_loop_over_the_lanes_counts(
        lanes in prop::collection::vec((any::<bool>(), value(), value(), value()), 0..40),
        vci in prop::option::of((value(), value())),
    ) {
        let mut rows = RowLanes::default();
        rows.finite = lanes.iter().map(|l| l.0).collect();
        rows.cone_index = lanes.iter().map(|l| l.1).collect();
        rows.drawbar_pull = lanes.iter().map(|l| l.2).collect();
        rows.dp_per_weight = lanes.iter().map(|l| l.3).collect();
        let vci = vci.map(|(a, b)| [a, b]);
        let (count, pulling, highest) = by_lane(&rows, lanes.len(), vci);
        for isa in Isa::all_available() {
            // One lane more than the rows have is no lane.
            let t = tally(isa, &rows, lanes.len() + 1, vci);
            prop_assert_eq!((t.accepted, t.pulling), (count, pulling), "{:?}", isa);
            // Equal as numbers: of zeros of either sign the tally may give either, and a
            // NaN DP/W (a made-up lane; the kernel's accepted lanes are finite) is passed
            // over by both.
            prop_assert!(t.highest == highest, "{:?}: {} for {}", isa, t.highest, highest);
        }
    }
}
