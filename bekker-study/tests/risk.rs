//! `Risk`, the Monte Carlo over soil uncertainty, against cases whose answer is known in
//! closed form: P(GO) when only φ is uncertain and c = 0, the Sobol indices of an additive
//! DP/W, the coverage of the Wilson interval, and the same numbers on one thread and two.

use bekker_files::{FileFormat, parse_scenario_and_uncertainty};
use bekker_report::{Row, Scenario, evaluate};
use bekker_study::{Risk, RiskOptions, RiskReport};

/// A tracked vehicle (900 lb, two 3 × 25 in tracks) on a soft soil (kc = 2 lb/in^1.9,
/// kφ = 0.3 lb/in^2.9, n = 0.9, a tenth of the golden soil's moduli, so that the compaction
/// resistance is about a third of the weight) with cohesion `c` (psi) and friction angle
/// `phi` (degrees), and `uncertainty` as the [uncertainty] table.
fn scenario(c: f64, phi: f64, uncertainty: &str) -> (Scenario, bekker_report::Uncertainty) {
    let text = format!(
        "units = \"imperial\"\n[soil]\ncohesion = {c}\nfriction_angle_deg = {phi}\nkc = 2\nkphi = 0.3\nn = 0.9\nk1 = 0.3\nk2 = 2\n[operating]\nslip = 0.2\nx = 9\n[[vehicle]]\nname = \"tracked\"\nkind = \"track\"\nweight = 900\nwidth = 3\nlength = 25\ncount = 2\n[uncertainty]\n{uncertainty}\n"
    );
    parse_scenario_and_uncertainty(&text, FileFormat::Toml).unwrap()
}

fn run(c: f64, phi: f64, uncertainty: &str, options: RiskOptions) -> RiskReport {
    let (scenario, uncertainty) = scenario(c, phi, uncertainty);
    Risk::new(scenario, &uncertainty)
        .unwrap()
        .run(&options, None)
        .unwrap()
}

/// Φ(z), by the complementary error function's continued fraction-free series: for the
/// tests' |z| ≤ 8, erf by its Maclaurin series summed to 1e-17 (Abramowitz and Stegun 7.1.5).
fn normal_cdf(z: f64) -> f64 {
    let x = z / std::f64::consts::SQRT_2;
    if x.abs() > 3.0 {
        // The series loses digits far out; the tails there are below 2e-5 and the tests
        // only need the complement to 1e-9 relative to the binomial error.
        let tail = (-x * x).exp() / (x.abs() * std::f64::consts::PI.sqrt())
            * (1.0 - 1.0 / (2.0 * x * x) + 3.0 / (4.0 * x.powi(4)));
        return if x > 0.0 {
            1.0 - tail / 2.0
        } else {
            tail / 2.0
        };
    }
    let mut term = x;
    let mut sum = x;
    for k in 1..200 {
        term *= -x * x / k as f64;
        let add = term / (2 * k + 1) as f64;
        sum += add;
        if add.abs() < 1e-17 {
            break;
        }
    }
    0.5 * (1.0 + 2.0 / std::f64::consts::PI.sqrt() * sum)
}

/// With c = 0 the soil-thrust drawbar pull is W·tan φ − Rc, and Rc does not depend on φ
/// (eq. 23), so GO ⇔ tan φ > Rc/W: P(GO) = P(φ > φ*) with φ* = atan(Rc/W). For each
/// distribution that probability follows from its distribution function, and the Monte Carlo
/// estimate must lie within 4 binomial standard errors of it.
#[test]
fn with_only_phi_uncertain_p_go_is_the_closed_form() {
    let (nominal, _) = scenario(
        0.0,
        20.0,
        "\"soil.friction_angle_deg\" = { dist = \"normal\", sd = 3 }",
    );
    let report = evaluate(&nominal).unwrap();
    let rc = report.vehicles[0]
        .rows
        .get(Row::CompactionResistance)
        .unwrap();
    let critical = (rc / 900.0).atan().to_degrees();
    // The critical angle sits inside every distribution below, so P(GO) is not trivially 0
    // or 1.
    assert!(critical > 12.0 && critical < 22.0, "φ* = {critical}");
    let n = 40_000;
    let options = RiskOptions {
        samples: n,
        seed: 7,
        sobol: false,
        target_width: None,
        max_redraws: None,
    };
    let cases: [(&str, f64); 3] = [
        // Normal(20°, 3°) truncated to [0°, 90°) by redrawing: P = (Φ(90) − Φ(φ*)) /
        // (Φ(90) − Φ(0)) in standard scores.
        ("{ dist = \"normal\", sd = 3 }", {
            let f = |x: f64| normal_cdf((x - 20.0) / 3.0);
            (f(90.0) - f(critical)) / (f(90.0) - f(0.0))
        }),
        // Uniform on [12°, 24°]: P = (24 − φ*)/12.
        (
            "{ dist = \"uniform\", low = 12, high = 24 }",
            (24.0 - critical) / 12.0,
        ),
        // Triangular (12°, 20°, 24°): above the mode P = (24 − φ*)²/((24 − 12)(24 − 20)),
        // below it 1 − (φ* − 12)²/((24 − 12)(20 − 12)).
        (
            "{ dist = \"triangular\", low = 12, mode = 20, high = 24 }",
            {
                if critical >= 20.0 {
                    (24.0 - critical).powi(2) / (12.0 * 4.0)
                } else {
                    1.0 - (critical - 12.0).powi(2) / (12.0 * 8.0)
                }
            },
        ),
    ];
    for (distribution, exact) in cases {
        let table = format!("\"soil.friction_angle_deg\" = {distribution}");
        let report = run(0.0, 20.0, &table, options);
        let v = &report.vehicles[0];
        let se = (exact * (1.0 - exact) / n as f64).sqrt();
        assert!(
            (v.p_go - exact).abs() < 4.0 * se,
            "{distribution}: P(GO) = {} against the exact {exact} (se {se})",
            v.p_go
        );
        assert_eq!(v.evaluated, n);
    }
}

/// With only c and φ uncertain (and independent), DP/W = (A·c + W·tan φ − Rc)/W is a sum of
/// a function of c and a function of φ: every first-order index equals its total index and
/// both equal the input's share of the variance. With c ~ N(2, 0.3) psi (truncation at 0 is
/// 7 standard deviations away) and φ ~ U(28°, 32°): Var_c = (A/W)²·0.09 with A = 150 in²,
/// W = 900 lb; Var_φ = E[tan²φ] − E[tan φ]², where over [a, b] in radians
/// E[tan φ] = (ln cos a − ln cos b)/(b − a) and E[tan² φ] = (tan b − tan a)/(b − a) − 1.
#[test]
fn an_additive_dpw_has_equal_first_and_total_indices_at_the_variance_shares() {
    let (a, b) = (28f64.to_radians(), 32f64.to_radians());
    let mean_tan = (a.cos().ln() - b.cos().ln()) / (b - a);
    let mean_tan2 = (b.tan() - a.tan()) / (b - a) - 1.0;
    let var_phi = mean_tan2 - mean_tan * mean_tan;
    let var_c = (150.0f64 / 900.0).powi(2) * 0.09;
    let share_c = var_c / (var_c + var_phi);
    let report = run(
        2.0,
        30.0,
        "\"soil.cohesion\" = { dist = \"normal\", sd = 0.3 }\n\"soil.friction_angle_deg\" = { dist = \"uniform\", low = 28, high = 32 }",
        RiskOptions {
            samples: 100_000,
            seed: 3,
            sobol: true,
            target_width: None,
            max_redraws: None,
        },
    );
    let v = &report.vehicles[0];
    let shares = [share_c, 1.0 - share_c];
    for ((name, index), share) in v.sobol.iter().zip(shares) {
        // Jansen's estimators at 10^5 rows: within 0.01 of the share, and each interval
        // holds it.
        assert!(
            (index.first - share).abs() < 0.01,
            "{name}: {index:?} vs {share}"
        );
        assert!(
            (index.total - share).abs() < 0.01,
            "{name}: {index:?} vs {share}"
        );
        assert!(
            (index.first - index.total).abs() < 0.015,
            "{name}: {index:?}"
        );
        assert!(
            index.total_interval[0] <= share + 0.003 && share - 0.003 <= index.total_interval[1],
            "{name}: {index:?} vs {share}"
        );
    }
    assert_eq!(v.sobol_dropped, 0);
}

/// The 95 % Wilson interval covers the true P(GO) in 90 % to 99 % of 200 runs with different
/// seeds (its nominal 95 %, with room for the binomial spread of 200 runs: the count of
/// covering runs has a standard deviation of about 3). The case: φ only, uniform on
/// [12°, 24°], c = 0, whose P(GO) is (24 − φ*)/12 as above; 400 samples a run.
#[test]
fn the_wilson_interval_covers_the_true_probability() {
    let (nominal, uncertainty) = scenario(
        0.0,
        20.0,
        "\"soil.friction_angle_deg\" = { dist = \"uniform\", low = 12, high = 24 }",
    );
    let rc = evaluate(&nominal).unwrap().vehicles[0]
        .rows
        .get(Row::CompactionResistance)
        .unwrap();
    let exact = (24.0 - (rc / 900.0).atan().to_degrees()) / 12.0;
    let risk = Risk::new(nominal, &uncertainty).unwrap();
    let covered = (0..200u64)
        .filter(|&seed| {
            let options = RiskOptions {
                samples: 400,
                seed,
                sobol: false,
                target_width: None,
                max_redraws: None,
            };
            let [lo, hi] = risk.run(&options, None).unwrap().vehicles[0].p_go_interval;
            lo <= exact && exact <= hi
        })
        .count();
    assert!(
        (180..=198).contains(&covered),
        "{covered} of 200 runs covered {exact}"
    );
}

/// One seed gives the same report on one thread and on two: blocks of samples draw from
/// their own streams and are merged in order.
#[test]
fn one_seed_gives_the_same_numbers_on_any_number_of_threads() {
    let (scenario, uncertainty) = scenario(
        0.2,
        30.0,
        "\"soil.cohesion\" = { dist = \"normal\", cv = 0.2 }\n\"soil.kc\" = { dist = \"lognormal\", cv = 0.25 }\n\"soil.kphi\" = { dist = \"lognormal\", cv = 0.3 }\n\"soil.n\" = { dist = \"normal\", sd = 0.05 }\ncorrelation = [[\"soil.kc\", \"soil.kphi\", -0.7]]",
    );
    let risk = Risk::new(scenario, &uncertainty).unwrap();
    let options = RiskOptions {
        samples: 20_000,
        seed: 11,
        sobol: true,
        target_width: None,
        max_redraws: None,
    };
    let pool = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
    };
    let (one_thread, two_threads) = (pool(1), pool(2));
    let mut one = risk.run(&options, Some(&one_thread)).unwrap();
    let mut two = risk.run(&options, Some(&two_threads)).unwrap();
    one.seconds = 0.0;
    two.seconds = 0.0;
    assert_eq!(one, two);
    // Another seed gives other numbers.
    let mut other = risk
        .run(
            &RiskOptions {
                seed: 12,
                ..options
            },
            Some(&two_threads),
        )
        .unwrap();
    other.seconds = 0.0;
    assert_ne!(one, other);
}

/// `--target-ci` grows the samples until the interval is narrow enough, and the result is
/// the run of that many samples from the same seed.
#[test]
fn a_target_width_grows_the_samples_to_a_reproducible_run() {
    let table = "\"soil.friction_angle_deg\" = { dist = \"uniform\", low = 12, high = 24 }";
    let options = RiskOptions {
        samples: 1000,
        seed: 5,
        sobol: false,
        target_width: Some(0.01),
        max_redraws: None,
    };
    let grown = run(0.0, 20.0, table, options);
    assert!(
        grown.widest_interval() < 0.01,
        "{}",
        grown.widest_interval()
    );
    assert!(grown.samples > 1000);
    let again = run(
        0.0,
        20.0,
        table,
        RiskOptions {
            samples: grown.samples,
            target_width: None,
            ..options
        },
    );
    assert_eq!(again.vehicles, grown.vehicles);
    // The report says the target was reached, with the widest interval, in JSON and not in
    // the table (which says so only when it was not).
    let target = grown.target.unwrap();
    assert!(target.reached && target.width == 0.01 && target.widest == grown.widest_interval());
    let json: serde_json::Value = serde_json::to_value(&grown).unwrap();
    assert_eq!(json["target"]["reached"], true);
    assert!(!grown.render_text().contains("Target not reached"));
    assert!(
        again.target.is_none()
            && serde_json::to_value(&again)
                .unwrap()
                .get("target")
                .is_none()
    );
    // A run that stops short of its target says so in both (its numbers made up: reaching
    // 10^8 samples would take a minute).
    let short = bekker_study::RiskReport {
        target: Some(bekker_study::Target {
            width: 1e-300,
            widest: 0.0123,
            reached: false,
        }),
        ..grown
    };
    let table = short.render_text();
    assert!(
        table.contains("Target not reached: the widest P(GO) interval is 0.0123 wide after"),
        "{table}"
    );
    assert_eq!(
        serde_json::to_value(&short).unwrap()["target"]["reached"],
        false
    );
}

/// Every bad entry is refused with its name.
#[test]
fn bad_entries_are_refused_naming_the_entry() {
    let parse = |table: &str| {
        let text = format!(
            "units = \"imperial\"\n[soil]\ncohesion = 0.2\nfriction_angle_deg = 30\nkc = 20\nkphi = 3\nn = 0.9\nk1 = 0.3\nk2 = 2\n[operating]\nslip = 0.2\n[[vehicle]]\nname = \"t\"\nkind = \"track\"\nweight = 900\nwidth = 3\nlength = 25\ncount = 2\nx = 9\n[uncertainty]\n{table}\n"
        );
        match parse_scenario_and_uncertainty(&text, FileFormat::Toml) {
            Err(e) => e.to_string(),
            Ok((scenario, uncertainty)) => match Risk::new(scenario, &uncertainty) {
                Err(e) => e.to_string(),
                Ok(_) => "accepted".to_owned(),
            },
        }
    };
    let cases = [
        ("\"soil.kpi\" = { dist = \"normal\", sd = 1 }", "soil.kphi"),
        (
            "\"soil.kphi\" = { dist = \"gauss\", sd = 1 }",
            "uncertainty.\"soil.kphi\".dist",
        ),
        (
            "\"soil.kphi\" = { dist = \"normal\", sd = 0 }",
            "uncertainty.\"soil.kphi\".sd",
        ),
        (
            "\"soil.kphi\" = { dist = \"normal\", sd = -1 }",
            "a number > 0",
        ),
        (
            "\"soil.kphi\" = { dist = \"normal\", sd = 1, cv = 0.1 }",
            "give one of sd",
        ),
        (
            "\"soil.kphi\" = { dist = \"uniform\", low = 4, high = 2 }",
            "uncertainty.\"soil.kphi\".high",
        ),
        (
            "\"soil.kphi\" = { dist = \"uniform\", low = 4, high = 6 }",
            "outside [4, 6]",
        ),
        (
            "\"soil.kphi\" = { dist = \"triangular\", low = 2, mode = 7, high = 6 }",
            ".mode",
        ),
        (
            "\"soil.kphi\" = { dist = \"normal\", sd = 1, low = 0 }",
            "takes sd, cv",
        ),
        (
            "\"soil.n\" = { dist = \"normal\", sd = 0.1 }\ncorrelation = [[\"soil.n\", \"soil.kc\", 0.5]]",
            "\"soil.kc\" is not an entry",
        ),
        (
            "\"soil.n\" = { dist = \"normal\", sd = 0.1 }\n\"soil.kc\" = { dist = \"normal\", sd = 1 }\ncorrelation = [[\"soil.n\", \"soil.kc\", 1.5]]",
            "uncertainty.correlation[0] = 1.5",
        ),
        (
            "\"soil.n\" = { dist = \"normal\", sd = 0.1 }\n\"soil.kc\" = { dist = \"normal\", sd = 1 }\n\"soil.kphi\" = { dist = \"normal\", sd = 0.3 }\ncorrelation = [[\"soil.n\", \"soil.kc\", 0.9], [\"soil.n\", \"soil.kphi\", 0.9], [\"soil.kc\", \"soil.kphi\", -0.9]]",
            "not positive definite",
        ),
        (
            "\"soil.cohesion\" = { dist = \"normal\", sd = 0.0001 }\n\"operating.x\" = { dist = \"normal\", sd = 1 }",
            "no value for it to vary around",
        ),
        (
            "\"soil.friction_angle_deg\" = { dist = \"normal\", sd = 0.001, cv = 1 }",
            "give one of sd",
        ),
        (
            "\"soil.cohesion\" = { dist = \"lognormal\", cv = 0.1 }\n\"vehicle[x].weight\" = { dist = \"normal\", sd = 1 }",
            "no vehicle named \"x\"",
        ),
        ("\"soil.n\" = { dist = \"normal\", sd = 100 }", "accepted"),
        // About 90/(√(2π)·10^5) = 0.036 % of N(30, 10^5) lies in [0, 90).
        (
            "\"soil.friction_angle_deg\" = { dist = \"normal\", sd = 100000 }",
            "less than 0.1 %",
        ),
        (
            "\"soil.friction_angle_deg\" = { dist = \"normal\", cv = 0.1 }\n\"soil.friction_angle_deg2\" = { dist = \"normal\", cv = 0.1 }",
            "uncertainty.\"soil.friction_angle_deg2\"",
        ),
    ];
    for (table, expected) in cases {
        let message = parse(table);
        assert!(message.contains(expected), "{table}\n gave: {message}");
    }
}

/// The `[uncertainty]` fragment that `bdtm fit --format toml` writes is read back by the
/// scenario parser unchanged: each standard error as the sd of a normal distribution and each
/// correlation of the estimates, to the last digit, in both unit systems; and `Risk` takes it.
#[test]
fn the_fits_uncertainty_fragment_is_read_back_unchanged() {
    use bekker_files::{FitKind, fit_measurements};
    use bekker_report::{Distribution, Spread, UnitSystem};
    let plates = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/measurements/plates.csv"
    );
    let plates_si = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/measurements/plates-si.csv"
    );
    for (file, units, name, rest) in [
        (
            plates,
            UnitSystem::Imperial,
            "imperial",
            "cohesion = 0.2\nfriction_angle_deg = 30\nk1 = 0.3\nk2 = 2\n",
        ),
        (
            plates_si,
            UnitSystem::Si,
            "si",
            "cohesion = 1379\nfriction_angle_deg = 30\nk1 = 11.8\nk2 = 2\n",
        ),
    ] {
        let csv = std::fs::read_to_string(file).unwrap();
        let fit = fit_measurements(FitKind::Bevameter, &csv, units).unwrap();
        let fragment = fit.render_toml();
        assert!(fragment.contains("[uncertainty]"), "{fragment}");
        let (weight, width, length) = if name == "si" {
            (4000.0, 0.076, 0.635)
        } else {
            (900.0, 3.0, 25.0)
        };
        let text = format!(
            "units = \"{name}\"\n{}\n[operating]\nslip = 0.2\n[[vehicle]]\nname = \"t\"\nkind = \"track\"\nweight = {weight}\nwidth = {width}\nlength = {length}\ncount = 2\nx = 0\n",
            fragment.replacen("[soil]\n", &format!("[soil]\n{rest}"), 1)
        );
        let (scenario, uncertainty) =
            parse_scenario_and_uncertainty(&text, FileFormat::Toml).unwrap();
        let names: Vec<&str> = uncertainty.inputs.iter().map(|u| u.name.as_str()).collect();
        assert_eq!(names, ["soil.kc", "soil.kphi", "soil.n"]);
        for (input, parameter) in uncertainty.inputs.iter().zip(&fit.parameters) {
            assert_eq!(
                input.distribution,
                Distribution::Normal(Spread::Sd(parameter.estimate.std_error.unwrap()))
            );
        }
        let read: Vec<(String, String, f64)> = uncertainty
            .correlations
            .iter()
            .map(|c| (c.a.clone(), c.b.clone(), c.rho))
            .collect();
        let written: Vec<(String, String, f64)> = fit
            .quality
            .correlations
            .iter()
            .map(|(a, b, rho)| (format!("soil.{a}"), format!("soil.{b}"), *rho))
            .collect();
        assert_eq!(read, written);
        // Three parameters fitted together: three pairs, each a correlation.
        assert_eq!(read.len(), 3);
        assert!(
            read.iter()
                .all(|(_, _, rho)| rho.abs() <= 1.0 && *rho != 0.0),
            "{read:?}"
        );
        let risk = Risk::new(scenario, &uncertainty).unwrap();
        let report = risk
            .run(
                &RiskOptions {
                    samples: 1000,
                    ..RiskOptions::new()
                },
                None,
            )
            .unwrap();
        assert_eq!(report.vehicles[0].evaluated, 1000);
    }
}

/// A pair correlated twice is refused even where its first ρ is 0 (or −0), which leaves the
/// matrix as it was, and so is ρ = ±1 (two inputs that are one): for an `Uncertainty` built
/// in code, which no file reader has checked.
#[test]
fn a_pair_correlated_twice_or_at_one_is_refused() {
    let (scenario, uncertainty) = scenario(
        0.2,
        30.0,
        "\"soil.kc\" = { dist = \"lognormal\", cv = 0.25 }\n\"soil.kphi\" = { dist = \"lognormal\", cv = 0.3 }",
    );
    let pair = |a: &str, b: &str, rho: f64| bekker_report::Correlation {
        a: a.to_owned(),
        b: b.to_owned(),
        rho,
    };
    for first in [0.0, -0.0] {
        let mut twice = uncertainty.clone();
        twice.correlations = vec![
            pair("soil.kc", "soil.kphi", first),
            pair("soil.kphi", "soil.kc", -0.7),
        ];
        let error = Risk::new(scenario.clone(), &twice).unwrap_err();
        assert!(error.to_string().contains("given twice"), "{error}");
    }
    for rho in [1.0, -1.0] {
        let mut one = uncertainty.clone();
        one.correlations = vec![pair("soil.kc", "soil.kphi", rho)];
        let error = Risk::new(scenario.clone(), &one).unwrap_err();
        assert!(error.to_string().contains("(-1, 1)"), "{error}");
    }
}

/// A bound on the redraws bounds a run's work and is decided by the seed alone. Cohesion
/// normal around 0.2 psi with sd 0.4 psi lies below 0 (outside its range) with probability
/// Φ(−0.5) = 0.3085, so a sample needs 0.3085 / 0.6915 = 0.446 redraws on average (the
/// geometric distribution's mean), about 8,900 for 20,000 samples without Sobol indices.
#[test]
fn a_bound_on_the_redraws_stops_a_run_that_would_exceed_it() {
    let (scenario, uncertainty) = scenario(
        0.2,
        30.0,
        "\"soil.cohesion\" = { dist = \"normal\", sd = 0.4 }",
    );
    let risk = Risk::new(scenario, &uncertainty).unwrap();
    let options = RiskOptions {
        samples: 20_000,
        seed: 5,
        sobol: false,
        target_width: None,
        max_redraws: None,
    };
    let mut free = risk.run(&options, None).unwrap();
    let mean = free.redrawn as f64 / 20_000.0;
    assert!((mean - 0.446).abs() < 0.03, "{mean} redraws a sample");
    // The one uncertain input is the reason for every redraw, and the text and JSON say so.
    assert_eq!(
        free.redrawn_by,
        vec![("soil.cohesion".to_owned(), free.redrawn)]
    );
    assert!(free.render_text().contains(&format!(
        "Redrawn because an input lay outside its allowed range: soil.cohesion in {}",
        free.redrawn
    )));
    let json = serde_json::to_value(&free).unwrap();
    assert_eq!(json["redrawn_by"]["soil.cohesion"], free.redrawn);
    // Twice the expected redraws: no chunk of 128 samples exceeds its share (the share's
    // sd is ~0.07 a sample), and the report is the unbounded run's.
    let pool = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
    };
    let roomy = RiskOptions {
        max_redraws: Some(free.redrawn * 2),
        ..options
    };
    let mut bounded = risk.run(&roomy, Some(&pool(2))).unwrap();
    (free.seconds, bounded.seconds) = (0.0, 0.0);
    assert_eq!(bounded, free);
    // A tenth of them: refused, on one thread and on two, naming the input and the bound.
    let tight = RiskOptions {
        max_redraws: Some(free.redrawn / 10),
        ..options
    };
    for threads in [1, 2] {
        let error = risk
            .run(&tight, Some(&pool(threads)))
            .unwrap_err()
            .to_string();
        assert!(error.contains("soil.cohesion"), "{error}");
        assert!(
            error.contains(&format!("bound ({} in all", free.redrawn / 10)),
            "{error}"
        );
    }
}

/// The risk table read by someone who is not a statistician: Sobol estimates beyond [0, 1]
/// (sampling noise) shown at the bound with a note, never negative; its columns aligned;
/// an interval of no successes starting at exactly 0; and a plain "measure next" line that
/// names the input of the largest total index. Example 1's clay at seed 1: the track's
/// DP/W hangs on the cohesion alone (its kφ and n estimates come out just below 0).
#[test]
fn the_risk_table_reads_plainly() {
    let text = include_str!("../../examples/uncertain-clay.toml");
    let (scenario, uncertainty) = parse_scenario_and_uncertainty(text, FileFormat::Toml).unwrap();
    let risk = Risk::new(scenario, &uncertainty).unwrap();
    let options = RiskOptions {
        samples: 20_000,
        ..RiskOptions::new()
    };
    let report = risk.run(&options, None).unwrap();
    let table = report.render_text();
    let track = &report.vehicles[2];
    assert!(
        track.sobol.iter().any(|(_, i)| i.first < 0.0),
        "the case has a negative estimate"
    );
    let part = &table[table.find("Vehicle 'track'").unwrap()..];
    assert!(part.contains("shown at the bound"), "{part}");
    let sobol: Vec<&str> = part
        .lines()
        .skip_while(|l| !l.contains("Sobol index of DP/W"))
        .take(6)
        .collect();
    for line in &sobol {
        assert!(!line.contains('-'), "a negative index is shown: {line}");
    }
    // Each row's first interval opens at the same column.
    let opens: Vec<usize> = sobol[1..].iter().map(|l| l.find('[').unwrap()).collect();
    assert!(opens.windows(2).all(|w| w[0] == w[1]), "{sobol:#?}");
    let most = track
        .sobol
        .iter()
        .max_by(|a, b| a.1.total.total_cmp(&b.1.total))
        .unwrap();
    assert_eq!(most.0, "soil.cohesion");
    assert!(part.contains("Measure next: soil.cohesion ("), "{part}");
    // The light wheeled vehicle never pulls: its interval starts at exactly 0.
    let light = &report.vehicles[0];
    assert_eq!((light.p_go, light.p_go_interval[0]), (0.0, 0.0));
    assert!(table.contains("95 % interval [0, "), "{table}");
}

/// A lognormal cv of 5 (500 %) is warned of, with where its draws lie: for a lognormal of
/// mean m and cv 5, σ² = ln(1 + 25) = 3.258, so the median is m·exp(−σ²/2) = m/√26 =
/// 0.196 m and the 5 % and 95 % quantiles m·exp(−1.629 ∓ 1.645·1.805) = 0.0101 m and 3.82 m.
/// A cv of 0.3 is not warned of, and no run without redraws names any.
#[test]
fn a_lognormal_cv_beyond_one_is_warned_of() {
    let wide = run(
        0.2,
        30.0,
        "\"soil.kphi\" = { dist = \"lognormal\", cv = 5 }",
        RiskOptions {
            samples: 200,
            ..RiskOptions::new()
        },
    );
    assert_eq!(wide.warnings.len(), 1, "{:?}", wide.warnings);
    let warning = &wide.warnings[0];
    for part in [
        "soil.kphi",
        "cv of 5 ",
        "500 %",
        "below 0.196 ",
        "below 0.0101 ",
        "above 3.82 ",
    ] {
        assert!(warning.contains(part), "{part:?} not in {warning}");
    }
    assert!(wide.render_text().contains(&format!("Warning: {warning}")));
    assert_eq!(wide.redrawn, 0);
    let json = serde_json::to_value(&wide).unwrap();
    assert_eq!(json["warnings"][0], warning.as_str());
    assert!(json.get("redrawn_by").is_none());
    let usual = run(
        0.2,
        30.0,
        "\"soil.kphi\" = { dist = \"lognormal\", cv = 0.3 }",
        RiskOptions {
            samples: 200,
            ..RiskOptions::new()
        },
    );
    assert!(usual.warnings.is_empty(), "{:?}", usual.warnings);
    assert!(
        serde_json::to_value(&usual)
            .unwrap()
            .get("warnings")
            .is_none()
    );
}
