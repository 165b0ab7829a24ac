//! Charts as report figures: one size for every chart, type that survives a 16 cm column, a
//! legend that hides no curve, the P(GO) = 0.9 line, and the PNG drawn with the bundled font.

use std::path::Path;
use std::sync::atomic::AtomicU64;

use bekker_charts::{
    ChartError, ChartFile, ChartKind, FigureSize, LineChart, Series, SeriesStyle, chart, fit_chart,
    risk_charts, risk_grid_chart,
};
use bekker_files::{
    FileFormat, FitKind, fit_measurements, parse_scenario, parse_scenario_and_uncertainty,
};
use bekker_report::{Scenario, UnitSystem};
use bekker_study::{Axis, Risk, RiskOptions};

fn example(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../examples")
            .join(name),
    )
    .unwrap()
}

/// Every chart the crate draws for the examples: the golden case's, four example
/// scenarios', a risk analysis's (histograms and Sobol bars), a risk grid's and the three
/// fits'.
fn every_chart() -> Vec<(String, LineChart, String)> {
    let mut scenarios = vec![Scenario::spreadsheet().unwrap()];
    for name in [
        "spreadsheet-si.toml",
        "rover-lete-sand.toml",
        "lrv-lunar.toml",
        "example1-clay-vehicles.toml",
    ] {
        scenarios.push(parse_scenario(&example(name), FileFormat::Toml).unwrap());
    }
    let mut out: Vec<(String, LineChart, String)> = Vec::new();
    let mut keep = |files: Vec<ChartFile>| {
        for f in files {
            out.push((f.stem, f.chart, f.svg));
        }
    };
    for scenario in &scenarios {
        for kind in ChartKind::ALL {
            keep(chart(scenario, kind).unwrap());
        }
    }
    let (scenario, uncertainty) =
        parse_scenario_and_uncertainty(&example("uncertain-clay.toml"), FileFormat::Toml).unwrap();
    let units = scenario.units;
    let risk = Risk::new(scenario, &uncertainty).unwrap();
    let options = RiskOptions {
        samples: 2000,
        seed: 1,
        sobol: true,
        target_width: None,
        max_redraws: None,
    };
    keep(risk_charts(&risk.run(&options, None).unwrap()).unwrap());
    let axes = [Axis::parse("vehicle.weight=400..1600:5").unwrap()];
    let options = RiskOptions {
        sobol: false,
        ..options
    };
    let grid = risk
        .run_grid(&axes, &options, None, &AtomicU64::new(0))
        .unwrap();
    keep(vec![risk_grid_chart(&grid, &axes, units).unwrap()]);
    for (kind, file) in [
        (FitKind::Bevameter, "plates.csv"),
        (FitKind::MohrCoulomb, "shear-box.csv"),
        (FitKind::Shear, "shear-curve.csv"),
    ] {
        let fit = fit_measurements(
            kind,
            &example(&format!("measurements/{file}")),
            UnitSystem::Imperial,
        )
        .unwrap();
        let chart = fit_chart(&fit);
        let svg = chart.to_svg().unwrap();
        out.push((format!("fit-{file}"), chart, svg));
    }
    out
}

/// The SVG's shown width and height and its viewBox's width.
fn sizes(document: &roxmltree::Document) -> (f64, f64, f64) {
    let root = document.root_element();
    let number = |a: &str| root.attribute(a).unwrap().parse::<f64>().unwrap();
    let view: Vec<f64> = root
        .attribute("viewBox")
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    (number("width"), number("height"), view[2])
}

/// Each text's font size as shown, in shown pixels: its font-size (in the viewBox's units)
/// times the shown width over the viewBox's width, as a browser shows it.
fn shown_fonts(svg: &str) -> Vec<(String, f64)> {
    let document = roxmltree::Document::parse(svg).unwrap();
    let (width, _, view) = sizes(&document);
    document
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter(|n| n.text().is_some_and(|t| !t.trim().is_empty()))
        .map(|n| {
            let size: f64 = n.attribute("font-size").unwrap().parse().unwrap();
            (n.text().unwrap().trim().to_owned(), size * width / view)
        })
        .collect()
}

#[test]
fn every_chart_is_one_size_with_type_for_a_column() {
    for (stem, _, svg) in every_chart() {
        let document = roxmltree::Document::parse(&svg).unwrap();
        // 960 x 600 shown, drawn at 4x: the viewBox is 3840 x 2400.
        assert_eq!(sizes(&document), (960.0, 600.0, 3840.0), "{stem}");
        let fonts = shown_fonts(&svg);
        // The smallest text 18 shown px at 960 wide (1.875 % of the width, 8.4 pt in a 16 cm
        // column): at 600 px on a page that is 18 · 600 / 960 = 11.25 px, above the page's
        // 11 px. 1e-9 allows for plotters' font size written as size / 1.24 in floating point.
        for (text, size) in &fonts {
            assert!(*size >= 18.0 - 1e-9, "{stem}: {text:?} at {size} px");
        }
        // The title (the first text) is 22 px.
        assert!((fonts[0].1 - 22.0).abs() < 1e-9, "{stem}: {:?}", fonts[0]);
        // Every font is the bundled one first.
        assert!(
            document
                .descendants()
                .filter(|n| n.has_tag_name("text"))
                .all(|n| n.attribute("font-family") == Some("DejaVu Sans, sans-serif")),
            "{stem}"
        );
    }
}

#[test]
fn another_size_scales_the_picture_and_keeps_the_type_in_proportion() {
    let file = chart(&Scenario::spreadsheet().unwrap(), ChartKind::DpVsSlip)
        .unwrap()
        .remove(0);
    // Twice the default both ways: the type scale is 2, so every text is twice the size and
    // the same share of the width (a tick label 36 of 1920 px).
    let big = file
        .chart
        .to_svg_sized(FigureSize::new(1920, 1200).unwrap())
        .unwrap();
    let document = roxmltree::Document::parse(&big).unwrap();
    assert_eq!(sizes(&document), (1920.0, 1200.0, 7680.0));
    let (small, large) = (shown_fonts(&file.svg), shown_fonts(&big));
    assert_eq!(small.len(), large.len());
    for ((text, a), (_, b)) in small.iter().zip(&large) {
        assert!((b - 2.0 * a).abs() < 1e-9, "{text}: {a} and {b}");
    }
    // A wider figure of the same height keeps the default's type (the scale is the smaller
    // ratio, 600/600), so the text fits its height.
    let wide = file
        .chart
        .to_svg_sized(FigureSize::new(1600, 600).unwrap())
        .unwrap();
    let smallest = shown_fonts(&wide)
        .iter()
        .map(|t| t.1)
        .fold(f64::INFINITY, f64::min);
    assert!((smallest - 18.0).abs() < 1e-9, "{smallest}");
}

#[test]
fn a_size_outside_its_ranges_is_refused_with_them() {
    // The ranges' ends are allowed, one pixel beyond is not.
    for (w, h) in [(480, 300), (3840, 2400), (960, 600)] {
        assert_eq!(
            FigureSize::new(w, h).unwrap().to_string(),
            format!("{w}x{h}")
        );
    }
    for (w, h) in [(479, 600), (3841, 600), (960, 299), (960, 2401), (0, 0)] {
        let e = FigureSize::new(w, h).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "{w}x{h}: a chart's size is WIDTHxHEIGHT in shown pixels, the width 480 to 3840 and the height 300 to 2400 (the default is 960x600)"
            )
        );
    }
    assert_eq!(
        FigureSize::parse("1200X750").unwrap(),
        FigureSize::new(1200, 750).unwrap()
    );
    assert_eq!(
        FigureSize::parse(" 800×500 ").unwrap(),
        FigureSize::new(800, 500).unwrap()
    );
    for text in [
        "960",
        "x600",
        "960x",
        "-960x600",
        "960x600x2",
        "1e3x600",
        "wide",
    ] {
        assert!(
            matches!(FigureSize::parse(text), Err(ChartError::Size { asked }) if asked == text),
            "{text}"
        );
    }
}

/// A polyline's points in drawn pixels.
type Curve = Vec<(f64, f64)>;

/// The polylines of an SVG with more than two points (the curves; the legend's swatches and
/// the dashes have two) and the legend's frame, the rectangle drawn in its own grey.
fn curves_and_frame(svg: &str) -> (Vec<Curve>, Option<[f64; 4]>) {
    let document = roxmltree::Document::parse(svg).unwrap();
    let curves = document
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            n.attribute("points")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect::<Curve>()
        })
        .filter(|points| points.len() > 2)
        .collect();
    let frame = document
        .descendants()
        .find(|n| n.has_tag_name("rect") && n.attribute("stroke") == Some("#969696"))
        .map(|n| {
            let number = |a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
            let (x, y) = (number("x"), number("y"));
            [x, y, x + number("width"), y + number("height")]
        });
    (curves, frame)
}

#[test]
fn a_legend_inside_the_plot_covers_no_point_of_a_curve() {
    let mut inside = 0;
    for (stem, _, svg) in every_chart() {
        let (curves, frame) = curves_and_frame(&svg);
        let Some([x0, y0, x1, y1]) = frame else {
            continue;
        };
        inside += 1;
        for point in curves.iter().flatten() {
            assert!(
                !(point.0 >= x0 && point.0 <= x1 && point.1 >= y0 && point.1 <= y1),
                "{stem}: the legend [{x0}, {y0}, {x1}, {y1}] covers {point:?}"
            );
        }
    }
    // Most charts find a free corner (the others, where every corner has a curve, put the
    // legend below the plot): the rule is not "always below".
    assert!(inside >= 10, "{inside} legends inside");
}

#[test]
fn coinciding_curves_are_said_so() {
    // The golden wheeled vehicle's DP/W and DP_tractive/W differ by at most 5.1e-4 of the
    // weight (the CSV's two columns, below), less than a thousandth of the plotted band (DP/W
    // from −1 to 0.6): drawn both, the dashed one named as lying on the other.
    let file = chart(&Scenario::spreadsheet().unwrap(), ChartKind::DpwVsK)
        .unwrap()
        .remove(0);
    let gap = file
        .csv
        .lines()
        .skip(1)
        .filter(|l| l.starts_with("wheeled,"))
        .map(|l| {
            let f: Vec<f64> = l.split(',').skip(2).map(|v| v.parse().unwrap()).collect();
            (f[0] - f[1]).abs()
        })
        .fold(0.0, f64::max);
    assert!(gap > 1e-4 && gap < 1.6e-3, "{gap}");
    let names: Vec<String> = roxmltree::Document::parse(&file.svg)
        .unwrap()
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_owned()))
        .collect();
    assert!(
        names.contains(&"wheeled DP_tractive/W (≈ DP/W, Δ ≤ 5.145×10⁻⁴)".to_owned()),
        "{names:?}"
    );
    // The tracked vehicle's curves are apart (DP_tractive/W is the lower by 0.02 and more):
    // plain names.
    assert!(
        names.contains(&"tracked DP_tractive/W".to_owned()),
        "{names:?}"
    );
}

#[test]
fn curves_drawn_over_another_are_named_with_it() {
    // Example 1's vehicles: 'four-3x6' and 'six-3x4' have the same drawbar pull at every slip
    // (the CSV's columns, compared here, agree to 1e-9): the later one, drawn over the
    // other, says so in the legend, and the others name no other.
    let scenario =
        parse_scenario(&example("example1-clay-vehicles.toml"), FileFormat::Toml).unwrap();
    let file = chart(&scenario, ChartKind::DpVsSlip).unwrap().remove(0);
    let column = |vehicle: &str| -> Vec<f64> {
        file.csv
            .lines()
            .skip(1)
            .filter(|l| l.starts_with(&format!("{vehicle},")))
            .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
            .collect()
    };
    let (a, b) = (column("four-3x6"), column("six-3x4"));
    let largest = a.iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert!(a.len() >= 101 && a.len() == b.len());
    assert!(
        a.iter()
            .zip(&b)
            .all(|(x, y)| (x - y).abs() <= 1e-9 * largest)
    );
    let svg_texts: Vec<String> = roxmltree::Document::parse(&file.svg)
        .unwrap()
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_owned()))
        .collect();
    assert!(
        svg_texts.contains(&"six-3x4 (= four-3x6)".to_owned()),
        "{svg_texts:?}"
    );
    assert!(svg_texts.contains(&"four-3x6".to_owned()));
    assert_eq!(
        svg_texts
            .iter()
            .filter(|t| t.contains("(=") || t.contains("(≈"))
            .count(),
        1
    );
}

#[test]
fn risk_p_go_draws_the_line_it_is_read_at() {
    let (name, chart, svg) = every_chart()
        .into_iter()
        .find(|c| c.0 == "risk-p-go")
        .unwrap();
    assert_eq!(
        chart.horizontal_marks,
        vec![(0.9, "P(GO) = 0.9".to_owned())],
        "{name}"
    );
    // The legend names it, and its dashes are drawn: two-point horizontal polylines at one
    // y, in the marks' grey, across the plot.
    let document = roxmltree::Document::parse(&svg).unwrap();
    assert!(
        document
            .descendants()
            .any(|n| n.has_tag_name("text") && n.text().is_some_and(|t| t.trim() == "P(GO) = 0.9"))
    );
    let mut dash_rows = std::collections::BTreeMap::new();
    for n in document
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some("#6E6E6E"))
    {
        let points: Vec<&str> = n.attribute("points").unwrap().split_whitespace().collect();
        let y: Vec<&str> = points
            .iter()
            .map(|p| p.split(',').nth(1).unwrap())
            .collect();
        if points.len() == 2 && y[0] == y[1] {
            *dash_rows.entry(y[0].to_owned()).or_insert(0) += 1;
        }
    }
    // Many dashes in one row (the line), and two in another (the legend's swatch).
    assert!(dash_rows.values().any(|&n| n > 20), "{dash_rows:?}");
}

#[test]
fn the_png_is_twice_the_size_and_drawn_with_the_bundled_font() {
    let file = chart(&Scenario::spreadsheet().unwrap(), ChartKind::DpVsSlip)
        .unwrap()
        .remove(0);
    let png = file.chart.to_png(FigureSize::DEFAULT).unwrap();
    // The PNG signature, and the IHDR chunk's width and height (bytes 16 to 23, big-endian).
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let be = |i: usize| u32::from_be_bytes(png[i..i + 4].try_into().unwrap());
    assert_eq!((be(16), be(20)), (1920, 1200));
    // The same bytes every time.
    assert_eq!(png, file.chart.to_png(FigureSize::DEFAULT).unwrap());
    // The title's band (the top 56 pixels, above the plot) holds nothing but the title: dark
    // pixels there are its glyphs, which the bundled font alone can draw (no system font is
    // loaded).
    let picture = resvg::tiny_skia::Pixmap::decode_png(&png).unwrap();
    let dark = picture
        .pixels()
        .iter()
        .take(1920 * 56)
        .filter(|p| p.red() < 128 && p.green() < 128 && p.blue() < 128)
        .count();
    assert!(dark > 2000, "{dark} dark pixels in the title's band");
    // A chart without a title has none there.
    let untitled = LineChart {
        title: String::new(),
        ..file.chart.clone()
    };
    let blank =
        resvg::tiny_skia::Pixmap::decode_png(&untitled.to_png(FigureSize::DEFAULT).unwrap())
            .unwrap();
    let dark = blank
        .pixels()
        .iter()
        .take(1920 * 40)
        .filter(|p| p.red() < 128)
        .count();
    assert_eq!(dark, 0);
}

#[test]
fn a_legend_with_no_free_corner_goes_below_within_the_size() {
    // A line along every edge of the plot: every corner has points of it, so the legend
    // goes below the plot, and the figure keeps its size.
    let around = vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0)];
    let chart = LineChart {
        title: "around".to_owned(),
        x_label: "x".to_owned(),
        y_label: "y".to_owned(),
        series: vec![Series {
            name: "the square".to_owned(),
            points: around,
            style: SeriesStyle::Line,
            colour: 0,
        }],
        vertical_marks: Vec::new(),
        horizontal_marks: Vec::new(),
        shade_below_zero: None,
        y_floor: None,
        x_names: Vec::new(),
    };
    let svg = chart.to_svg().unwrap();
    let (_, frame) = curves_and_frame(&svg);
    assert!(frame.is_none());
    let document = roxmltree::Document::parse(&svg).unwrap();
    assert_eq!(sizes(&document), (960.0, 600.0, 3840.0));
    // The legend's text is below the x axis title.
    let y_of = |text: &str| {
        document
            .descendants()
            .find(|n| n.has_tag_name("text") && n.text().is_some_and(|t| t.trim() == text))
            .and_then(|n| n.attribute("y"))
            .unwrap()
            .parse::<f64>()
            .unwrap()
    };
    assert!(y_of("the square") > y_of("x"));
    assert!(y_of("the square") < 2400.0);
}
