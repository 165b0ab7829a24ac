//! The `bdtm` binary as a user runs it: outputs, exit codes and messages for bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use bekker_report::{Scenario, evaluate};

fn bdtm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bdtm"))
        .args(args)
        .output()
        .expect("the bdtm binary runs")
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(name)
}

/// A fresh path in a per-process scratch folder.
fn scratch(name: &str) -> PathBuf {
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!("bdtm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(format!("{}-{name}", COUNT.fetch_add(1, Ordering::Relaxed)))
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn no_arguments_print_the_golden_table() {
    let out = bdtm(&[]);
    assert_eq!(out.status.code(), Some(0));
    let expected = evaluate(&Scenario::spreadsheet().unwrap())
        .unwrap()
        .render_text();
    assert_eq!(text(&out.stdout), expected);
}

#[test]
fn run_of_the_example_equals_plain_bdtm_in_json() {
    let plain = bdtm(&["--format", "json"]);
    let example = example("spreadsheet.toml");
    let run = bdtm(&["run", example.to_str().unwrap(), "--format", "json"]);
    assert_eq!(plain.status.code(), Some(0));
    assert_eq!(run.status.code(), Some(0));
    assert_eq!(text(&plain.stdout), text(&run.stdout));
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let expected =
        serde_json::to_value(evaluate(&Scenario::spreadsheet().unwrap()).unwrap()).unwrap();
    assert_eq!(json, expected);
}

#[test]
fn every_format_runs_and_output_files_are_written_whole() {
    let example = example("spreadsheet-si.toml");
    for format in ["table", "markdown", "json", "csv"] {
        let out = bdtm(&["run", example.to_str().unwrap(), "--format", format]);
        assert_eq!(out.status.code(), Some(0), "{format}");
        let stdout = text(&out.stdout);
        assert!(
            !stdout.contains("NaN") && !stdout.contains("inf"),
            "{format}"
        );
    }
    let target = scratch("report.csv");
    let out = bdtm(&[
        "run",
        example.to_str().unwrap(),
        "--format",
        "csv",
        "--output",
        target.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stdout.is_empty());
    let written = std::fs::read_to_string(&target).unwrap();
    assert!(written.starts_with("vehicle,kind,row,value,unit\n"));
    // No temporary file is left beside it.
    let leftovers: Vec<_> = std::fs::read_dir(target.parent().unwrap())
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn io_errors_exit_1() {
    let out = bdtm(&["run", "/nonexistent/scenario.toml"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("cannot read /nonexistent/scenario.toml"));
    let example = example("spreadsheet.toml");
    let out = bdtm(&[
        "run",
        example.to_str().unwrap(),
        "--output",
        "/nonexistent/dir/out.txt",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("cannot write /nonexistent/dir/out.txt"));
}

#[test]
fn help_shows_worked_examples() {
    for args in [
        &["--help"][..],
        &["run", "--help"],
        &["soils", "--help"],
        &["chart", "--help"],
        &["fit", "--help"],
        &["sweep", "--help"],
    ] {
        let out = bdtm(args);
        assert_eq!(out.status.code(), Some(0));
        let help = text(&out.stdout);
        assert!(help.contains("Example"), "{args:?}: {help}");
        assert!(help.contains("bdtm "), "{args:?}");
    }
}

#[test]
fn soils_lists_the_catalogue_with_units_and_sources() {
    let out = bdtm(&["soils"]);
    assert_eq!(out.status.code(), Some(0));
    let listing = text(&out.stdout);
    for name in [
        "dry-sand-lll",
        "sandy-loam-lll",
        "clayey-soil-thailand",
        "sandy-loam-michigan",
        "snow-us",
        "lete-sand",
    ] {
        assert!(listing.contains(name), "{name}");
    }
    assert!(listing.contains("kN/m^(n+1)") && listing.contains("lb/in^(n+1)"));
    assert!(listing.contains("Wong"));
}

#[test]
fn bad_arguments_exit_2() {
    let out = bdtm(&["--format", "pdf"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("pdf") && stderr.contains("table"),
        "{stderr}"
    );
}

/// The golden scenario with `find` (which must occur once) replaced by `replace`.
fn mutated(find: &str, replace: &str) -> String {
    let base = std::fs::read_to_string(example("spreadsheet.toml")).unwrap();
    assert_eq!(base.matches(find).count(), 1, "`{find}` must occur once");
    base.replace(find, replace)
}

fn si_mutated(find: &str, replace: &str) -> String {
    let base = std::fs::read_to_string(example("spreadsheet-si.toml")).unwrap();
    assert_eq!(base.matches(find).count(), 1, "`{find}` must occur once");
    base.replace(find, replace)
}

#[test]
fn malformed_scenarios_exit_2_naming_the_field_and_range() {
    // (file contents, the field's path in the file, the allowed range or fix the message gives)
    let track_width = "width = 3                     # in, one track";
    let cases: Vec<(Vec<u8>, &str, &str)> = vec![
        (mutated("n = 0.9\n", "").into(), "soil.n is missing", "(0, inf)"),
        (mutated("kc = 20 ", "kc = \"20\" ").into(), "soil.kc", "expected a number, found a string"),
        (mutated(track_width, "width = -3").into(), "vehicle[0] (\"tracked\").width = -3", "allowed (0, inf) in"),
        (mutated("n = 0.9\n", "n = 0\n").into(), "soil.n = 0", "allowed (0, inf)"),
        (mutated("n = 0.9\n", "n = -1\n").into(), "soil.n = -1", "allowed (0, inf)"),
        (mutated("friction_angle_deg = 30", "friction_angle_deg = 90").into(), "soil.friction_angle_deg = 90", "[0, 90) deg"),
        (mutated("k2 = 2.0", "k2 = 0.5").into(), "soil.k2 = 0.5", "[1, 1e12]"),
        (mutated("slip = 0.2", "slip = 1.5").into(), "operating.slip = 1.5", "[0, 1]"),
        (mutated("slip = 0.2", "slip = -0.1").into(), "operating.slip = -0.1", "[0, 1]"),
        (mutated("x = 9 ", "x = 30 ").into(), "operating.x = 30", "[0, 25] in"),
        (mutated("x = 12 ", "x = 13 ").into(), "vehicle[1] (\"wheeled\").x = 13", "[0, 12] in"),
        (mutated("cohesion = 0.2", "catalogue = \"dry-sand\"\ncohesion = 0.2").into(), "soil.catalogue", "did you mean \"dry-sand-lll\""),
        (mutated("friction_angle_deg = 30", "friction_angle = 30").into(), "soil.friction_angle", "did you mean friction_angle_deg"),
        (Vec::new(), "units is missing", "\"imperial\""),
        (vec![0xff, 0xfe, 0x00, 0x9c, 0x13, 0x37], "not UTF-8", "TOML or JSON"),
        (mutated("[operating]", "[operating").into(), "TOML syntax error", "line"),
        (mutated("units = \"imperial\"", "units = \"metric\"").into(), "units = \"metric\"", "\"si\""),
        (mutated("kind = \"track\"", "kind = \"tank\"").into(), "vehicle[0] (\"tracked\").kind = \"tank\"", "allowed \"track\" or \"wheeled\""),
        (mutated("count = 2", "count = 0").into(), "vehicle[0] (\"tracked\").count = 0", "a whole number >= 1"),
        (mutated("axles = 2\n", "").into(), "vehicle[1] (\"wheeled\").axles is missing", "a whole number >= 1"),
        (mutated("transmission = \"automatic\"\n\n[[vehicle]]", "transmission = \"cvt\"\n\n[[vehicle]]").into(), "vehicle[0] (\"tracked\").wes.transmission = \"cvt\"", "\"automatic\" or \"manual\""),
        (mutated("weight = 900                  # lb\nwidth = 3 ", "weight = 0\nwidth = 3 ").into(), "vehicle[0] (\"tracked\").weight = 0", "(0, inf) lb"),
        (mutated("cohesion = 0.2", "cohesion = -0.2").into(), "soil.cohesion = -0.2", "[0, inf) psi"),
        (si_mutated("width = 0.0762 ", "width = -0.0762 ").into(), "vehicle[0] (\"tracked\").width = -0.0762", "(0, inf) m"),
        (mutated("kc = 20 ", "kc = 0 ").replace("kphi = 3 ", "kphi = 0 ").into(), "soil", "at least one must be > 0"),
        (mutated("n = 0.9\n", "n = nan\n").into(), "soil.n = NaN", "a finite number"),
        (mutated("shoe_area = 12", "radius = 12").into(), "vehicle[0] (\"tracked\").wes.radius", "use shoe_area"),
        (mutated("grouser_height = 2            # in\n[vehicle.wes]\nbogies", "grouser_height = -1\n[vehicle.wes]\nbogies").into(), "vehicle[0] (\"tracked\").grouser_height = -1", "[0, inf) in"),
        (mutated("name = \"wheeled\"", "name = \"tracked\"").into(), "vehicle[1].name", "names must be unique"),
        (mutated("bogies = 0", "bogies = 1.5").into(), "vehicle[0] (\"tracked\").wes.bogies = 1.5", "a whole number >= 0"),
        (mutated("chains = false", "chains = \"no\"").into(), "vehicle[1] (\"wheeled\").wes.chains", "expected true or false"),
        (mutated("k2 = 2.0\n", "").into(), "soil.k2 is missing", "[1, 1e12]"),
        (mutated("count = 2", "axles = 2").into(), "vehicle[0] (\"tracked\").axles", "use count"),
        (mutated("[soil]", "[ground]").into(), "ground is not a known key", "the keys here are units, soil, operating, vehicle"),
        (b"units = \"imperial\"\nvehicle = []\n[soil]\ncatalogue = \"snow-us\"\n[operating]\nslip = 0.1\n".to_vec(), "vehicle", "at least one [[vehicle]]"),
        (b"units = \"imperial\"\n[soil]\ncatalogue = \"snow-us\"\n[operating]\nslip = 0.1\n[[vehicle]]\nname = \"t\"\nkind = \"track\"\nweight = 900\nwidth = 3\nlength = 25\n".to_vec(), "operating.x is missing", "[0, inf) in"),
    ];
    assert!(cases.len() >= 25);
    for (contents, path, allowed) in cases {
        let file = scratch("scenario.toml");
        std::fs::write(&file, &contents).unwrap();
        let out = bdtm(&["run", file.to_str().unwrap()]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{path}: {stderr}");
        assert!(out.stdout.is_empty(), "{path}: printed a report");
        assert!(stderr.contains(path), "expected `{path}` in: {stderr}");
        assert!(
            stderr.contains(allowed),
            "expected `{allowed}` in: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    // A JSON file that is not JSON.
    let file = scratch("scenario.json");
    std::fs::write(&file, "{ units: imperial").unwrap();
    let out = bdtm(&["run", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("JSON syntax error"));
}

#[test]
fn values_too_extreme_for_f64_are_an_error_naming_the_vehicle_and_row() {
    // n = 0.001 raises the pressure ratio 6/0.001 to the power 1000.
    let contents = mutated("kc = 20 ", "kc = 0 ")
        .replace("n = 0.9\n", "n = 0.001\n")
        .replace("kphi = 3 ", "kphi = 0.001 ");
    let file = scratch("overflow.toml");
    std::fs::write(&file, contents).unwrap();
    let out = bdtm(&["run", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("vehicle 'tracked'") && stderr.contains("overflows f64"),
        "{stderr}"
    );
}

#[test]
fn chart_all_writes_every_svg_with_its_csv() {
    let out = scratch("charts");
    let result = bdtm(&["chart", "all", "--out", out.to_str().unwrap()]);
    assert_eq!(result.status.code(), Some(0), "{}", text(&result.stderr));
    let mut svgs = 0;
    for entry in std::fs::read_dir(&out).unwrap().flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|e| e == "svg") {
            svgs += 1;
            assert!(
                path.with_extension("csv").is_file(),
                "{} has no CSV",
                path.display()
            );
        }
    }
    assert!(svgs >= 5, "{svgs} SVG files");
    let example = example("spreadsheet-si.toml");
    let result = bdtm(&[
        "chart",
        "dp-vs-slip",
        example.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(result.status.code(), Some(0));
    let bad = bdtm(&["chart", "pie"]);
    assert_eq!(bad.status.code(), Some(2));
}

fn measurements(name: &str) -> String {
    example(&format!("measurements/{name}"))
        .to_str()
        .unwrap()
        .to_owned()
}

#[test]
fn fits_go_straight_into_a_scenario() {
    // The README's recipe: three fits' [soil] parts under one [soil] header, then their
    // [uncertainty] parts under one [uncertainty] header, then the rest.
    let mut soil = String::from("units = \"imperial\"\n[soil]\n");
    let mut uncertainty = String::from("[uncertainty]\n");
    for (kind, file) in [
        ("bevameter", "plates.csv"),
        ("mohr-coulomb", "shear-box.csv"),
        ("shear", "shear-curve.csv"),
    ] {
        let out = bdtm(&["fit", kind, &measurements(file), "--format", "toml"]);
        assert_eq!(out.status.code(), Some(0), "{kind}: {}", text(&out.stderr));
        let fragment = text(&out.stdout);
        assert!(fragment.contains("[soil]"));
        let table: toml::Table = fragment.parse().unwrap();
        assert!(table["soil"].as_table().unwrap().len() >= 2);
        let (soil_part, uncertainty_part) = fragment.split_once("[uncertainty]\n").unwrap();
        soil.extend(
            soil_part
                .lines()
                .filter(|l| *l != "[soil]")
                .map(|l| format!("{l}\n")),
        );
        uncertainty.push_str(uncertainty_part);
    }
    let mut scenario = soil + &uncertainty;
    scenario.push_str("[operating]\nslip = 0.2\nx = 9\n[[vehicle]]\nname = \"t\"\nkind = \"track\"\nweight = 900\nwidth = 3\nlength = 25\n");
    let file = scratch("fitted.toml");
    std::fs::write(&file, &scenario).unwrap();
    let out = bdtm(&["run", file.to_str().unwrap(), "--format", "json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}\n{scenario}",
        text(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // The fitted soil is the spreadsheet's within the noise: the track's DP near 525.5 lb.
    let dp = json["vehicles"][0]["rows"]["drawbar_pull"]
        .as_f64()
        .unwrap();
    assert!((dp - 525.5).abs() < 10.0, "{dp}");
}

#[test]
fn fit_json_uses_scenario_field_names_and_charts_parse() {
    let chart = scratch("fit.svg");
    let out = bdtm(&[
        "fit",
        "shear",
        &measurements("shear-curve.csv"),
        "--format",
        "json",
        "--chart",
        chart.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["k1", "k2", "shear_modulus_k"] {
        assert!(json[key].as_f64().is_some(), "{key}");
    }
    assert!(json["std_errors"]["k1"].as_f64().unwrap() > 0.0);
    let svg = std::fs::read_to_string(&chart).unwrap();
    assert!(roxmltree::Document::parse(&svg).is_ok());
    let table = bdtm(&["fit", "bevameter", &measurements("plates.csv")]);
    let shown = text(&table.stdout);
    assert!(shown.contains("kc") && shown.contains("std error") && shown.contains("R^2"));
}

#[test]
fn ill_posed_measurements_exit_2_with_a_reason() {
    let cases: [(&str, &str, &str); 9] = [
        (
            "bevameter",
            "plate_width,sinkage,pressure\n3,0.5,4\n3,1,7\n3,2,13\n",
            "one plate width",
        ),
        (
            "bevameter",
            "plate_width,sinkage,pressure\n2,0.5,4\n4,0,7\n4,2,13\n",
            "line 3: sinkage = 0 is out of range: allowed (0, inf)",
        ),
        (
            "bevameter",
            "plate_width,sinkage,pressure\n2,0.5,4\n4,1,7\n",
            "2 points cannot determine 3 parameters",
        ),
        (
            "mohr-coulomb",
            "normal_pressure,shear_strength\n1,NaN\n2,1.3\n",
            "line 2: shear_strength = NaN is out of range: allowed a finite number",
        ),
        (
            "mohr-coulomb",
            "normal_pressure,shear_strength\n2,1\n2,1\n2,1\n",
            "same normal pressure",
        ),
        (
            "mohr-coulomb",
            "normal_pressure,shear_strength\n1,-1\n2,1.3\n",
            "line 2: shear_strength = -1 is out of range: allowed [0, inf)",
        ),
        ("shear", "", "the file is empty"),
        (
            "shear",
            "displacement,stress\n1,2\n",
            "no column `shear_stress`",
        ),
        (
            "shear",
            "displacement,shear_stress,extra\n1,2,3\n",
            "unknown column `extra`",
        ),
    ];
    for (kind, contents, message) in cases {
        let file = scratch("measurements.csv");
        std::fs::write(&file, contents).unwrap();
        let out = bdtm(&["fit", kind, file.to_str().unwrap()]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{kind} {contents:?}: {stderr}");
        assert!(stderr.contains(message), "expected `{message}` in {stderr}");
    }
}

/// `--output` through a symbolic link replaces the file it points to, not the link; a FIFO
/// (as a device such as /dev/null) is written in place, not replaced by a regular file.
#[cfg(unix)]
#[test]
fn output_through_a_link_or_into_a_fifo_keeps_the_path_what_it_was() {
    use std::os::unix::fs::FileTypeExt;
    let expected = text(&bdtm(&["--format", "csv"]).stdout);
    let target = scratch("target.csv");
    std::fs::write(&target, "old").unwrap();
    let link = scratch("link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let out = bdtm(&["--format", "csv", "--output", link.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(std::fs::read_to_string(&target).unwrap(), expected);

    // mkfifo(1) is POSIX; the reader runs beside the writer, which blocks until it opens.
    let fifo = scratch("fifo.csv");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = bdtm(&["--format", "csv", "--output", fifo.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    // Checked before joining: had the FIFO been replaced, the reader would never finish.
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(reader.join().unwrap(), expected);
}

#[test]
fn a_report_option_before_a_subcommand_is_refused() {
    // `bdtm --format json run FILE` once printed a table and exited 0: the options before a
    // subcommand are those of `bdtm` alone, and clap refuses them with a subcommand.
    let file = example("spreadsheet.toml");
    let file = file.to_str().unwrap();
    for args in [
        vec!["--format", "json", "run", file],
        vec!["--peak", "spreadsheet", "chart", "all"],
        vec!["--output", "x.json", "soils"],
    ] {
        let out = bdtm(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            out.stdout.is_empty(),
            "{args:?} printed {}",
            text(&out.stdout)
        );
        let option = args[0];
        let message = text(&out.stderr);
        assert!(
            message.contains("cannot be used with") && message.contains(option),
            "{args:?}: {message}"
        );
    }
    // After the subcommand the option applies.
    let out = bdtm(&["run", file, "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(text(&out.stdout).starts_with("{\n  \"unit_system\": \"imperial\""));
}

#[test]
fn chart_and_fit_kinds_are_the_librarys() {
    // Every kind of chart and fit is accepted by name, and a misspelt one is refused with the
    // list (clap's value enums, no fallback to a default).
    let out = bdtm(&["chart", "dpw-vs-kk"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains(
        "[possible values: dpw-vs-k, tractive-force, tractive-effort-vs-slip, dp-vs-slip, wheel-vs-slip, all]"
    ));
    let out = bdtm(&["fit", "shears", "x.csv"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("[possible values: bevameter, mohr-coulomb, shear]"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn the_wheel_chart_needs_a_wong_reece_wheel() {
    // The golden case has no rigid wheels: asked for alone, the chart is refused; within
    // `all` it is skipped with a line that says why, and the other charts are drawn.
    let dir = scratch("wheel-chart");
    let out_dir = dir.to_str().unwrap();
    let out = bdtm(&["chart", "wheel-vs-slip", "--out", out_dir]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("wheel-vs-slip: no wheeled vehicle with a diameter"));
    let out = bdtm(&["chart", "all", "--out", out_dir]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let listing = text(&out.stdout);
    assert!(listing.contains("skipped wheel-vs-slip") && listing.contains("dpw-vs-k.svg"));
    // The LRV example draws it: DP/W, T/(W_w r) and z/D against slip.
    let lrv = example("lrv-lunar.toml");
    let out = bdtm(&[
        "chart",
        "wheel-vs-slip",
        lrv.to_str().unwrap(),
        "--out",
        out_dir,
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("wheel-vs-slip-lrv.csv")).unwrap();
    assert!(csv.starts_with("slip,wr_dp_per_weight [-],wr_torque [N.m],wr_sinkage [m]"));
    assert_eq!(csv.lines().count(), 102);
    let svg = std::fs::read_to_string(dir.join("wheel-vs-slip-lrv.svg")).unwrap();
    assert!(svg.contains("torque T/(W_w r)") && svg.contains("sinkage z/D"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_closed_standard_output_ends_the_command_quietly() {
    // `bdtm sweep … | head -2`: the reader takes two lines and goes away; the sweep (60 MB of
    // CSV, far beyond a pipe's buffer) then meets a broken pipe and must end with exit 0 and
    // nothing on standard error, as Unix filters do.
    use std::io::{BufRead as _, BufReader};
    let mut child = Command::new(env!("CARGO_BIN_EXE_bdtm"))
        .args([
            "sweep",
            example("spreadsheet.toml").to_str().unwrap(),
            "--vary",
            "vehicle.weight=200..2000:100000",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let stdout = child.stdout.take().unwrap();
    let mut lines = BufReader::new(stdout).lines();
    assert!(lines.next().unwrap().unwrap().starts_with("vehicle,"));
    assert!(lines.next().is_some());
    drop(lines);
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(text(&out.stderr), "");
}

#[test]
fn an_ill_determined_fit_parameter_stays_out_of_the_toml_fragment() {
    // The example shear curve has a peak that Janosi's monotone curve cannot follow
    // (R^2 = 0.018): its K is written commented out, with the reason, and the fragment still
    // parses as TOML without it.
    let curve = example("measurements/shear-curve.csv");
    let out = bdtm(&["fit", "shear", curve.to_str().unwrap(), "--format", "toml"]);
    assert_eq!(out.status.code(), Some(0));
    let fragment = text(&out.stdout);
    let table: toml::Table = fragment.parse().unwrap();
    let soil = table["soil"].as_table().unwrap();
    assert!(soil.contains_key("k1") && soil.contains_key("k2"));
    assert!(!soil.contains_key("shear_modulus_k"), "{fragment}");
    assert!(fragment.contains("# shear_modulus_k = ") && fragment.contains("ill-determined"));
    // Data that follow Janosi's curve, tau = 2·(1 − e^(−j/0.5)) psi, keep their K.
    let path = scratch("janosi.csv");
    let mut csv = String::from("displacement,shear_stress\n");
    for k in 1..=30 {
        let j = 0.1 * f64::from(k);
        csv.push_str(&format!("{j},{}\n", 2.0 * (1.0 - (-j / 0.5).exp())));
    }
    std::fs::write(&path, csv).unwrap();
    let out = bdtm(&["fit", "shear", path.to_str().unwrap(), "--format", "toml"]);
    let table: toml::Table = text(&out.stdout).parse().unwrap();
    let k = table["soil"]["shear_modulus_k"].as_float().unwrap();
    assert!((k - 0.5).abs() < 1e-3, "{k}");
}

#[test]
fn a_misspelt_sweep_path_gets_a_suggestion() {
    let file = example("spreadsheet.toml");
    let file = file.to_str().unwrap();
    for (path, hint) in [
        (
            "soil.kphii=1..2:3",
            "unknown PATH \"soil.kphii\" (did you mean \"soil.kphi\"?)",
        ),
        (
            "operating.slipp=0..1:3",
            "(did you mean \"operating.slip\"?)",
        ),
        (
            "vehicle[tracked].wieght=1..2:3",
            "\"wieght\" is not a vehicle field a sweep can vary (did you mean \"weight\"?)",
        ),
    ] {
        let out = bdtm(&["sweep", file, "--vary", path, "--output", "none"]);
        assert_eq!(out.status.code(), Some(2));
        assert!(text(&out.stderr).contains(hint), "{}", text(&out.stderr));
    }
}

#[test]
fn soils_as_json_and_the_format_from_the_output_extension() {
    let out = bdtm(&["soils", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let soils: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<&str> = soils
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    assert!(names.contains(&"dry-sand-lll") && names.contains(&"lete-sand"));
    // --output r.json without --format writes JSON; .csv writes CSV; a clash is refused.
    let json = scratch("r.json");
    let out = bdtm(&["--output", json.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["unit_system"], "imperial");
    let csv = scratch("r.csv");
    let out = bdtm(&[
        "run",
        example("spreadsheet.toml").to_str().unwrap(),
        "--output",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        std::fs::read_to_string(&csv)
            .unwrap()
            .starts_with("vehicle,")
    );
    let clash = scratch("clash.json");
    let out = bdtm(&["--output", clash.to_str().unwrap(), "--format", "csv"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("names a json file, but --format csv was asked"));
    assert!(!clash.exists());
    let fragment = scratch("fit.toml");
    let plates = example("measurements/plates.csv");
    let out = bdtm(&[
        "fit",
        "bevameter",
        plates.to_str().unwrap(),
        "--output",
        fragment.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        std::fs::read_to_string(&fragment)
            .unwrap()
            .contains("[soil]")
    );
}

#[test]
fn computed_values_in_errors_and_warnings_are_in_the_files_units() {
    // The rover of examples/rover-lete-sand.toml (SI) made 100 and 1000 times heavier: its
    // rigid wheels first sink past D/4 (a warning), then past D/2 (an error). Both name the
    // sinkage in metres with its unit, as the same scenario in inches would in inches.
    let rover = std::fs::read_to_string(example("rover-lete-sand.toml")).unwrap();
    let heavy = |factor: &str| {
        let path = scratch(&format!("rover-{factor}.toml"));
        std::fs::write(
            &path,
            rover.replace("weight = 1500 ", &format!("weight = {factor} ")),
        )
        .unwrap();
        path
    };
    let out = bdtm(&["run", heavy("150000").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let report = text(&out.stdout);
    let warning = report
        .lines()
        .find(|l| l.contains("rigid-wheel sinkage"))
        .unwrap();
    assert!(warning.contains(" m exceeds D/4 = 0.1 m"), "{warning}");
    let out = bdtm(&["run", heavy("1500000").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let message = text(&out.stderr);
    let value: f64 = message
        .split("wheel_sinkage = ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        message.contains(&format!("wheel_sinkage = {value} m is out of range")),
        "{message}"
    );
    // Bekker's z = [3·W_w/((3 − n)·(kc + b·kφ)·√D)]^(2/(2n + 1)) in SI: W_w = 1.5 MN·cos 10°/6,
    // n = 0.79, kc + b·kφ = 102000 + 0.1·5301000 N/m^1.79, D = 0.4 m: 0.8703 m.
    let ww = 1.5e6 * 10f64.to_radians().cos() / 6.0;
    let z = (3.0 * ww / (2.21 * (102000.0 + 0.1 * 5301000.0) * 0.4f64.sqrt())).powf(2.0 / 2.58);
    assert!((value - z).abs() < 1e-9 * z, "{value} against {z}");
}

#[test]
fn chart_all_draws_what_can_be_drawn() {
    // The rover's rigid wheels sink past D/2 on the softest soils of the kphi scan, which
    // once stopped `chart all` with nothing written: every chart is drawn now.
    let dir = scratch("rover-charts");
    let rover = example("rover-lete-sand.toml");
    let out = bdtm(&[
        "chart",
        "all",
        rover.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    for stem in [
        "dpw-vs-k",
        "tractive-force-rover",
        "tractive-effort-vs-slip",
        "dp-vs-slip",
        "wheel-vs-slip-rover",
    ] {
        assert!(dir.join(format!("{stem}.svg")).exists(), "{stem}");
    }
    // The LRV under 60 kN: its wheels sink past the axle beyond about 62 % slip. Those slips
    // are gaps: empty cells in the CSV, said in the title, and the axis still runs to 100 %.
    let lrv = std::fs::read_to_string(example("lrv-lunar.toml")).unwrap();
    let heavy = scratch("lrv-heavy.toml");
    std::fs::write(&heavy, lrv.replace("weight = 1036 ", "weight = 60000 ")).unwrap();
    let out = bdtm(&[
        "chart",
        "wheel-vs-slip",
        heavy.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("wheel-vs-slip-lrv.csv")).unwrap();
    let gaps = csv.lines().filter(|l| l.ends_with(",,,,,")).count();
    assert!(
        gaps > 10 && csv.lines().any(|l| l.starts_with("1,,")),
        "{gaps}"
    );
    let svg = std::fs::read_to_string(dir.join("wheel-vs-slip-lrv.svg")).unwrap();
    assert!(svg.contains(&format!("{gaps} slips sink past the axle (gaps)")));
    assert!(
        svg.contains(">\n100\n<") || svg.contains(">100<"),
        "the x axis reaches 100 %"
    );
}

#[test]
fn fits_of_readings_at_the_ends_of_f64_print_finite_numbers_in_their_columns() {
    // The same shear-box readings at 1 psi, at 1e-320 psi and at 1e300 psi: the fit runs in
    // units of the largest reading, so φ is the same 46.93° each time and c scales with the
    // data (once nalgebra's SVD panicked on the first, and R^2 came out NaN on the second).
    let readings = [(1.0, 2.0), (3.0, 4.0), (6.0, 7.5)];
    let mut angles = Vec::new();
    for scale in [1.0, 1e-320, 1e300] {
        let path = scratch("scaled.csv");
        let mut csv = String::from("normal_pressure,shear_strength\n");
        for (p, tau) in readings {
            csv.push_str(&format!("{:e},{:e}\n", p * scale, tau * scale));
        }
        std::fs::write(&path, csv).unwrap();
        let out = bdtm(&[
            "fit",
            "mohr-coulomb",
            path.to_str().unwrap(),
            "--format",
            "json",
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert!(json["r_squared"].as_f64().unwrap().is_finite() && json["rms"].is_f64());
        angles.push(json["friction_angle_deg"].as_f64().unwrap());
        let table = bdtm(&["fit", "mohr-coulomb", path.to_str().unwrap()]);
        let table = self::text(&table.stdout);
        for word in table.split_whitespace() {
            assert!(!matches!(word, "NaN" | "inf" | "-inf" | "-0"), "{table}");
        }
        // Value and standard error stand apart: two spaces at least between them.
        let line = table.lines().find(|l| l.starts_with("cohesion")).unwrap();
        assert_eq!(line.split_whitespace().count(), 4, "{line}");
    }
    assert!((angles[0] - 46.92589).abs() < 1e-5, "{angles:?}");
    assert!(
        angles.iter().all(|a| (a - angles[0]).abs() < 1e-9),
        "{angles:?}"
    );
    // An exact line: its tiny standard errors print in scientific notation, apart.
    let path = scratch("exact.csv");
    std::fs::write(&path, "normal_pressure,shear_strength\n1,1\n2,1.5\n4,2.5\n").unwrap();
    let table = text(&bdtm(&["fit", "mohr-coulomb", path.to_str().unwrap()]).stdout);
    let line = table.lines().find(|l| l.starts_with("cohesion")).unwrap();
    let fields: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(fields[1], "0.5", "{line}");
    assert!(fields[2].contains("e-1"), "{line}");
}

/// A scenario file of `count` tracked vehicles named v0, v1, … on the golden soil.
fn many_vehicles(count: usize) -> PathBuf {
    let golden = std::fs::read_to_string(example("spreadsheet.toml")).unwrap();
    let head = golden.split("[[vehicle]]").next().unwrap().to_owned();
    let mut text = head;
    for i in 0..count {
        text.push_str(&format!(
            "[[vehicle]]\nname = \"v{i}\"\nkind = \"track\"\nweight = {}\nwidth = 3\nlength = 25\n",
            500 + i % 1000
        ));
    }
    let path = scratch(&format!("many-{count}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// Charts are the same bytes from one process to the next and on any number of threads
/// (the rigid wheel's slips are solved in parallel and read in order): every file of `bdtm
/// chart all` of the golden case, of Example 1's vehicles and of the LRV (whose wheel has a
/// diameter on a soil with Janosi's K, so wheel-vs-slip is drawn), on one thread and on three.
#[test]
fn charts_are_byte_identical_across_processes_and_threads() {
    for scenario in [
        "spreadsheet.toml",
        "example1-clay-vehicles.toml",
        "lrv-lunar.toml",
    ] {
        let scenario = example(scenario);
        let draw = |threads: &str| {
            let dir = scratch(&format!("charts-{threads}"));
            let out = Command::new(env!("CARGO_BIN_EXE_bdtm"))
                .args(["chart", "all", scenario.to_str().unwrap(), "--out"])
                .arg(&dir)
                .env("RAYON_NUM_THREADS", threads)
                .output()
                .unwrap();
            assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
            let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().path())
                .map(|p| {
                    (
                        p.file_name().unwrap().to_string_lossy().into_owned(),
                        std::fs::read(&p).unwrap(),
                    )
                })
                .collect();
            files.sort();
            files
        };
        let (one, three) = (draw("1"), draw("3"));
        assert!(one.len() >= 10, "{} files", one.len());
        assert_eq!(one, three, "{}", scenario.display());
    }
}

#[test]
fn many_vehicles_run_and_charts_refuse_what_they_cannot_show() {
    // 6,000 vehicles run, one row of CSV each (the reader checks their names with one hash
    // a name: `file.rs`'s `checking_names_is_linear_in_their_number` counts the work).
    let out = bdtm(&[
        "run",
        many_vehicles(6000).to_str().unwrap(),
        "--format",
        "csv",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).lines().count() > 6000);
    // 10,000 vehicles: the charts with a curve per vehicle refuse with the limit, the others
    // are drawn, and `chart all` reports each refusal and exits 2.
    let dir = scratch("many-charts");
    let out = bdtm(&[
        "chart",
        "all",
        many_vehicles(10_000).to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let message = text(&out.stderr);
    assert!(
        message.contains("dpw-vs-k draws at most 7 vehicles"),
        "{message}"
    );
    assert!(
        message.contains("tractive-force draws at most 100 vehicles"),
        "{message}"
    );
    assert!(
        message.contains("4 of 5 charts could not be drawn"),
        "{message}"
    );
    assert!(dir.join("tractive-effort-vs-slip.svg").exists());
}

#[test]
fn vehicle_names_are_bounded_and_charts_never_overwrite_one_another() {
    let golden = std::fs::read_to_string(example("spreadsheet.toml")).unwrap();
    let head = golden.split("[[vehicle]]").next().unwrap().to_owned();
    let with_names = |names: &[&str]| {
        let mut text = head.clone();
        for name in names {
            text.push_str(&format!(
                "[[vehicle]]\nname = {}\nkind = \"track\"\nweight = 900\nwidth = 3\nlength = 25\n",
                serde_json::to_string(name).unwrap()
            ));
        }
        let path = scratch("names.toml");
        std::fs::write(&path, text).unwrap();
        path
    };
    // A name of 65,534 characters (once a panic of the table format) and one with an escape
    // or a carriage return are refused, naming the field and the limit.
    let long = "x".repeat(65_534);
    for name in [long.as_str(), "a\u{1b}[31mred", "two\rlines"] {
        let out = bdtm(&["run", with_names(&[name]).to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2));
        let message = text(&out.stderr);
        assert!(
            message.contains("vehicle[0].name") && message.contains("1 to 200 characters"),
            "{message}"
        );
        assert!(
            message.len() < 400,
            "the message echoes a bounded part of the name"
        );
    }
    // a/b, a_b and a b all map to the file name a_b: the charts get a_b, a_b-2, a_b-3.
    let dir = scratch("collide");
    let out = bdtm(&[
        "chart",
        "tractive-force",
        with_names(&["a/b", "a_b", "a b"]).to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    for stem in [
        "tractive-force-a_b",
        "tractive-force-a_b-2",
        "tractive-force-a_b-3",
    ] {
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("Tractive force under the contact"), "{stem}");
    }
    let titles: std::collections::BTreeSet<String> = ["a_b", "a_b-2", "a_b-3"]
        .iter()
        .map(|s| std::fs::read_to_string(dir.join(format!("tractive-force-{s}.csv"))).unwrap())
        .collect();
    assert_eq!(
        titles.len(),
        1,
        "the three vehicles are alike, so are their points"
    );
}

#[test]
fn outputs_never_replace_inputs_and_keep_their_permissions() {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = scratch("outputs");
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("s.toml");
    std::fs::copy(example("spreadsheet.toml"), &scenario).unwrap();
    let plates = dir.join("p.csv");
    std::fs::copy(example("measurements/plates.csv"), &plates).unwrap();
    let original = std::fs::read(&scenario).unwrap();
    let link = dir.join("link.toml");
    std::os::unix::fs::symlink(&scenario, &link).unwrap();
    let path = |p: &Path| p.to_str().unwrap().to_owned();
    // The scenario (directly or through a link) and the measurements are inputs: refused.
    for args in [
        vec![
            "run".to_owned(),
            path(&scenario),
            "--output".to_owned(),
            path(&scenario),
        ],
        vec![
            "run".to_owned(),
            path(&scenario),
            "--output".to_owned(),
            path(&link),
        ],
        vec![
            "fit".to_owned(),
            "bevameter".to_owned(),
            path(&plates),
            "--chart".to_owned(),
            path(&plates),
        ],
        vec![
            "sweep".to_owned(),
            path(&scenario),
            "--vary".to_owned(),
            "vehicle.weight=1..2:2".to_owned(),
            "--output".to_owned(),
            path(&link),
        ],
    ] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = bdtm(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            text(&out.stderr).contains("writing it would replace the input"),
            "{args:?}"
        );
    }
    assert_eq!(std::fs::read(&scenario).unwrap(), original);
    // A dangling or looping link is refused, and stays a link.
    let dangling = dir.join("dangling");
    std::os::unix::fs::symlink(dir.join("nowhere"), &dangling).unwrap();
    let out = bdtm(&["run", &path(&scenario), "--output", &path(&dangling)]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("leads to no file"));
    assert!(
        std::fs::symlink_metadata(&dangling)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    // A 0600 target stays 0600.
    let secret = dir.join("secret.txt");
    std::fs::write(&secret, "old").unwrap();
    std::fs::set_permissions(&secret, std::fs::Permissions::from_mode(0o600)).unwrap();
    let out = bdtm(&["run", &path(&scenario), "--output", &path(&secret)]);
    assert_eq!(out.status.code(), Some(0));
    let mode = std::fs::metadata(&secret).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600);
    // `-` is standard output and `none` no output, for run as for sweep.
    let out = bdtm(&["run", &path(&scenario), "--output", "-"]);
    assert!(text(&out.stdout).starts_with("BDTM"));
    let out = bdtm(&["run", &path(&scenario), "--output", "none"]);
    assert_eq!((out.status.code(), out.stdout.len()), (Some(0), 0));
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(
        !names
            .iter()
            .any(|n| n == "-" || n == "none" || n.ends_with(".tmp")),
        "{names:?}"
    );
}

#[test]
fn a_signal_during_a_sweep_leaves_the_old_file_and_no_temporary_file() {
    for signal in ["-TERM", "-INT"] {
        let dir = scratch("signal");
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("old.csv");
        std::fs::write(&target, "the old file\n").unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_bdtm"))
            .args([
                "sweep",
                example("spreadsheet.toml").to_str().unwrap(),
                "--vary",
                "vehicle.weight=200..2000:20000000",
                "--output",
                target.to_str().unwrap(),
            ])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        // Wait for the temporary file: random-named beside the target, never PID-named.
        let started = std::time::Instant::now();
        let temporary = loop {
            let found = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().file_name().into_string().unwrap())
                .find(|n| n.starts_with(".old.csv.") && n.ends_with(".tmp"));
            if let Some(name) = found {
                break name;
            }
            assert!(
                started.elapsed().as_secs() < 60,
                "no temporary file appeared"
            );
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        assert!(!temporary.contains(&child.id().to_string()), "{temporary}");
        std::thread::sleep(std::time::Duration::from_millis(200));
        let killed = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "{signal}");
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "the old file\n");
        let left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert_eq!(left, ["old.csv"], "{signal}");
    }
}

#[test]
fn a_huge_unknown_key_is_refused_at_once_and_the_message_stays_short() {
    // A 10 MB key: no "did you mean" is looked for (that work grows with the key's length
    // times each known key's), and the message echoes 40 characters of it.
    let golden = std::fs::read_to_string(example("spreadsheet.toml")).unwrap();
    let key = "k".repeat(10 << 20);
    let path = scratch("huge-key.toml");
    std::fs::write(
        &path,
        golden.replace("[operating]", &format!("{key} = 1\n[operating]")),
    )
    .unwrap();
    let out = bdtm(&["run", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let message = text(&out.stderr);
    assert!(
        message.contains("(10485760 characters) is not a known key"),
        "{}",
        &message[..message.len().min(300)]
    );
    assert!(message.len() < 1000);
    // And a file over 16 MiB is refused before it is parsed.
    let big = scratch("big.toml");
    std::fs::write(&big, "#".repeat(17 << 20)).unwrap();
    let out = bdtm(&["run", big.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("larger than 16 MiB, the most an input file may hold"));
}

/// `bdtm risk --chart DIR` checks its folder before the analysis: a DIR that is a file, or
/// /dev/null, ends the command at once with exit 1 and the reason. Shown without a clock: under
/// a 300 MB address-space limit, an analysis of 10^8 samples (which reserves 1.2 GB for its
/// quantiles) would abort, so only a check made first can answer with the message.
#[test]
fn risk_checks_its_chart_folder_before_the_analysis() {
    let file = scratch("not-a-folder");
    std::fs::write(&file, "").unwrap();
    for dir in [file.to_str().unwrap(), "/dev/null"] {
        let command = format!(
            "ulimit -v 300000; exec {} risk {} --samples 100000000 --chart {dir}",
            env!("CARGO_BIN_EXE_bdtm"),
            example("uncertain-clay.toml").display()
        );
        let out = Command::new("sh").args(["-c", &command]).output().unwrap();
        assert_eq!(out.status.code(), Some(1), "{dir}: {}", text(&out.stderr));
        assert!(
            text(&out.stderr).contains(&format!("cannot create {dir}")),
            "{}",
            text(&out.stderr)
        );
    }
}

/// A computed quantity out of range is named as what it is: the LRV at a weight of 1e-100
/// sinks by nothing, so its wheels' contact arc is 0, which the message calls
/// `wheel_contact_length` (the row's key), not the `length` of the vehicle the file gives.
#[test]
fn a_computed_contact_arc_is_named_as_computed() {
    let lrv = std::fs::read_to_string(example("lrv-lunar.toml")).unwrap();
    let light = lrv
        .lines()
        .map(|l| {
            if l.starts_with("weight = ") {
                "weight = 1e-100"
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let path = scratch("light-lrv.toml");
    std::fs::write(&path, light).unwrap();
    let out = bdtm(&["run", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let message = text(&out.stderr);
    assert!(
        message.contains("vehicle 'lrv': wheel_contact_length = 0 m is out of range"),
        "{message}"
    );
}

/// Measurement CSVs as spreadsheets save them fit as the plain file does: Excel's "CSV
/// UTF-8" (a byte-order mark, quoted fields), a locale's `;` with decimal commas (found from
/// the header, or named by --delimiter), a tab-separated file; and a line that is not CSV
/// (an unclosed quote running to the end) is named by its line. (The mark once made the
/// header's first column unknown, and `;` was not read.)
#[test]
fn measurement_csvs_from_spreadsheets_fit_as_the_plain_file() {
    let plain = std::fs::read_to_string(example("measurements/shear-box.csv")).unwrap();
    let fit = |name: &str, contents: &str, extra: &[&str]| {
        let path = scratch(name);
        std::fs::write(&path, contents).unwrap();
        let mut args = vec![
            "fit",
            "mohr-coulomb",
            path.to_str().unwrap(),
            "--format",
            "json",
        ];
        args.extend_from_slice(extra);
        let out = bdtm(&args);
        (out.status.code(), text(&out.stdout), text(&out.stderr))
    };
    let (code, expected, _) = fit("plain.csv", &plain, &[]);
    assert_eq!(code, Some(0));
    let quoted: String = plain
        .lines()
        .map(|line| {
            if line.starts_with('#') || line.is_empty() {
                line.to_owned()
            } else {
                line.split(',')
                    .map(|f| format!("\"{f}\""))
                    .collect::<Vec<_>>()
                    .join(",")
            }
        })
        .collect::<Vec<_>>()
        .join("\r\n");
    let excel = format!("\u{feff}{quoted}\r\n");
    assert_eq!(fit("excel.csv", &excel, &[]).1, expected);
    // Decimal commas between semicolons: 0.777 written 0,777.
    let semicolons: String = plain
        .lines()
        .map(|line| {
            if line.starts_with('#') {
                line.to_owned()
            } else {
                line.replace(',', ";").replace('.', ",")
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert_eq!(fit("semicolons.csv", &semicolons, &[]).1, expected);
    assert_eq!(
        fit("named.csv", &semicolons, &["--delimiter", "semicolon"]).1,
        expected
    );
    let tabs = plain.replace(',', "\t");
    assert_eq!(fit("tabs.csv", &tabs, &["--delimiter", "tab"]).1, expected);
    let broken = "normal_pressure,shear_strength\n1,0.777\n2,\"1.355\n4,2.509\n";
    let (code, _, err) = fit("broken.csv", broken, &[]);
    assert_eq!(code, Some(2));
    assert!(err.contains("line 3"), "{err}");
}
