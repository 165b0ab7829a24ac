//! `evaluate_columns` against the report: every element of broadcast columns is the report of
//! its own scenario (the golden case with that element's values set), row for row, and a
//! refused element is one the report refuses. The Python package's tests
//! (`bekker-py/tests/test_evaluate.py`) check the same through `bekker.evaluate` over every
//! example; these hold the library's own API, its layout checks and its errors.

use bekker_report::{
    OperatingField, Row, Scenario, SoilField, SweepPath, UnitSystem, VehicleField, evaluate,
};
use bekker_shear::PeakRule;
use bekker_soil::{Soil, SoilParams};
use bekker_study::{Column, Columns, ColumnsError, Evaluated, Part, evaluate_columns};

/// The golden case with its tracked vehicle alone.
fn tracked() -> Scenario {
    let mut scenario = Scenario::spreadsheet().expect("the golden case");
    scenario.vehicles.truncate(1);
    scenario
}

/// The report's rows of the golden case's tracked vehicle with kφ, the weight and the slip
/// set, or None where the report refuses it.
fn report_rows(kphi: f64, weight: f64, slip: f64) -> Option<Vec<(Row, f64)>> {
    let mut scenario = tracked();
    let params = SoilParams {
        kphi,
        ..scenario.soil.params()
    };
    scenario.soil = Soil::new(params).ok()?;
    scenario.vehicles[0].set_weight(weight).ok()?;
    scenario.operating = scenario.operating.with_slip(slip).ok()?;
    let report = evaluate(&scenario).ok()?;
    Some(report.vehicles[0].rows.iter().collect())
}

/// kφ along axis 0 (3 values), the weight along axis 1 (2 values), the slip a scalar.
fn grid(kphi: &[f64; 3], weight: &[f64; 2], slip: f64, rows: Option<&[Row]>) -> Evaluated {
    let scenario_at = |_: usize| Some(tracked());
    let slip = [slip];
    let columns = Columns {
        shape: &[3, 2],
        columns: vec![
            (
                Part::Lane(SoilField::Kphi),
                Column {
                    values: kphi,
                    strides: &[1, 0],
                },
            ),
            (
                Part::Path(SweepPath::Vehicle(None, VehicleField::Weight)),
                Column {
                    values: weight,
                    strides: &[0, 1],
                },
            ),
            (
                Part::Path(SweepPath::Operating(OperatingField::Slip)),
                Column {
                    values: &slip,
                    strides: &[0, 0],
                },
            ),
        ],
        units: UnitSystem::Imperial,
        scenario_at: &scenario_at,
    };
    evaluate_columns(&columns, rows, None).expect("a valid layout")
}

#[test]
fn every_element_is_the_report_of_its_scenario() {
    let (kphi, weight) = ([1.0, 3.0, 9.0], [600.0, 900.0]);
    let out = grid(&kphi, &weight, 0.2, None);
    assert!(out.valid.iter().all(|&v| v));
    for (e, (k, w)) in kphi
        .iter()
        .flat_map(|k| weight.iter().map(move |w| (k, w)))
        .enumerate()
    {
        let expected = report_rows(*k, *w, 0.2).expect("the report takes it");
        // Every closed-form row the report gives is a row of the columns, and the same.
        let closed: Vec<(Row, f64)> = (expected.into_iter())
            .filter(|(r, _)| out.rows.iter().any(|(o, _)| o == r))
            .collect();
        assert_eq!(closed.len(), out.rows.len());
        for (row, value) in closed {
            let got = out.rows.iter().find(|(r, _)| *r == row).map(|(_, v)| v[e]);
            let got = got.expect("the row");
            assert!(
                (got - value).abs() <= 1e-12 * value.abs().max(1e-300),
                "{row:?} {e}"
            );
        }
    }
    // The spreadsheet's own element: kφ = 3, 900 lb, slip 0.2 (eq. 22's sinkage, SPEC's
    // golden value, as bekker-report/tests/golden.rs holds it).
    let sinkage = out
        .rows
        .iter()
        .find(|(r, _)| *r == Row::Sinkage)
        .map(|(_, v)| v[3]);
    assert_eq!(
        sinkage.map(|s| (s - 0.5886546290452669).abs() < 1e-12),
        Some(true)
    );
}

#[test]
fn a_refused_element_is_nan_and_not_valid() {
    // kφ < 0 and a negative weight: the report refuses both, and the elements they reach.
    let out = grid(
        &[-1.0, 3.0, 9.0],
        &[600.0, -5.0],
        0.2,
        Some(&[Row::DrawbarPull]),
    );
    let expected: Vec<bool> = [-1.0, 3.0, 9.0]
        .iter()
        .flat_map(|k| [600.0, -5.0].map(|w| report_rows(*k, w, 0.2).is_some()))
        .collect();
    assert_eq!(out.valid, expected);
    assert_eq!(out.valid, [false, false, true, false, true, false]);
    let (_, pulls) = &out.rows[0];
    assert!(
        pulls
            .iter()
            .zip(&out.valid)
            .all(|(p, &ok)| ok == p.is_finite())
    );
}

#[test]
fn a_row_the_vehicle_does_not_give_is_an_error() {
    // The golden case's track has no internal resistance.
    let scenario_at = |_: usize| Some(tracked());
    let columns = Columns {
        shape: &[],
        columns: Vec::new(),
        units: UnitSystem::Imperial,
        scenario_at: &scenario_at,
    };
    let error = evaluate_columns(&columns, Some(&[Row::InternalResistance]), None);
    assert!(matches!(
        error,
        Err(ColumnsError::NotGiven {
            row: "internal_resistance",
            ..
        })
    ));
    let one = evaluate_columns(&columns, None, None).expect("one element");
    assert_eq!((one.valid.len(), one.rows[0].1.len()), (1, 1));
}

#[test]
fn layouts_that_do_not_fit_are_errors() {
    let scenario_at = |_: usize| Some(tracked());
    let values = [1.0, 2.0];
    let layout = |strides: &'static [usize], part: Part| -> Result<Evaluated, ColumnsError> {
        let columns = Columns {
            shape: &[3],
            columns: vec![(
                part,
                Column {
                    values: &values,
                    strides,
                },
            )],
            units: UnitSystem::Imperial,
            scenario_at: &scenario_at,
        };
        evaluate_columns(&columns, None, None)
    };
    let kphi = || Part::Lane(SoilField::Kphi);
    // Three elements along a stride of 1 reach a third value the column does not have.
    assert!(matches!(
        layout(&[1], kphi()),
        Err(ColumnsError::Layout { column: 0, .. })
    ));
    assert!(matches!(
        layout(&[1, 0], kphi()),
        Err(ColumnsError::Layout { .. })
    ));
    let wong_reece = Part::Lane(SoilField::ThetaMA0);
    assert!(matches!(
        layout(&[0], wong_reece),
        Err(ColumnsError::Layout { .. })
    ));
    assert!(layout(&[0], kphi()).is_ok());
}

#[test]
fn the_bearing_capacity_needs_the_report() {
    let scenario_at = |_: usize| {
        let mut scenario = tracked();
        scenario.operating = scenario.operating.with_bearing_capacity(true);
        Some(scenario)
    };
    let columns = Columns {
        shape: &[2],
        columns: Vec::new(),
        units: UnitSystem::Imperial,
        scenario_at: &scenario_at,
    };
    let error = evaluate_columns(&columns, None, None);
    assert_eq!(error, Err(ColumnsError::BearingCapacity));
}

#[test]
fn into_the_callers_memory_is_the_same_and_checks_its_lengths() {
    use bekker_study::{evaluate_columns_into, prepare};
    let scenario_at = |_: usize| Some(tracked());
    let kphi = [1.0, 3.0, 9.0];
    let columns = Columns {
        shape: &[3],
        columns: vec![(
            Part::Lane(SoilField::Kphi),
            Column {
                values: &kphi,
                strides: &[1],
            },
        )],
        units: UnitSystem::Imperial,
        scenario_at: &scenario_at,
    };
    let prepared = prepare(&columns, None).expect("rows");
    let rows = prepared.rows().to_vec();
    let owned = evaluate_columns(&columns, None, None).expect("rows");
    let mut block = vec![0.0; rows.len() * 3];
    let mut valid = [false; 3];
    let mut out: Vec<&mut [f64]> = block.chunks_mut(3).collect();
    evaluate_columns_into(prepared, (&mut out, &mut valid), None).expect("written");
    for ((row, values), mine) in owned.rows.iter().zip(block.chunks(3)) {
        assert_eq!(values.as_slice(), mine, "{row:?}");
    }
    assert_eq!(valid.as_slice(), owned.valid.as_slice());
    let mut short = [0.0; 2];
    let mut one: Vec<&mut [f64]> = vec![&mut short];
    let prepared = prepare(&columns, Some(&rows[..1])).expect("rows");
    let error = evaluate_columns_into(prepared, (&mut one, &mut valid), None);
    assert_eq!(
        error,
        Err(ColumnsError::Output {
            rows: 1,
            elements: 3
        })
    );
}

#[test]
fn under_the_tabulated_peak_rule_every_element_is_the_report_of_its_scenario() {
    // `bdtm run --peak spreadsheet`'s rule: the lanes build std's curves with it and spread
    // the valid curves' factors back to their lanes; K2 = 0.5 refuses its curve (K2 ≥ 1), so
    // that element is refused as the report refuses its scenario.
    let rule = PeakRule::Tabulated { step: 0.1 };
    let with_rule = || {
        let mut scenario = tracked();
        scenario.operating = scenario.operating.with_peak_rule(rule);
        scenario
    };
    let scenario_at = |_: usize| Some(with_rule());
    let k2 = [2.0, 0.5, 1.5, 3.0];
    let columns = Columns {
        shape: &[4],
        columns: vec![(
            Part::Lane(SoilField::K2),
            Column {
                values: &k2,
                strides: &[1],
            },
        )],
        units: UnitSystem::Imperial,
        scenario_at: &scenario_at,
    };
    let out = evaluate_columns(&columns, None, None).expect("a valid layout");
    assert_eq!(out.valid, [true, false, true, true]);
    for (e, &k2) in k2.iter().enumerate() {
        let mut scenario = with_rule();
        let params = SoilParams {
            k2,
            ..scenario.soil.params()
        };
        let Ok(soil) = Soil::new(params) else {
            assert!(out.rows.iter().all(|(_, v)| v[e].is_nan()), "{e}");
            continue;
        };
        scenario.soil = soil;
        let report = evaluate(&scenario).expect("the report takes it");
        for (row, value) in report.vehicles[0].rows.iter() {
            let Some((_, got)) = out.rows.iter().find(|(r, _)| *r == row) else {
                continue;
            };
            assert!(
                (got[e] - value).abs() <= 1e-12 * value.abs().max(1e-300),
                "{row:?} {e}: {} against the report's {value}",
                got[e]
            );
        }
    }
}

/// A value no element's row takes: a NaN with a payload of its own (a refused element's
/// rows are the canonical NaN), to find an element left unwritten.
const UNWRITTEN: u64 = 0x7ff8_dead_beef_0001;

#[test]
fn every_element_is_written_whatever_the_threads() {
    use bekker_study::{evaluate_columns_into, prepare};
    // 21 tasks of 2048 elements and a part of one (of a length no multiple of the four
    // lanes of a vector), so that threads share them; kφ moves every element and is refused
    // at every 101st; the weight changes every 700 elements, across the tasks' ends, so that
    // each thread builds its loading again.
    let n = 21 * 2048 + 301;
    let kphi: Vec<f64> = (0..n)
        .map(|i| {
            if i % 101 == 7 {
                -1.0
            } else {
                0.5 + (i % 97) as f64 * 0.1
            }
        })
        .collect();
    let weight: Vec<f64> = (0..n).map(|i| [600.0, 450.0][i / 700 % 2]).collect();
    let scenario_at = |_: usize| Some(tracked());
    let slip = [0.2];
    let columns = Columns {
        shape: &[n],
        columns: vec![
            (
                Part::Lane(SoilField::Kphi),
                Column {
                    values: &kphi,
                    strides: &[1],
                },
            ),
            (
                Part::Path(SweepPath::Vehicle(None, VehicleField::Weight)),
                Column {
                    values: &weight,
                    strides: &[1],
                },
            ),
            (
                Part::Path(SweepPath::Operating(OperatingField::Slip)),
                Column {
                    values: &slip,
                    strides: &[0],
                },
            ),
        ],
        units: UnitSystem::Imperial,
        scenario_at: &scenario_at,
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build();
        let pool = pool.expect("a pool");
        let prepared = prepare(&columns, None).expect("rows");
        let rows = prepared.rows().len();
        // Past 2^20 values the rows go past the cache (`columns.rs`' STREAM_FROM): the path
        // every large NumPy block takes.
        assert!(rows * n >= 1 << 20, "{rows} rows");
        // The memory a reused block hands back: every value a stale one, every element
        // valid where it is refused and refused where it is taken.
        let mut block = vec![f64::from_bits(UNWRITTEN); rows * n];
        let mut valid: Vec<bool> = kphi.iter().map(|&k| k < 0.0).collect();
        let mut out: Vec<&mut [f64]> = block.chunks_mut(n).collect();
        evaluate_columns_into(prepared, (&mut out, &mut valid), Some(&pool)).expect("written");
        (block, valid)
    };
    let (one, valid) = run(1);
    assert!(one.iter().all(|v| v.to_bits() != UNWRITTEN));
    assert!(valid.iter().zip(&kphi).all(|(&ok, &k)| ok == (k >= 0.0)));
    for threads in [2, 3] {
        let (many, many_valid) = run(threads);
        let same = one
            .iter()
            .zip(&many)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(same && many_valid == valid, "{threads} threads");
    }
    // The values are the report's, element by element (a sample of them; to 1e-12, as
    // every_element_is_the_report_of_its_scenario holds them).
    let rows = prepare(&columns, None).expect("rows").rows().to_vec();
    for e in (0..n).step_by(997) {
        let expected = report_rows(kphi[e], weight[e], 0.2);
        assert_eq!(expected.is_some(), valid[e], "element {e}");
        for (row, value) in expected.into_iter().flatten() {
            let Some(r) = rows.iter().position(|&own| own == row) else {
                continue;
            };
            let got = one[r * n + e];
            assert!(
                (got - value).abs() <= 1e-12 * value.abs().max(1e-300),
                "{row:?} at {e}"
            );
        }
    }
}
