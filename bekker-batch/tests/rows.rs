//! The batch's rows against the scalar functions of `bekker-soil` and `bekker-wes` (std's exp
//! and ln, an independent path), hand derivations and limit cases; the portable and AVX2
//! builds against each other; the memo and the blocks proven transparent; errors that name
//! the lane and the field.

use bekker_batch::{
    BatchError, Compaction, FactorLanes, Factors, Isa, Loading, LoadingSpec, RowLanes, SoilLanes,
    evaluate, evaluate_one,
};
use bekker_soil::{Bevameter, Contact, Soil, SoilParams};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/rows.txt",
        ))),
        ..ProptestConfig::default()
    }
}

/// The spreadsheet's track (3 in × 25 in, two tracks, 900 lb, 2 in grousers) with made-up
/// kinematic factors.
fn spreadsheet_track() -> LoadingSpec {
    LoadingSpec {
        width: 3.0,
        length: 25.0,
        count: 2,
        grouser_height: 2.0,
        weight: 900.0,
        slope_deg: 0.0,
        internal_resistance: None,
        compaction: Compaction::Spreadsheet,
        kinematics: Some(Factors {
            force: 0.95,
            mean: 0.85,
            janosi: Some(0.6),
        }),
    }
}

/// Columns of soil values, one lane a soil.
#[derive(Debug, Clone, Default)]
struct Columns {
    c: Vec<f64>,
    phi: Vec<f64>,
    kc: Vec<f64>,
    kphi: Vec<f64>,
    n: Vec<f64>,
    depth: f64,
}

impl Columns {
    fn of(soils: &[[f64; 5]]) -> Columns {
        let column = |k: usize| soils.iter().map(|s| s[k]).collect();
        Columns {
            c: column(0),
            phi: column(1),
            kc: column(2),
            kphi: column(3),
            n: column(4),
            depth: DEPTH,
        }
    }

    fn lanes(&self) -> SoilLanes<'_> {
        SoilLanes {
            cohesion: &self.c,
            friction_angle_deg: &self.phi,
            kc: &self.kc,
            kphi: &self.kphi,
            n: &self.n,
            cone_depth: self.depth,
            cone_terms: None,
            factors: None,
        }
    }
}

/// The cone depth of every batch here but the random ones, in.
const DEPTH: f64 = 1.0;

fn run(isa: Isa, spec: LoadingSpec, soils: &[[f64; 5]]) -> RowLanes {
    run_at(isa, spec, soils, DEPTH)
}

fn run_at(isa: Isa, spec: LoadingSpec, soils: &[[f64; 5]], depth: f64) -> RowLanes {
    run_given(isa, spec, soils, depth, None)
}

/// [`run_at`] with the cone index's integrals `given` by the caller.
fn run_given(
    isa: Isa,
    spec: LoadingSpec,
    soils: &[[f64; 5]],
    depth: f64,
    given: Option<&bekker_wes::ConeTerms>,
) -> RowLanes {
    let loading = Loading::new(spec).expect("valid loading");
    let columns = Columns {
        depth,
        ..Columns::of(soils)
    };
    let mut out = RowLanes::default();
    let lanes = SoilLanes {
        cone_terms: given,
        ..columns.lanes()
    };
    evaluate(isa, &loading, &lanes, &mut out).expect("valid soils");
    out
}

/// Every row of lane `i`, in `RowLanes`' order (the Janosi rows when present).
fn lane(rows: &RowLanes, i: usize) -> Vec<f64> {
    let mut v = vec![
        rows.thrust_cohesion[i],
        rows.thrust_friction[i],
        rows.thrust_total[i],
        rows.soil_strength[i],
        rows.sinkage[i],
        rows.compaction_resistance[i],
        rows.drawbar_pull[i],
        rows.dp_per_weight[i],
        rows.drawbar_pull_grouser[i],
        rows.dp_grouser_per_weight[i],
        rows.cone_index[i],
    ];
    if !rows.tractive_force.is_empty() {
        v.extend([
            rows.tractive_force[i],
            rows.tractive_effort[i],
            rows.drawbar_pull_tractive[i],
            rows.dp_tractive_per_weight[i],
        ]);
    }
    if !rows.thrust_janosi.is_empty() {
        v.extend([rows.thrust_janosi[i], rows.drawbar_pull_janosi[i]]);
    }
    v
}

/// |a − b| ≤ 1e-12·max(1, |a|, |b|): the accuracy contract of the batch.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

#[test]
fn the_spreadsheet_track_matches_its_hand_derivation() {
    // p = 900/150 = 6 psi; z = (6/(20/3 + 3))^(1/0.9) = 0.5886546290452669 in (bekker-soil's
    // doctest); Rc = (900/25)^(1.9/0.9) / (1.9·(20 + 3·3)^(1/0.9)) by powf, not by the
    // logarithms the batch takes; H = 150·0.2 + 900·tan 30°; τmax = 0.2 + 6·tan 30°.
    for isa in Isa::all_available() {
        let rows = run(isa, spreadsheet_track(), &[[0.2, 30.0, 20.0, 3.0, 0.9]]);
        let tan = 30f64.to_radians().tan();
        let rc = 36f64.powf(1.9 / 0.9) / (1.9 * 29f64.powf(1.0 / 0.9));
        let h = 30.0 + 900.0 * tan;
        assert!(close(rows.sinkage[0], 0.5886546290452669));
        assert!(close(rows.compaction_resistance[0], rc));
        assert!(close(rows.thrust_total[0], h));
        assert!(close(rows.soil_strength[0], 0.2 + 6.0 * tan));
        assert!(close(rows.drawbar_pull[0], h - rc));
        assert!(close(rows.dp_per_weight[0], (h - rc) / 900.0));
        // Eq. 24 with h/b = 2/3: A·c·(1 + 4/3) + W·tan φ·(1 + 0.64·(2/3)·atan2(3, 2)).
        let grousers =
            30.0 * (7.0 / 3.0) + 900.0 * tan * (1.0 + 0.64 * (2.0 / 3.0) * 3f64.atan2(2.0));
        assert!(close(rows.drawbar_pull_grouser[0], grousers - rc));
        assert!(close(rows.tractive_force[0], (0.2 + 6.0 * tan) * 0.95));
        assert!(close(
            rows.drawbar_pull_tractive[0],
            (0.2 + 6.0 * tan) * 0.95 * 150.0 - rc
        ));
        assert!(close(rows.thrust_janosi[0], h * 0.6));
        assert!(rows.finite[0]);
    }
}

#[test]
fn cohesionless_and_frictionless_soils_are_their_limits() {
    // c = 0: no cohesive thrust, H = W·tan φ, τmax = p·tan φ. φ = 0: no frictional thrust,
    // H = A·c, τmax = c, and the grousers multiply A·c by 1 + 2h/b.
    for isa in Isa::all_available() {
        let rows = run(
            isa,
            spreadsheet_track(),
            &[[0.0, 30.0, 20.0, 3.0, 0.9], [0.4, 0.0, 20.0, 3.0, 0.9]],
        );
        let tan = 30f64.to_radians().tan();
        assert_eq!(rows.thrust_cohesion[0], 0.0);
        assert!(close(rows.thrust_total[0], 900.0 * tan));
        assert!(close(rows.soil_strength[0], 6.0 * tan));
        assert_eq!(rows.thrust_friction[1], 0.0);
        assert!(close(rows.thrust_total[1], 150.0 * 0.4));
        assert_eq!(rows.soil_strength[1], 0.4);
        let rc = rows.compaction_resistance[1];
        assert!(close(
            rows.drawbar_pull_grouser[1],
            60.0 * (1.0 + 4.0 / 3.0) - rc
        ));
    }
}

#[test]
fn grade_internal_resistance_and_per_track_compaction_enter_every_pull() {
    // On 20° the soil carries W·cos 20° and every pull loses W·sin 20° and 0.05·W more; per
    // track, Rc is twice that of one track under W·cos θ/2 (Bekker's sum).
    let spec = LoadingSpec {
        slope_deg: 20.0,
        internal_resistance: Some(0.05),
        compaction: Compaction::PerTrack,
        ..spreadsheet_track()
    };
    let soil = [0.2, 30.0, 20.0, 3.0, 0.9];
    for isa in Isa::all_available() {
        let rows = run(isa, spec, &[soil]);
        let theta = 20f64.to_radians();
        let carried = 900.0 * theta.cos();
        let one = Bevameter::new(20.0, 3.0, 0.9)
            .and_then(|b| b.compaction_resistance(carried / 2.0, 3.0, 25.0))
            .expect("valid");
        assert!(close(rows.compaction_resistance[0], 2.0 * one));
        let losses = 900.0 * theta.sin() + 45.0;
        let h = 150.0 * 0.2 + carried * 30f64.to_radians().tan();
        assert!(close(rows.drawbar_pull[0], h - 2.0 * one - losses));
        assert!(close(
            rows.drawbar_pull_janosi[0],
            h * 0.6 - 2.0 * one - losses
        ));
    }
}

prop_compose! {
    /// Soils across and beyond the published range, extreme valid values included: moduli at
    /// the scale of subnormals and of 1e300, n from 0.05 (where sinkages overflow) to 5.
    fn soil()(
        c in prop_oneof![Just(0.0), 0.0f64..20.0, 1e-300f64..1e-290],
        phi in prop_oneof![Just(0.0), 0.0f64..89.99],
        kc in prop_oneof![Just(0.0), 0.0f64..500.0, 1e-310f64..1e-300, 1e290f64..1e300],
        kphi in prop_oneof![0.001f64..500.0, 1e-310f64..1e-300, 1e290f64..1e300],
        n in prop_oneof![0.05f64..5.0, Just(0.05), Just(5.0)],
    ) -> [f64; 5] {
        [c, phi, kc, kphi, n]
    }
}

prop_compose! {
    fn loading()(
        width in 0.5f64..40.0, length in 1.0f64..300.0, count in 1u32..=4,
        weight in prop_oneof![1.0f64..1e6, 1e-300f64..1e-290, 1e290f64..1e300],
        h in 0.0f64..5.0, slope in prop_oneof![Just(0.0), 0.0f64..89.9],
        internal in proptest::option::of(0.0f64..0.2), per_track in any::<bool>(),
        force in 0.0f64..=1.0, mean in 0.0f64..=1.0, janosi in proptest::option::of(0.0f64..=1.0),
        kinematic in any::<bool>(),
    ) -> LoadingSpec {
        LoadingSpec {
            width, length, count, grouser_height: h, weight, slope_deg: slope,
            internal_resistance: internal,
            compaction: if per_track { Compaction::PerTrack } else { Compaction::Spreadsheet },
            kinematics: kinematic.then_some(Factors { force, mean, janosi }),
        }
    }
}

/// The rows of one soil by the scalar functions of bekker-soil and bekker-wes (std's exp and
/// ln), or None where one of them refuses it (an overflow).
fn scalar(spec: &LoadingSpec, s: [f64; 5], depth: f64) -> Option<Vec<f64>> {
    let soil = Soil::new(SoilParams {
        cohesion: s[0],
        friction_angle_deg: s[1],
        kc: s[2],
        kphi: s[3],
        n: s[4],
        k1: 1.0,
        k2: 1.0,
        shear_modulus_k: None,
        unit_weight: None,
        cone_depth: depth,
    })
    .ok()?;
    let theta = spec.slope_deg.to_radians();
    let (cos, sin) = if spec.slope_deg == 0.0 {
        (1.0, 0.0)
    } else {
        (theta.cos(), theta.sin())
    };
    let carried = spec.weight * cos;
    let contact = Contact::new(spec.width, spec.length, spec.count, carried).ok()?;
    let thrust = soil.thrust(&contact).ok()?;
    let area = contact.area();
    let pressure = carried / area;
    let strength = soil.mohr_coulomb().strength(pressure).ok()?;
    let bevameter = soil.bevameter();
    let sinkage = bevameter.sinkage(pressure, spec.width).ok()?;
    let count = f64::from(spec.count);
    let rc = match spec.compaction {
        Compaction::Spreadsheet => bevameter
            .compaction_resistance(carried, spec.width, spec.length)
            .ok()?,
        Compaction::PerTrack => {
            count
                * bevameter
                    .compaction_resistance(carried / count, spec.width, spec.length)
                    .ok()?
        }
    };
    let losses = spec.weight * sin + spec.internal_resistance.map_or(0.0, |f| f * spec.weight);
    let w = spec.weight;
    let grousers = soil.grouser_thrust(&contact, spec.grouser_height).ok()?;
    let cone = bekker_wes::cone_index(bevameter, depth).ok()?;
    let mut rows = vec![
        thrust.cohesion,
        thrust.friction,
        thrust.total,
        strength,
        sinkage,
        rc,
        thrust.total - rc - losses,
        (thrust.total - rc - losses) / w,
        grousers - rc - losses,
        (grousers - rc - losses) / w,
        cone,
    ];
    if let Some(k) = spec.kinematics {
        let force = strength * k.force;
        rows.extend([
            force,
            strength * k.mean,
            force * area - rc - losses,
            (force * area - rc - losses) / w,
        ]);
        if let Some(j) = k.janosi {
            rows.extend([thrust.total * j, thrust.total * j - rc - losses]);
        }
    }
    rows.iter().all(|v| v.is_finite()).then_some(rows)
}

/// The relative tolerance of a lane: 1e-12, or 4 ulp times the condition number of the
/// sinkage's and the compaction's exponentials where that is larger. Each exponent is a sum of
/// logarithms over n, each logarithm off by up to an ulp in either implementation (std's or
/// this crate's), so that at n = 0.05 and |ln p| ≈ 700 the two may differ by ~3e-12 whichever
/// is nearer the truth.
fn tolerance(spec: &LoadingSpec, s: [f64; 5]) -> f64 {
    let [_, _, kc, kphi, n] = s;
    let b = spec.width;
    let carried = spec.weight * spec.slope_deg.to_radians().cos();
    let area = f64::from(spec.count) * b * spec.length;
    let sinkage = ((carried / area).ln().abs() + (kc / b + kphi).ln().abs()) / n;
    let compaction = (n + 1.0) / n * (carried.ln().abs() + spec.length.ln().abs())
        + (kc + b * kphi).ln().abs() / n
        + (n + 1.0).ln();
    (4.0 * f64::EPSILON * sinkage.max(compaction)).max(1e-12)
}

/// Whether two evaluations of a lane's rows agree to its [`tolerance`], each row relative to
/// the larger of 1 and its magnitude, a pull also to the thrust and the Rc it is the
/// difference of (whose absolute errors it inherits).
fn agree(spec: &LoadingSpec, soil: [f64; 5], a: &[f64], b: &[f64]) -> bool {
    let tol = tolerance(spec, soil);
    let larger = |k: usize| a[k].abs().max(b[k].abs());
    let rc = larger(5);
    // A pull is its thrust less its resistances: where they nearly cancel (a heavy vehicle
    // on a steep slope), the thrust's own error of a few ulp is carried whole into the
    // difference. The grousers' thrust is at most (1 + 2h/b) times the plain one.
    let grousers = 1.0 + 2.0 * spec.grouser_height / spec.width;
    let area = f64::from(spec.count) * spec.width * spec.length;
    let thrust = |k: usize| match k {
        6 | 7 => larger(2),
        8 | 9 => larger(2) * grousers,
        13 | 14 => larger(11) * area,
        16 => larger(15),
        _ => 0.0,
    };
    a.len() == b.len()
        && a.iter().zip(b).enumerate().all(|(k, (&x, &y))| {
            let carried = match k {
                6 | 8 | 13 | 16 => rc + thrust(k),
                7 | 9 | 14 => (rc + thrust(k)) / spec.weight,
                _ => 0.0,
            };
            (x - y).abs() <= tol * (x.abs().max(y.abs()).max(1.0) + carried)
        })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn every_lane_is_the_scalar_models_within_its_condition(
        spec in loading(), soils in proptest::collection::vec(soil(), 1..40), depth in 0.0f64..10.0,
    ) {
        let soils: Vec<[f64; 5]> = soils.into_iter().filter(|s| s[2] != 0.0 || s[3] != 0.0).collect();
        prop_assume!(!soils.is_empty());
        for isa in Isa::all_available() {
            let rows = run_at(isa, spec, &soils, depth);
            for (i, &soil) in soils.iter().enumerate() {
                match scalar(&spec, soil, depth) {
                    Some(expected) => {
                        prop_assert!(rows.finite[i], "{isa:?} lane {i} {soil:?}: flagged, scalar {expected:?}");
                        prop_assert!(agree(&spec, soil, &lane(&rows, i), &expected),
                            "{isa:?} lane {i}: {:?} vs the scalar {expected:?}", lane(&rows, i));
                    }
                    None => prop_assert!(
                        !rows.finite[i],
                        "{isa:?} lane {i} {soil:?}: finite where the scalar model refuses it: {:?}", lane(&rows, i)
                    ),
                }
            }
        }
    }

    #[test]
    fn the_builds_agree_and_blocks_and_the_memo_are_transparent(
        spec in loading(), soils in proptest::collection::vec(soil(), 1..600),
        // The cone index's integrals in each of their forms: the span's powers (z = 0), the
        // closed form's loop with every lane inside the polynomials' range (z = 1e-3 to 6)
        // or none (z = 1e-300: (n + 2)·|ln z| > 708), and the binomial series (z > 6).
        depth in prop_oneof![Just(0.0), Just(1e-300), Just(1e-3), Just(DEPTH), Just(6.0), Just(6.5), Just(100.0)],
    ) {
        let soils: Vec<[f64; 5]> = soils.into_iter().filter(|s| s[2] != 0.0 || s[3] != 0.0).collect();
        prop_assume!(!soils.is_empty());
        let isas = Isa::all_available();
        let run = |isa, spec, soils: &[[f64; 5]]| run_at(isa, spec, soils, depth);
        let batches: Vec<RowLanes> = isas.iter().map(|&isa| run(isa, spec, &soils)).collect();
        for (isa, rows) in isas.iter().zip(&batches) {
            // Each lane alone (a batch of one: no memo carried over, no block shared) gives
            // the same bits as the lane inside the whole batch.
            let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()));
            // Integrals a caller gives (std's, which differ from the batch's in their last
            // bits) are every lane of their n's, in a block of one n or of many.
            if let Ok(given) = bekker_wes::ConeTerms::new(soils[0][4], depth) {
                let with = run_given(*isa, spec, &soils, depth, Some(&given));
                let alone = run_given(*isa, spec, &soils[..1], depth, Some(&given));
                prop_assert!(same(&lane(&with, 0), &lane(&alone, 0)), "{:?}: given terms", isa);
            }
            for i in (0..soils.len()).step_by(7) {
                let alone = run(*isa, spec, &soils[i..=i]);
                prop_assert_eq!(alone.finite[0], rows.finite[i]);
                let (a, b) = (lane(&alone, 0), lane(rows, i));
                prop_assert!(same(&a, &b), "{:?} lane {}: {:?} alone, {:?} in the batch", isa, i, a, b);
                // evaluate_one on the validated soil gives the same bits, with and without
                // the cone index's integrals given (the batch's own, which a caller gives).
                let soil = Soil::new(SoilParams {
                    cohesion: soils[i][0], friction_angle_deg: soils[i][1], kc: soils[i][2],
                    kphi: soils[i][3], n: soils[i][4], k1: 1.0, k2: 1.0, shear_modulus_k: None,
                    unit_weight: None, cone_depth: depth,
                }).expect("valid");
                let loading = Loading::new(spec).expect("valid");
                let terms = bekker_batch::cone_terms(*isa, soils[i][4], depth).ok();
                // RowLanes::lane reads the batch's lane back as evaluate_one gives it.
                let from_batch = rows.lane(i).expect("a lane of the batch");
                prop_assert!(rows.lane(soils.len()).is_none());
                for one in [None, terms.as_ref()].map(|given| evaluate_one(*isa, &loading, &soil, given)).into_iter().chain([from_batch]) {
                    let mut v = vec![one.thrust_cohesion, one.thrust_friction, one.thrust_total,
                        one.soil_strength, one.sinkage, one.compaction_resistance, one.drawbar_pull,
                        one.dp_per_weight, one.drawbar_pull_grouser, one.dp_grouser_per_weight, one.cone_index];
                    v.extend(one.tractive.into_iter().flatten());
                    v.extend(one.janosi.into_iter().flatten());
                    prop_assert_eq!(one.finite, rows.finite[i]);
                    prop_assert!(same(&v, &b) && v.len() == b.len(), "{:?} lane {}: {:?} by evaluate_one, {:?} in the batch", isa, i, v, b);
                }
            }
        }
        // The portable and the AVX2 builds agree to the accuracy bound on every finite lane.
        for rows in &batches[1..] {
            for (i, &soil) in soils.iter().enumerate() {
                prop_assert_eq!(rows.finite[i], batches[0].finite[i], "lane {} finiteness", i);
                if rows.finite[i] {
                    let (a, b) = (lane(rows, i), lane(&batches[0], i));
                    prop_assert!(agree(&spec, soil, &a, &b), "lane {}: {:?} vs {:?}", i, a, b);
                }
            }
        }
    }
}

#[test]
fn a_bad_lane_is_named_by_index_and_field() {
    let loading = Loading::new(spreadsheet_track()).expect("valid");
    let good = [0.2, 30.0, 20.0, 3.0, 0.9];
    let mut soils = vec![good; 9];
    soils[5][3] = -1.0;
    soils[7][4] = 0.0;
    let columns = Columns::of(&soils);
    let mut out = RowLanes::default();
    let error = evaluate(Isa::best(), &loading, &columns.lanes(), &mut out).expect_err("bad lane");
    assert_eq!(
        error.to_string(),
        "soil.kphi[5] = -1 is out of range: allowed [0, inf) lb/in^(n+2)"
    );
    assert!(out.is_empty(), "nothing is written for a refused batch");
    let mut columns = Columns::of(&[good; 3]);
    columns.phi[2] = f64::NAN;
    let error = evaluate(Isa::best(), &loading, &columns.lanes(), &mut out).expect_err("NaN");
    assert!(matches!(
        error,
        BatchError::OutOfRange {
            field: "soil.friction_angle_deg",
            lane: 2,
            ..
        }
    ));
    let mut columns = Columns::of(&[good; 3]);
    columns.kc[1] = 0.0;
    columns.kphi[1] = 0.0;
    let error =
        evaluate(Isa::best(), &loading, &columns.lanes(), &mut out).expect_err("no strength");
    assert_eq!(error, BatchError::NoBearingStrength { lane: 1 });
    let columns = Columns {
        depth: -0.5,
        ..Columns::of(&[good; 3])
    };
    let error = evaluate(Isa::best(), &loading, &columns.lanes(), &mut out).expect_err("depth");
    assert!(matches!(
        error,
        BatchError::Shared {
            field: "soil.cone_depth",
            ..
        }
    ));
    let mut columns = Columns::of(&[good; 3]);
    columns.n.pop();
    let error = evaluate(Isa::best(), &loading, &columns.lanes(), &mut out).expect_err("length");
    assert_eq!(
        error.to_string(),
        "soil.n has 2 values where the batch has 3 lanes"
    );
}

#[test]
fn a_bad_vehicle_value_is_named() {
    for (spec, field) in [
        (
            LoadingSpec {
                width: -1.0,
                ..spreadsheet_track()
            },
            "vehicle.width",
        ),
        (
            LoadingSpec {
                count: 0,
                ..spreadsheet_track()
            },
            "vehicle.count",
        ),
        (
            LoadingSpec {
                weight: f64::INFINITY,
                ..spreadsheet_track()
            },
            "vehicle.weight",
        ),
        (
            LoadingSpec {
                slope_deg: 90.0,
                ..spreadsheet_track()
            },
            "operating.slope_deg",
        ),
        (
            LoadingSpec {
                kinematics: Some(Factors {
                    force: -0.5,
                    mean: 0.5,
                    janosi: None,
                }),
                ..spreadsheet_track()
            },
            "kinematics.force",
        ),
        (
            LoadingSpec {
                kinematics: Some(Factors {
                    force: 0.5,
                    mean: 0.5,
                    janosi: Some(f64::NAN),
                }),
                ..spreadsheet_track()
            },
            "kinematics.janosi",
        ),
    ] {
        match Loading::new(spec) {
            Err(BatchError::Shared { field: got, .. }) => assert_eq!(got, field),
            other => panic!("{field}: {other:?}"),
        }
    }
}

#[test]
fn kinematic_factors_above_1_are_accepted() {
    // τ/τmax rounds to 1 + 2^-52 near the peak and exceeds 1 by parts in 10^5 under the
    // spreadsheet's tabulated peak: the tractive force then exceeds the soil strength, as the
    // report's does.
    let spec = LoadingSpec {
        kinematics: Some(Factors {
            force: 1.00001,
            mean: 1.0 + f64::EPSILON,
            janosi: None,
        }),
        ..spreadsheet_track()
    };
    for isa in Isa::all_available() {
        let rows = run(isa, spec, &[[0.2, 30.0, 20.0, 3.0, 0.9]]);
        assert!(rows.finite[0] && rows.tractive_force[0] > rows.soil_strength[0]);
    }
}

#[test]
fn an_infinite_plate_modulus_is_refused_in_a_batch_and_alone() {
    // kc/b + kφ overflows at kc = 1e308 under a 0.5 in print: the sinkage and compaction come
    // out 0 and finite, which the model refuses (its Geometry names the modulus).
    let spec = LoadingSpec {
        width: 0.5,
        ..spreadsheet_track()
    };
    let soil = [0.2, 30.0, 1e308, 1e308, 0.9];
    let loading = Loading::new(spec).expect("valid");
    let one = Soil::new(SoilParams {
        cohesion: 0.2,
        friction_angle_deg: 30.0,
        kc: 1e308,
        kphi: 1e308,
        n: 0.9,
        k1: 1.0,
        k2: 1.0,
        shear_modulus_k: None,
        unit_weight: None,
        cone_depth: DEPTH,
    })
    .expect("valid");
    for isa in Isa::all_available() {
        assert!(!run(isa, spec, &[soil]).finite[0]);
        assert!(!evaluate_one(isa, &loading, &one, None).finite);
    }
}

#[test]
fn an_empty_batch_is_empty() {
    let loading = Loading::new(spreadsheet_track()).expect("valid");
    let mut out = run(
        Isa::best(),
        spreadsheet_track(),
        &[[0.2, 30.0, 20.0, 3.0, 0.9]; 5],
    );
    let columns = Columns::default();
    evaluate(Isa::best(), &loading, &columns.lanes(), &mut out).expect("empty is valid");
    assert!(out.is_empty() && out.sinkage.is_empty() && out.thrust_janosi.is_empty());
}

/// One soil's factors: τ/τmax at i·x, its mean, and Janosi's factor, each in [0, 1.2] (the
/// ratio exceeds 1 by rounding and under the tabulated peak).
fn factors() -> impl Strategy<Value = Factors> {
    (0.0f64..1.2, 0.0f64..1.2, 0.0f64..=1.0).prop_map(|(force, mean, janosi)| Factors {
        force,
        mean,
        janosi: Some(janosi),
    })
}

proptest! {
    #![proptest_config(config())]

    /// A batch with each lane's own factors gives, lane by lane, the bits of a batch of that
    /// lane with its factors as the loading's (the kernel's shared case, which the tests
    /// above hold to the scalar model): per-lane factors only say where a factor comes from.
    #[test]
    fn factors_per_lane_are_the_loadings_factors_lane_by_lane(
        spec in loading(), lanes in proptest::collection::vec((soil(), factors()), 1..300),
        janosi in any::<bool>(),
    ) {
        let lanes: Vec<([f64; 5], Factors)> = lanes
            .into_iter()
            .filter(|(s, _)| s[2] != 0.0 || s[3] != 0.0)
            .map(|(s, f)| (s, Factors { janosi: f.janosi.filter(|_| janosi), ..f }))
            .collect();
        prop_assume!(!lanes.is_empty());
        let soils: Vec<[f64; 5]> = lanes.iter().map(|(s, _)| *s).collect();
        let force: Vec<f64> = lanes.iter().map(|(_, f)| f.force).collect();
        let mean: Vec<f64> = lanes.iter().map(|(_, f)| f.mean).collect();
        let j: Vec<f64> = lanes.iter().filter_map(|(_, f)| f.janosi).collect();
        let columns = Columns::of(&soils);
        let per_lane = SoilLanes {
            factors: Some(FactorLanes { force: &force, mean: &mean, janosi: janosi.then_some(&j[..]) }),
            ..columns.lanes()
        };
        // The loading's own factors, if any, give way to the lanes'.
        let loading = Loading::new(spec).expect("valid");
        for isa in Isa::all_available() {
            let mut rows = RowLanes::default();
            evaluate(isa, &loading, &per_lane, &mut rows).expect("valid lanes");
            prop_assert_eq!(rows.thrust_janosi.is_empty(), !janosi);
            for (i, (soil, f)) in lanes.iter().enumerate() {
                let alone = run(isa, LoadingSpec { kinematics: Some(*f), ..spec }, &[*soil]);
                let (a, b) = (lane(&alone, 0), lane(&rows, i));
                let same = a.len() == b.len() && a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()));
                prop_assert!(same, "{:?} lane {}: {:?} alone, {:?} with lane factors", isa, i, a, b);
                prop_assert_eq!(alone.finite[0], rows.finite[i]);
            }
        }
    }
}

#[test]
fn bad_lane_factors_are_named_by_index_and_field() {
    let loading = Loading::new(spreadsheet_track()).expect("valid");
    let columns = Columns::of(&[[0.2, 30.0, 20.0, 3.0, 0.9]; 4]);
    let mut out = RowLanes::default();
    const FORCE: [f64; 4] = [0.9, 0.9, f64::NAN, 0.9];
    const MEAN: [f64; 4] = [0.8, -0.1, 0.8, 0.8];
    let lanes =
        |force: &'static [f64], mean: &'static [f64], janosi: Option<&'static [f64]>| SoilLanes {
            factors: Some(FactorLanes {
                force,
                mean,
                janosi,
            }),
            ..columns.lanes()
        };
    let error = evaluate(
        Isa::best(),
        &loading,
        &lanes(&FORCE, &[0.8; 4], None),
        &mut out,
    )
    .expect_err("a NaN factor");
    assert_eq!(
        error.to_string(),
        "kinematics.force[2] = NaN is out of range: allowed [0, inf)"
    );
    let error = evaluate(
        Isa::best(),
        &loading,
        &lanes(&[0.9; 4], &MEAN, None),
        &mut out,
    )
    .expect_err("a negative factor");
    assert!(matches!(
        error,
        BatchError::OutOfRange {
            field: "kinematics.mean",
            lane: 1,
            ..
        }
    ));
    let error = evaluate(
        Isa::best(),
        &loading,
        &lanes(&[0.9; 4], &[0.8; 4], Some(&[0.5; 3])),
        &mut out,
    )
    .expect_err("a short Janosi slice");
    assert_eq!(
        error.to_string(),
        "kinematics.janosi has 3 values where the batch has 4 lanes"
    );
    let error = evaluate(
        Isa::best(),
        &loading,
        &lanes(&[0.9; 4], &[0.8; 4], Some(&[0.5, 0.5, 0.5, f64::INFINITY])),
        &mut out,
    )
    .expect_err("an infinite Janosi factor");
    assert!(matches!(
        error,
        BatchError::OutOfRange {
            field: "kinematics.janosi",
            lane: 3,
            ..
        }
    ));
    assert!(out.is_empty(), "nothing is written for a refused batch");
}

/// `mark_valid` clears exactly the lanes `soil_valid` refuses, on either instruction set:
/// every value at and around each bound (0, 90°), the special values, and kc and kφ both 0
/// (the one pair check), in every combination over 5 fields of 9 values (59,049 lanes).
/// A lane beyond the shortest column is cleared.
#[test]
fn marking_a_batch_keeps_the_lanes_one_check_a_lane_keeps() {
    let values = [
        0.0,
        -0.0,
        1e-310,
        0.5,
        89.999,
        90.0,
        -1.0,
        f64::INFINITY,
        f64::NAN,
    ];
    let lanes: Vec<[f64; 5]> = (0..values.len().pow(5))
        .map(|mut k| {
            std::array::from_fn(|_| {
                let v = values[k % values.len()];
                k /= values.len();
                v
            })
        })
        .collect();
    let columns: [Vec<f64>; 5] = std::array::from_fn(|f| lanes.iter().map(|l| l[f]).collect());
    let expected: Vec<bool> = lanes.iter().map(|&l| bekker_batch::soil_valid(l)).collect();
    assert!(expected.iter().any(|&v| v) && expected.iter().any(|&v| !v));
    for isa in [Isa::Portable, Isa::best()] {
        let mut takes = vec![true; lanes.len() + 1];
        let soils = std::array::from_fn(|f| &columns[f][..]);
        bekker_batch::mark_valid(isa, soils, &mut takes);
        assert_eq!(takes[..lanes.len()], expected[..], "{isa:?}");
        assert!(!takes[lanes.len()], "{isa:?}: the lane beyond the columns");
    }
}
