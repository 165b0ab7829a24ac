//! BDTM's charts: every SVG parses and draws its curves, every CSV point is the library's
//! own number, and the curves have the physics' shapes.

use std::path::Path;

use bekker_charts::{ChartFile, ChartKind, FORCE_SLIPS, SHEAR_CHARACTERS, chart};
use bekker_files::{FileFormat, parse_scenario};
use bekker_report::{Row, Scenario, evaluate};
use bekker_shear::{ShearCurve, Slip};
use bekker_soil::{Soil, SoilParams};

fn golden() -> Scenario {
    Scenario::spreadsheet().unwrap()
}

fn all(scenario: &Scenario) -> Vec<ChartFile> {
    ChartKind::ALL
        .iter()
        .flat_map(|&k| chart(scenario, k).unwrap())
        .collect()
}

/// The CSV's data rows, split into fields (the header dropped).
fn rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

fn num(s: &str) -> f64 {
    s.parse().unwrap()
}

#[test]
fn all_charts_of_the_golden_case_parse_and_draw_their_curves() {
    let files = all(&golden());
    // dpw-vs-k, two tractive-force charts (one per vehicle), tractive-effort, dp-vs-slip.
    assert_eq!(files.len(), 5);
    let stems: Vec<&str> = files.iter().map(|f| f.stem.as_str()).collect();
    assert_eq!(
        stems,
        [
            "dpw-vs-k",
            "tractive-force-tracked",
            "tractive-force-wheeled",
            "tractive-effort-vs-slip",
            "dp-vs-slip"
        ]
    );
    for file in &files {
        let document =
            roxmltree::Document::parse(&file.svg).unwrap_or_else(|e| panic!("{}: {e}", file.stem));
        let curves = document
            .descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .count();
        assert!(
            curves >= file.chart.series.len(),
            "{}: {curves} polylines",
            file.stem
        );
        let text: String = document.descendants().filter_map(|n| n.text()).collect();
        // Title, both axis titles with their units, and every legend entry.
        assert!(text.contains(&file.chart.title), "{}", file.stem);
        assert!(
            text.contains(&file.chart.x_label) && text.contains(&file.chart.y_label),
            "{}",
            file.stem
        );
        for series in &file.chart.series {
            assert!(
                text.contains(&series.name),
                "{}: legend {}",
                file.stem,
                series.name
            );
        }
        assert!(rows(&file.csv).len() >= 101, "{}", file.stem);
    }
}

/// τ/τmax at shear displacement `j` (in) by Bekker's closed form (eq. 2 to 4), written out
/// here with std's exp and ln: y(j) = exp(α·K1·j) − exp(β·K1·j), α, β = −K2 ± √(K2² − 1),
/// over its peak y(S_m), S_m = ln(β/α) / ((α − β)·K1) (where dy/dj = 0).
fn bekker_normalized(k1: f64, k2: f64, j: f64) -> f64 {
    let r = (k2 * k2 - 1.0).sqrt();
    let (alpha, beta) = (-k2 + r, -k2 - r);
    let y = |j: f64| (alpha * k1 * j).exp() - (beta * k1 * j).exp();
    let s_m = (beta / alpha).ln() / ((alpha - beta) * k1);
    y(j) / y(s_m)
}

#[test]
fn tractive_force_points_are_bekkers_closed_form_and_zero_at_the_front() {
    let scenario = golden();
    let report = evaluate(&scenario).unwrap();
    // The golden soil's K1 = 0.3 /in and K2 = 2: S_m = ln(7 + 4√3)/(2√3·0.3) = 2.5345 in.
    let curve = ShearCurve::new(0.3, 2.0).unwrap();
    assert!((curve.peak_displacement() - 2.534_486_654).abs() < 1e-8);
    for (file, vehicle) in chart(&scenario, ChartKind::TractiveForce)
        .unwrap()
        .iter()
        .zip(&report.vehicles)
    {
        let tau_max = vehicle.rows.get(Row::SoilStrength).unwrap();
        let l = vehicle.footprint.length;
        let data = rows(&file.csv);
        // 101 even samples a curve, and more where it bends.
        assert!(data.len() >= FORCE_SLIPS.len() * 101, "{}", data.len());
        for row in data.iter().step_by(7) {
            let (slip, x, force) = (num(&row[0]), num(&row[1]), num(&row[2]));
            let expected = tau_max * bekker_normalized(0.3, 2.0, slip * x);
            assert!(
                (force - expected).abs() <= 1e-10 * tau_max,
                "{}: slip {slip} x {x}: {force} against {expected}",
                file.stem
            );
        }
        for &slip in &FORCE_SLIPS {
            let along: Vec<(f64, f64)> = data
                .iter()
                .filter(|r| num(&r[0]) == slip)
                .map(|r| (num(&r[1]), num(&r[2])))
                .collect();
            // No displacement at the front of the contact, so no force there.
            assert_eq!(along[0], (0.0, 0.0));
            // The force peaks where S = i·x reaches S_m, when that lies on the contact.
            let x_peak = curve.peak_displacement() / slip;
            if x_peak < l {
                let (x_max, _) = along
                    .iter()
                    .copied()
                    .fold((0.0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
                assert!(
                    (x_max - x_peak).abs() <= l / 100.0,
                    "{} at {slip}: peak at {x_max}, S_m/i = {x_peak}",
                    file.stem
                );
            }
        }
    }
}

#[test]
fn tractive_effort_rises_from_zero_and_matches_the_kernel() {
    let scenario = golden();
    let report = evaluate(&scenario).unwrap();
    let (tau_max, l) = (
        report.vehicles[0].rows.get(Row::SoilStrength).unwrap(),
        report.vehicles[0].footprint.length,
    );
    let file = &chart(&scenario, ChartKind::TractiveEffortVsSlip).unwrap()[0];
    let data = rows(&file.csv);
    for (label, k1, k2) in SHEAR_CHARACTERS {
        let curve = ShearCurve::new(k1, k2).unwrap();
        let points: Vec<(f64, f64)> = data
            .iter()
            .filter(|r| r[0] == label)
            .map(|r| (num(&r[3]), num(&r[4])))
            .collect();
        assert!(points.len() >= 101, "{label}");
        assert!(
            points.windows(2).all(|w| w[0].0 < w[1].0),
            "{label}: in order of slip"
        );
        assert_eq!(points[0], (0.0, 0.0), "{label}: effort at zero slip");
        assert!(
            points[1].1 > 0.0 && points[2].1 > points[1].1,
            "{label}: rises from zero"
        );
        for &(slip, effort) in points.iter().step_by(10) {
            let expected = curve
                .tractive_effort(tau_max, Slip::new(slip).unwrap(), l)
                .unwrap();
            assert!(
                (effort - expected).abs() <= 1e-12 * tau_max,
                "{label} at {slip}"
            );
        }
        assert!(
            file.chart
                .series
                .iter()
                .any(|s| s.name.contains(&format!("K₁ = {k1}"))
                    && s.name.contains(&format!("K₂ = {k2}")))
        );
    }
}

#[test]
fn dp_vs_slip_meets_the_report_at_the_operating_slip() {
    let scenario = golden();
    let report = evaluate(&scenario).unwrap();
    let file = &chart(&scenario, ChartKind::DpVsSlip).unwrap()[0];
    for vehicle in &report.vehicles {
        let at = rows(&file.csv)
            .into_iter()
            .find(|r| r[0] == vehicle.name && num(&r[1]) == 0.2)
            .unwrap();
        let expected = vehicle.rows.get(Row::DrawbarPullTractive).unwrap();
        assert!((num(&at[2]) - expected).abs() <= 1e-9 * expected.abs());
    }
    assert_eq!(file.chart.vertical_marks[0].0, 20.0);
}

#[test]
fn dpw_vs_k_points_are_the_report_of_the_scaled_soil_and_cross_zero() {
    let scenario = golden();
    let file = &chart(&scenario, ChartKind::DpwVsK).unwrap()[0];
    let data = rows(&file.csv);
    let params = scenario.soil.params();
    for row in data.iter().step_by(13) {
        let kphi = num(&row[1]);
        // kc scales with kφ, keeping the scenario's ratio kc/kφ.
        let scale = kphi / params.kphi;
        let soil = Soil::new(SoilParams {
            kc: params.kc * scale,
            kphi,
            ..params
        })
        .unwrap();
        let report = evaluate(&Scenario {
            soil,
            ..scenario.clone()
        })
        .unwrap();
        let vehicle = report.vehicles.iter().find(|v| v.name == row[0]).unwrap();
        assert!((num(&row[2]) - vehicle.rows.get(Row::DpPerWeight).unwrap()).abs() <= 1e-12);
        assert!(
            (num(&row[3]) - vehicle.rows.get(Row::DpTractivePerWeight).unwrap()).abs() <= 1e-12
        );
    }
    // The range shows every vehicle go from NO-GO to GO.
    for name in ["tracked", "wheeled"] {
        let dpw: Vec<f64> = data
            .iter()
            .filter(|r| r[0] == name)
            .map(|r| num(&r[2]))
            .collect();
        assert!(dpw[0] < 0.0 && *dpw.last().unwrap() > 0.0, "{name}");
        assert!(
            dpw.windows(2).all(|w| w[1] >= w[0]),
            "{name}: DP/W grows with the modulus"
        );
    }
    assert_eq!(file.chart.vertical_marks[0].0, 3.0);
}

#[test]
fn si_scenarios_chart_in_si_units() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/spreadsheet-si.toml"),
    )
    .unwrap();
    let scenario = parse_scenario(&text, FileFormat::Toml).unwrap();
    let files = all(&scenario);
    // The chart writes the power as superscripts; the CSV's header keeps the ASCII form.
    assert!(files[0].chart.x_label.contains("N/mⁿ⁺²"));
    assert!(files[0].csv.starts_with("vehicle,kphi [N/m^(n+2)],"));
    assert!(files[1].csv.starts_with("slip,x [m],tractive_force [Pa]"));
    assert!(files[4].chart.y_label.contains("(N)"));
}

#[test]
fn committed_charts_in_docs_are_current() {
    // docs/render-charts.sh writes them; the README shows them.
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/charts");
    for file in all(&golden()) {
        let committed = std::fs::read_to_string(docs.join(format!("{}.svg", file.stem))).unwrap();
        assert!(
            committed == file.svg,
            "docs/charts/{}.svg is stale: run docs/render-charts.sh",
            file.stem
        );
        let csv = std::fs::read_to_string(docs.join(format!("{}.csv", file.stem))).unwrap();
        assert!(csv == file.csv, "docs/charts/{}.csv is stale", file.stem);
    }
}

/// The legend's swatches: the 2-point horizontal polylines in the legend (inside the
/// frame drawn in the legend's own grey, rgb(150,150,150), or, without a frame, in the band
/// below the plot's x axis title), keyed by their stroke colour.
fn legend_swatches(svg: &str, x_label: &str) -> std::collections::BTreeMap<String, usize> {
    let document = roxmltree::Document::parse(svg).unwrap();
    let number = |n: &roxmltree::Node, a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
    let frame = document
        .descendants()
        .find(|n| n.has_tag_name("rect") && n.attribute("stroke") == Some("#969696"))
        .map(|n| {
            let (x, y) = (number(&n, "x"), number(&n, "y"));
            (x, y, x + number(&n, "width"), y + number(&n, "height"))
        });
    // Without a frame the legend is below everything else: below the x axis title.
    let title_y = document
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .find(|n| n.text().is_some_and(|t| t.trim().starts_with(x_label)))
        .map(|n| number(&n, "y"))
        .unwrap();
    let in_legend = |(x, y): (i64, i64)| {
        let (x, y) = (x as f64, y as f64);
        match frame {
            Some((x0, y0, x1, y1)) => x >= x0 && x <= x1 && y >= y0 && y <= y1,
            None => y > title_y,
        }
    };
    let mut swatches = std::collections::BTreeMap::new();
    for node in document
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
    {
        let points: Vec<(i64, i64)> = node
            .attribute("points")
            .unwrap()
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect();
        if points.len() == 2 && points[0].1 == points[1].1 && in_legend(points[0]) {
            *swatches
                .entry(node.attribute("stroke").unwrap().to_owned())
                .or_insert(0) += 1;
        }
    }
    swatches
}

/// The texts of the SVG that read as numbers: the tick labels.
fn tick_labels(svg: &str) -> Vec<String> {
    let document = roxmltree::Document::parse(svg).unwrap();
    document
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(|t| t.trim().to_owned())
        .filter(|t| t.parse::<f64>().is_ok())
        .collect()
}

#[test]
fn every_chart_reads_well() {
    let mut scenarios = vec![golden()];
    for name in [
        "spreadsheet-si.toml",
        "rover-lete-sand.toml",
        "lrv-lunar.toml",
        "example1-clay-vehicles.toml",
    ] {
        let text = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../examples")
                .join(name),
        )
        .unwrap();
        scenarios.push(parse_scenario(&text, FileFormat::Toml).unwrap());
    }
    for scenario in &scenarios {
        for file in all(scenario) {
            let stem = &file.stem;
            // Tick labels are formatted numbers: no float noise, no long digit runs.
            let ticks = tick_labels(&file.svg);
            assert!(ticks.len() >= 6, "{stem}: {ticks:?}");
            for tick in &ticks {
                assert!(
                    tick.len() <= 8 && !tick.contains("000000") && tick != "-0",
                    "{stem}: tick {tick:?}"
                );
            }
            // Every series its own colour, and every swatch drawn as its series is: a dashed
            // series (and the dashed operating-slip marker) has two dashes in the legend.
            // (dpw-vs-k of more than three vehicles: a colour per vehicle, its two curves
            // solid and dashed.)
            let colours: std::collections::BTreeSet<usize> =
                file.chart.series.iter().map(|s| s.colour).collect();
            let vehicles = scenario.vehicles.len();
            assert!(
                colours.len() == file.chart.series.len()
                    || (stem == "dpw-vs-k" && colours.len() == vehicles && vehicles > 3),
                "{stem}"
            );
            assert!(colours.iter().all(|&c| c < 7), "{stem}");
            let swatches = legend_swatches(&file.svg, &file.chart.x_label);
            // (A series without a name is not in the legend: dpw-vs-k of more than three
            // vehicles names its dashed curves once, in the y axis's title.)
            let dashed = file
                .chart
                .series
                .iter()
                .filter(|s| s.style == bekker_charts::SeriesStyle::Dashed && !s.name.is_empty())
                .count()
                + file.chart.vertical_marks.len();
            let solid = file
                .chart
                .series
                .iter()
                .filter(|s| s.style == bekker_charts::SeriesStyle::Line && !s.name.is_empty())
                .count();
            let pieces: usize = swatches.values().sum();
            assert_eq!(pieces, 2 * dashed + solid, "{stem}: {swatches:?}");
            // What the floor cuts off is said; without a floor nothing is cut.
            let lowest = file
                .chart
                .series
                .iter()
                .flat_map(|s| s.points.iter())
                .map(|p| p.1)
                .filter(|y| y.is_finite())
                .fold(f64::INFINITY, f64::min);
            match file.chart.y_floor {
                Some(floor) if lowest < floor => {
                    assert!(file.svg.contains("not drawn (the CSV has them)"), "{stem}")
                }
                _ => assert!(!file.svg.contains("not drawn"), "{stem}"),
            }
            // Drawn at 4x and shown at 1x, so that the curves are smooth zoomed in.
            assert!(file.svg.contains("viewBox=\"0 0 "), "{stem}");
        }
    }
}

#[test]
fn the_charts_of_the_issue_reads() {
    let files = all(&golden());
    let by_stem = |stem: &str| files.iter().find(|f| f.stem == stem).unwrap();
    // dpw-vs-k: a zero tick on the y axis, the data reach below the floor of -1 and the
    // legend says so; the modulus ratio is a length in the file's units.
    let dpw = by_stem("dpw-vs-k");
    assert!(tick_labels(&dpw.svg).contains(&"0".to_owned()));
    assert!(
        dpw.chart.x_label.contains("kc/kφ = 6.667 in"),
        "{}",
        dpw.chart.x_label
    );
    let si = parse_scenario(
        &std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/spreadsheet-si.toml"),
        )
        .unwrap(),
        FileFormat::Toml,
    )
    .unwrap();
    let si_dpw = chart(&si, ChartKind::DpwVsK).unwrap().remove(0);
    // 6.667 in = 0.1693 m, and the ticks of kφ in N/m^2.9 in millions (the golden kφ of
    // 3 lb/in^2.9 is 3 · 4.448 N / 0.0254^2.9 m^2.9 = 566,400 N/m^2.9, and the axis runs to
    // twice that, 1.13·10^6, whose power of ten in steps of 3 is 6): plain numbers, the factor
    // in the axis title.
    assert!(si_dpw.chart.x_label.contains("kc/kφ = 0.1693 m"));
    assert!(
        si_dpw.svg.contains("(values ×10⁶)"),
        "{}",
        si_dpw.chart.x_label
    );
    assert!(!tick_labels(&si_dpw.svg).iter().any(|t| t.contains('e')));
    // tractive-force: the title names the running gear, not the kind twice.
    let force = by_stem("tractive-force-tracked");
    assert!(
        force.chart.title.ends_with("tracked (2 tracks, 3 × 25 in)"),
        "{}",
        force.chart.title
    );
    let wheeled = by_stem("tractive-force-wheeled");
    assert!(
        wheeled
            .chart
            .title
            .ends_with("wheeled (2 axles, 4 × 6 in prints)")
    );
    // tractive-effort-vs-slip: curve A rises to its peak within the first few % of slip,
    // and is sampled there (ten points or more below 1 %).
    let effort = by_stem("tractive-effort-vs-slip");
    let a = &effort.chart.series[0];
    assert!(a.points.iter().filter(|p| p.0 > 0.0 && p.0 < 1.0).count() >= 10);
    // dp-vs-slip: a plain y label.
    assert_eq!(by_stem("dp-vs-slip").chart.y_label, "drawbar pull (lb)");
}

/// A vehicle may be named anything: a name of 70,000 characters or one with control
/// characters still gives well-formed SVG (XML forbids most control characters, so they
/// must be left out or escaped).
#[test]
fn any_name_charts_as_well_formed_svg() {
    for name in ["n".repeat(70_000), "esc\u{1b}[31m and cr\r".to_owned()] {
        let mut scenario = golden();
        scenario.vehicles.truncate(1);
        let track = scenario.vehicles[0].clone();
        scenario.vehicles[0] = bekker_vehicle::Vehicle::track(
            name.as_str(),
            bekker_vehicle::TrackSpec {
                width: 3.0,
                length: 25.0,
                count: 2,
                weight: track.weight(),
                grouser_height: 0.0,
            },
        )
        .unwrap();
        for file in chart(&scenario, ChartKind::TractiveForce).unwrap() {
            roxmltree::Document::parse(&file.svg).unwrap();
        }
    }
}
