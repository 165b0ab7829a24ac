//! `risk_cells`, the risk analyses of a map's cells, against its oracle: each cell's numbers
//! are those of `Risk::new(the cell's scenario, its uncertainty)?.run(..)` with the cell's
//! seed and no Sobol indices, the cell's scenario read afresh from a scenario file's text
//! with the cell's values written in it, to the bit. Cells without data and cells out of
//! range give NaN and are counted, and the numbers do not depend on the threads. The check
//! without samples (`check_cells`) refuses exactly the cells the run refuses, and a cell whose
//! samples cannot be drawn fails in the run only.

use bekker_files::{FileFormat, parse_scenario_and_uncertainty};
use bekker_report::{Scenario, Uncertainty};
use bekker_study::{
    CellResults, CellSpread, CellStatus, Cells, CellsError, Risk, RiskOptions, cell_seed,
    check_cells, risk_cells,
};

/// The golden case in SI (examples/spreadsheet-si.toml: a tracked and a wheeled vehicle,
/// both with WES data) with cohesion `c` (Pa), kφ (N/m^(n+2)) and slope (degrees), the
/// cohesion normal with sd `sd` (Pa) and kφ lognormal with a cv of 0.3.
fn text([c, kphi, slope, sd]: [f64; 4]) -> String {
    format!(
        r#"units = "si"
[soil]
cohesion = {c}
friction_angle_deg = 30
kc = 95506.3725252217
kphi = {kphi}
n = 0.9
k1 = 11.8110236220472
k2 = 2
shear_modulus_k = 0.0508
unit_weight = 16286.8282515788
cone_depth = 0.0254
[operating]
slip = 0.2
x = 0.2286
slope_deg = {slope}
[[vehicle]]
name = "tracked"
kind = "track"
weight = 4003.39945373445
width = 0.0762
length = 0.635
count = 2
grouser_height = 0.0508
[vehicle.wes]
bogies = 0
shoe_area = 0.00774192
clearance = 0.127
horsepower = 15
transmission = "automatic"
[[vehicle]]
name = "wheeled"
kind = "wheeled"
weight = 4003.39945373445
width = 0.1016
length = 0.1524
axles = 2
grouser_height = 0.0508
x = 0.3048
[vehicle.wes]
radius = 0.254
clearance = 0.127
horsepower = 15
transmission = "automatic"
chains = false
[uncertainty]
"soil.cohesion" = {{ dist = "normal", sd = {sd} }}
"soil.kphi" = {{ dist = "lognormal", cv = 0.3 }}
"#
    )
}

/// 24 cells of cohesion in [200, 3000] Pa, kφ in [2e5, 1e6], slope in [0, 20)° and a
/// cohesion sd in [50, 500] Pa from a fixed linear congruential sequence; cell 5 has no kφ
/// (NaN), cell 7 a kφ of -1 (out of range) and cell 9 an sd of -3 (out of range).
fn columns() -> [Vec<f64>; 4] {
    let mut state: u64 = 12345;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut columns: [Vec<f64>; 4] = Default::default();
    for _ in 0..24 {
        columns[0].push(200.0 + 2800.0 * next());
        columns[1].push(2e5 + 8e5 * next());
        columns[2].push(20.0 * next());
        columns[3].push(50.0 + 450.0 * next());
    }
    columns[1][5] = f64::NAN;
    columns[1][7] = -1.0;
    columns[3][9] = -3.0;
    columns
}

/// The cells' global indices: a stride through a larger map, as a chunk's cells are.
fn indices() -> Vec<u64> {
    (0..24).map(|c| 1000 + 37 * c).collect()
}

/// The scenario and uncertainty the cells of `columns` are set on.
fn base() -> (Scenario, Uncertainty) {
    parse_scenario_and_uncertainty(&text([1000.0, 564014.0, 0.0, 200.0]), FileFormat::Toml).unwrap()
}

/// The cells of `columns` (cohesion, kφ, slope and cohesion's sd a cell) at `indices`.
fn cells_of<'a>(columns: &'a [Vec<f64>; 4], indices: &'a [u64]) -> Cells<'a> {
    Cells {
        values: vec![
            ("soil.cohesion", &columns[0][..]),
            ("soil.kphi", &columns[1][..]),
            ("operating.slope_deg", &columns[2][..]),
        ],
        spreads: vec![("soil.cohesion", CellSpread::Sd, &columns[3][..])],
        indices,
    }
}

fn run(columns: &[Vec<f64>; 4], pool: Option<&rayon::ThreadPool>) -> CellResults {
    let (scenario, uncertainty) = base();
    let indices = indices();
    let cells = cells_of(columns, &indices);
    risk_cells(&scenario, &uncertainty, &cells, (200, 42), pool).unwrap()
}

#[test]
fn each_cell_is_the_risk_analysis_of_its_own_scenario_file() {
    let columns = columns();
    let results = run(&columns, None);
    assert_eq!(results.vehicles, ["tracked", "wheeled"]);
    let indices = indices();
    for c in 0..24 {
        let status = results.status[c];
        let value = |k: usize, v: usize| results.outputs[k][v * 24 + c];
        if [5, 7, 9].contains(&c) {
            let nan = (0..7).all(|k| (0..2).all(|v| value(k, v).is_nan()));
            assert!(nan, "cell {c}");
            continue;
        }
        assert_eq!(status, CellStatus::Analysed, "cell {c}");
        let values = [0, 1, 2, 3].map(|i| columns[i][c]);
        let (scenario, uncertainty) =
            parse_scenario_and_uncertainty(&text(values), FileFormat::Toml).unwrap();
        let options = RiskOptions {
            samples: 200,
            seed: cell_seed(42, indices[c]),
            sobol: false,
            ..RiskOptions::new()
        };
        let report = Risk::new(scenario, &uncertainty)
            .unwrap()
            .run(&options, None)
            .unwrap();
        for (v, risk) in report.vehicles.iter().enumerate() {
            let q = risk.dp_per_weight.unwrap().0;
            let expected = [
                risk.p_go,
                risk.p_go_interval[0],
                risk.p_go_interval[1],
                q[0],
                q[2],
                q[4],
                risk.p_vci1.unwrap(),
            ];
            for (k, e) in expected.into_iter().enumerate() {
                let name = CellResults::OUTPUTS[k];
                assert_eq!(value(k, v).to_bits(), e.to_bits(), "cell {c} {name}");
            }
        }
    }
    // The cells differ, so a shared stream or value would show as equal numbers.
    assert!((0..24).any(|c| results.outputs[0][c] != results.outputs[0][0]));
}

#[test]
fn cells_without_data_or_out_of_range_are_counted_not_errors() {
    let results = run(&columns(), None);
    assert_eq!(results.status[5], CellStatus::NoData);
    assert_eq!(results.status[7], CellStatus::Refused);
    assert_eq!(results.status[9], CellStatus::Refused);
    assert_eq!(results.refused(), 2);
    let (first, message) = results.first_refusal.clone().unwrap();
    assert_eq!(first, 7);
    assert!(message.contains("kphi"), "{message}");
}

#[test]
fn the_numbers_do_not_depend_on_the_threads() {
    let columns = columns();
    let bits =
        |r: &CellResults| -> Vec<u64> { r.outputs.iter().flatten().map(|x| x.to_bits()).collect() };
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let a = run(&columns, Some(&one));
    let b = run(&columns, Some(&two));
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.status, b.status);
}

#[test]
fn inputs_that_no_cell_can_use_are_errors_for_the_map() {
    let (scenario, uncertainty) =
        parse_scenario_and_uncertainty(&text([1000.0, 564014.0, 0.0, 200.0]), FileFormat::Toml)
            .unwrap();
    let indices = [0, 1, 2];
    let three = [1.0, 2.0, 3.0];
    let run = |values: Vec<(&str, &[f64])>, samples: u64| {
        let cells = Cells {
            values,
            spreads: vec![],
            indices: &indices,
        };
        risk_cells(&scenario, &uncertainty, &cells, (samples, 1), None)
    };
    match run(vec![("soil.kc", &three[..2])], 200) {
        Err(CellsError::Length { input, len, cells }) => {
            assert_eq!((input.as_str(), len, cells), ("soil.kc", 2, 3));
        }
        other => panic!("{other:?}"),
    }
    match run(vec![("soil.kcc", &three[..])], 200) {
        Err(CellsError::Input { input, message }) => {
            assert_eq!(input, "soil.kcc");
            assert!(message.contains("soil.kc"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    let twice = run(vec![("soil.kc", &three[..]), ("soil.kc", &three[..])], 200);
    assert!(matches!(twice, Err(CellsError::Input { .. })), "{twice:?}");
    // RiskOptions::MIN_SAMPLES is 10.
    let few = run(vec![("soil.kc", &three[..])], 9);
    assert!(matches!(few, Err(CellsError::Risk(_))), "{few:?}");
}

#[test]
fn the_check_refuses_exactly_the_cells_the_run_refuses() {
    let columns = columns();
    let results = run(&columns, None);
    let (scenario, uncertainty) = base();
    let indices = indices();
    let cells = cells_of(&columns, &indices);
    let check = check_cells(&scenario, &uncertainty, &cells, 200).unwrap();
    // `columns` sets cell 5 without data and cells 7 and 9 out of range; the run agrees.
    assert_eq!(check.status, results.status);
    assert_eq!(check.first_refusal, results.first_refusal);
    assert_eq!(check.count(CellStatus::NoData), 1);
    assert_eq!(check.count(CellStatus::Refused), 2);
    // The options are the run's: too few samples are the map's error here too.
    let few = check_cells(&scenario, &uncertainty, &cells, 9);
    assert!(matches!(few, Err(CellsError::Risk(_))), "{few:?}");
}

#[test]
fn a_cell_whose_samples_cannot_be_drawn_fails_in_the_run_only() {
    let (scenario, uncertainty) =
        parse_scenario_and_uncertainty(&text([1000.0, 564014.0, 0.0, 200.0]), FileFormat::Toml)
            .unwrap();
    // The friction angle (30°, allowed [0, 90]) normal with sd 12,000° keeps a mass of about
    // 90 / (12,000 · sqrt(2π)) = 3.0e-3 in range, and θm's a0 (0.43, allowed (0, 1)) with
    // sd 300 about 1 / (300 · sqrt(2π)) = 1.3e-3: each alone above the 1e-3 a distribution
    // needs, so the check passes them, but a draw is in both ranges with a chance of about
    // 4e-6, so a sample's 10,000 tries find one with a chance of about 4 %, and 200 samples
    // all finding one is beyond chance. Cell 0 has ordinary spreads and runs.
    let friction_sd = [2.0, 12_000.0];
    let a0_sd = [0.01, 300.0];
    let a0 = [0.43, 0.43];
    let indices = [0, 1];
    let cells = Cells {
        values: vec![("soil.theta_m_a0", &a0[..])],
        spreads: vec![
            ("soil.friction_angle_deg", CellSpread::Sd, &friction_sd[..]),
            ("soil.theta_m_a0", CellSpread::Sd, &a0_sd[..]),
        ],
        indices: &indices,
    };
    let check = check_cells(&scenario, &uncertainty, &cells, 200).unwrap();
    assert_eq!(check.status, [CellStatus::Analysed, CellStatus::Analysed]);
    let results = risk_cells(&scenario, &uncertainty, &cells, (200, 1), None).unwrap();
    assert_eq!(results.status, [CellStatus::Analysed, CellStatus::Failed]);
    assert_eq!(results.first_refusal, None);
    let (first, message) = results.first_failure.unwrap();
    assert_eq!(first, 1);
    assert!(
        message.contains("no sample inside the allowed ranges"),
        "{message}"
    );
    assert!((0..7).all(|k| (0..2).all(|v| results.outputs[k][v * 2 + 1].is_nan())));
}
