//! `risk_cells`, the risk analyses of a map's cells, against its oracle: each cell's numbers
//! are those of `Risk::new(the cell's scenario, its uncertainty)?.run(..)` with the cell's
//! seed and no Sobol indices, the cell's scenario read afresh from a scenario file's text
//! with the cell's values written in it, to the bit. Cells without data and cells out of
//! range give NaN and are counted, and the numbers do not depend on the threads.

use bekker_files::{FileFormat, parse_scenario_and_uncertainty};
use bekker_study::{
    CellResults, CellSpread, CellStatus, Cells, CellsError, Risk, RiskOptions, cell_seed,
    risk_cells,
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

fn run(columns: &[Vec<f64>; 4], pool: Option<&rayon::ThreadPool>) -> CellResults {
    let (scenario, uncertainty) =
        parse_scenario_and_uncertainty(&text([1000.0, 564014.0, 0.0, 200.0]), FileFormat::Toml)
            .unwrap();
    let indices = indices();
    let cells = Cells {
        values: vec![
            ("soil.cohesion", &columns[0][..]),
            ("soil.kphi", &columns[1][..]),
            ("operating.slope_deg", &columns[2][..]),
        ],
        spreads: vec![("soil.cohesion", CellSpread::Sd, &columns[3][..])],
        indices: &indices,
    };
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
