//! Rendering a report: the spreadsheet's text table, Markdown, JSON and CSV.

use std::fmt::Write as _;

use bekker_shear::PeakRule;
use bekker_soil::{CATALOGUE, NGamma, NativeUnits};
use bekker_vehicle::Kind;
use serde::ser::{Serialize, SerializeMap, Serializer};

use crate::model::{
    Compaction, Dimension, Go, ModulusUnit, Report, Row, Section, UnitSystem, VciConvention,
    VehicleReport, Verdict,
};

pub use crate::model::{SIGNIFICANT_DIGITS, format_significant};

fn sig(value: f64) -> String {
    format_significant(value, SIGNIFICANT_DIGITS)
}

/// The verdict lines: label and one cell per vehicle.
const VERDICTS: [&str; 6] = [
    "Drawbar pull (DP > 0)",
    "One pass (CI > VCI1)",
    "Fifty passes (CI > VCI50)",
    "Rigid wheel (DP > 0)",
    "Rigid wheel, Janosi",
    "Wong-Reece (DP > 0)",
];

/// The verdict lines' keys, as the CSV rendering names them.
const VERDICT_KEYS: [&str; 6] = [
    "verdict.drawbar_pull",
    "verdict.one_pass",
    "verdict.fifty_passes",
    "verdict.rigid_wheel",
    "verdict.rigid_wheel_janosi",
    "verdict.wong_reece",
];

/// A vehicle's verdicts in the order of [`VERDICTS`].
fn verdicts_of(v: &VehicleReport) -> [Option<Go>; 6] {
    let verdict = &v.verdict;
    [
        Some(verdict.drawbar_pull),
        verdict.one_pass,
        verdict.fifty_passes,
        verdict.rigid_wheel,
        verdict.rigid_wheel_janosi,
        verdict.wong_reece,
    ]
}

/// What the verdicts mean, printed under the text and Markdown tables.
const LEGEND: &str = "GO / NO-GO: DP > 0 means the vehicle moves itself and can pull; CI > VCI1 (VCI50) means the soil carries one (fifty) passes.";

/// The remark of a report whose wheels get a verdict per wheel model.
const WHEEL_MODELS: &str = "Wheels with a diameter get a verdict per wheel model: BDTM's flat print (the spreadsheet's, a tyre as a flat plate), Bekker's rigid wheel (with Janosi's thrust where K is given) and Wong and Reece's driven wheel, which follow the wheel's sinkage arc.";

/// The fixed remarks of every report.
const REMARKS: [&str; 3] = [
    "Wheeled vehicles are read per side: N = 2 \"tracks\" of length axles x print length.",
    "(+)Grouser/Tread is eq. 24 minus compaction; the 1999 spreadsheet printed other values.",
    "WES rows (CI, MI, VCI) are NRMM's empirical formulas in inches, pounds and psi, in every unit system; for small robots they are extrapolations. '-': no WES data for the vehicle.",
];

/// The widest line of the text report's notes, indentation included: a longer note is
/// wrapped at spaces (each note is one line in Markdown and one string in JSON).
const NOTE_WIDTH: usize = 94;

/// `note` indented by two spaces and wrapped at spaces to lines of at most [`NOTE_WIDTH`]
/// characters (a word longer than that stands on a line of its own).
fn wrap_note(note: &str) -> String {
    let mut out = String::new();
    let mut line = String::from(" ");
    for word in note.split_whitespace() {
        if line.chars().count() + 1 + word.chars().count() > NOTE_WIDTH && line.trim() != "" {
            out.push_str(&line);
            out.push('\n');
            line = String::from(" ");
        }
        line.push(' ');
        line.push_str(word);
    }
    out.push_str(&line);
    out
}

/// One row of a rendered table: a label, a unit and a cell per vehicle.
struct Line {
    /// The row's JSON key (`dp_per_weight`) or the verdict's (`verdict.drawbar_pull`); none
    /// for the inputs.
    key: Option<&'static str>,
    label: String,
    unit: &'static str,
    cells: Vec<String>,
}

/// A group of lines under a heading.
struct Block {
    title: &'static str,
    lines: Vec<Line>,
}

/// One line of the HTML table: its key as `data-row`, its label and unit, and its cells,
/// a verdict's classed `go` or `nogo` and a negative CI − VCI `negative`.
fn html_line(out: &mut String, line: &Line) {
    match line.key {
        Some(key) => {
            let _ = write!(out, "<tr data-row=\"{key}\">");
        }
        None => out.push_str("<tr>"),
    }
    let _ = write!(
        out,
        "<th scope=\"row\">{}</th><td class=\"unit\">{}</td>",
        html_escape(&line.label),
        html_escape(line.unit)
    );
    let negative = matches!(line.key, Some("ci_minus_vci_1" | "ci_minus_vci_50"));
    for (i, cell) in line.cells.iter().enumerate() {
        let class = match cell.as_str() {
            "GO" => " class=\"go\"",
            "NO-GO" => " class=\"nogo\"",
            c if negative && c.starts_with('-') && c != "-" => " class=\"negative\"",
            _ => "",
        };
        let _ = write!(
            out,
            "<td{class} data-vehicle=\"{i}\">{}</td>",
            html_escape(cell)
        );
    }
    out.push_str("</tr>\n");
}

/// A line of the inputs (no key) with its label, unit and cells.
fn line(label: &str, unit: &'static str, cells: Vec<String>) -> Line {
    Line {
        key: None,
        label: label.to_owned(),
        unit,
        cells,
    }
}

impl Report {
    /// A row's value for one vehicle in the report's unit system.
    pub fn value(&self, vehicle: &VehicleReport, row: Row) -> Option<f64> {
        vehicle
            .rows
            .get(row)
            .map(|value| row.dimension().from_internal(value, self.units))
    }

    fn length(&self, value: f64) -> String {
        sig(Dimension::Length.from_internal(value, self.units))
    }

    fn verdict_cells(&self, index: usize) -> Vec<String> {
        self.vehicles
            .iter()
            .map(|v| verdicts_of(v)[index].map_or("-", Go::as_str).to_owned())
            .collect()
    }

    /// The table's content, shared by the text and Markdown renderings.
    fn blocks(&self) -> Vec<Block> {
        let mut blocks = vec![self.input_block()];
        blocks.extend(self.row_blocks());
        blocks.push(self.verdict_block());
        blocks
    }

    /// One cell a vehicle, by `f`.
    fn cells(&self, f: &dyn Fn(&VehicleReport) -> String) -> Vec<String> {
        self.vehicles.iter().map(f).collect()
    }

    /// The vehicles' inputs: kind, footprint, weight, grouser and evaluation point.
    fn input_block(&self) -> Block {
        let u = self.units;
        let length = Dimension::Length.unit(u);
        let lengths = |f: &dyn Fn(&VehicleReport) -> f64| self.cells(&|v| self.length(f(v)));
        Block {
            title: "Inputs",
            lines: vec![
                line("Kind", "", self.cells(&|v| v.kind.as_str().to_owned())),
                line("Width b", length, lengths(&|v| v.footprint.width)),
                line(
                    "Length l (track/side)",
                    length,
                    lengths(&|v| v.footprint.length),
                ),
                line(
                    "Number N (tracks/sides)",
                    "-",
                    self.cells(&|v| v.footprint.count.to_string()),
                ),
                line(
                    "Weight W",
                    Dimension::Force.unit(u),
                    self.cells(&|v| sig(Dimension::Force.from_internal(v.weight, u))),
                ),
                line("Grouser/Tread h", length, lengths(&|v| v.grouser_height)),
                line("Evaluation x", length, lengths(&|v| v.x)),
            ],
        }
    }

    /// The rows, a block a section of the spreadsheet, in [`Row::ALL`]'s order; a row beyond
    /// the spreadsheet that no vehicle has (no Janosi K, no rigid wheels, no bulldozing) is
    /// left out.
    fn row_blocks(&self) -> Vec<Block> {
        let mut blocks: Vec<Block> = Vec::new();
        let mut section: Option<Section> = None;
        for row in Row::ALL {
            if !row.in_spreadsheet() && self.vehicles.iter().all(|v| v.rows.get(row).is_none()) {
                continue;
            }
            if section != Some(row.section()) {
                section = Some(row.section());
                blocks.push(Block {
                    title: row.section().title(),
                    lines: Vec::new(),
                });
            }
            let values = self.cells(&|v| self.value(v, row).map_or_else(|| "-".to_owned(), sig));
            if let Some(block) = blocks.last_mut() {
                block.lines.push(Line {
                    key: Some(row.key()),
                    ..line(row.label(), row.unit_in(self.units), values)
                });
            }
        }
        blocks
    }

    /// The verdicts: the spreadsheet's three always, a wheel model's where a vehicle has
    /// it, and the gradeability.
    fn verdict_block(&self) -> Block {
        let mut verdicts: Vec<Line> = (0..VERDICTS.len())
            .filter(|&i| i < 3 || self.vehicles.iter().any(|v| verdicts_of(v)[i].is_some()))
            .map(|i| Line {
                key: Some(VERDICT_KEYS[i]),
                ..line(VERDICTS[i], "", self.verdict_cells(i))
            })
            .collect();
        verdicts.push(Line {
            key: Some("verdict.gradeability"),
            ..line(
                "Gradeability (max slope)",
                "deg",
                self.cells(&|v| match v.rows.get(Row::MaxSlopeDeg) {
                    Some(deg) if deg > 0.0 => format_significant(deg, 4),
                    _ => "NO-GO".to_owned(),
                }),
            )
        });
        Block {
            title: "Verdict",
            lines: verdicts,
        }
    }

    fn soil_lines(&self) -> [String; 2] {
        let s = &self.soil;
        let u = self.units;
        let modulus = |unit: ModulusUnit, value: f64| {
            format!(
                "{} {}",
                sig(unit.from_internal(value, s.n, u)),
                unit.unit_with_exponent(u, s.n, sig)
            )
        };
        let length = Dimension::Length.unit(u);
        let first = format!(
            "c = {} {}, phi = {} deg, kc = {}, kphi = {}, n = {}",
            sig(Dimension::Pressure.from_internal(s.cohesion, u)),
            Dimension::Pressure.unit(u),
            sig(s.friction_angle_deg),
            modulus(ModulusUnit::Kc, s.kc),
            modulus(ModulusUnit::Kphi, s.kphi),
            sig(s.n),
        );
        let mut second = format!(
            "K1 = {} {}, K2 = {}",
            sig(Dimension::InverseLength.from_internal(s.k1, u)),
            Dimension::InverseLength.unit(u),
            sig(s.k2)
        );
        if let Some(k) = s.shear_modulus_k {
            let _ = write!(second, ", K = {} {length}", self.length(k));
        }
        if let Some(gamma) = s.unit_weight {
            let _ = write!(
                second,
                ", gamma = {} {}",
                sig(Dimension::UnitWeight.from_internal(gamma, u)),
                Dimension::UnitWeight.unit(u)
            );
        }
        let _ = write!(
            second,
            ", cone depth z = {} {length}",
            self.length(s.cone_depth)
        );
        [first, second]
    }

    fn operating_line(&self) -> String {
        let peak = match self.peak_rule {
            PeakRule::Analytic => "analytic peak S_m".to_owned(),
            PeakRule::Tabulated { step } => {
                format!(
                    "spreadsheet grid, step {} {}",
                    self.length(step),
                    Dimension::Length.unit(self.units)
                )
            }
        };
        let length = Dimension::Length.unit(self.units);
        let x = self.x.map_or_else(
            || "x per vehicle (the Evaluation x row)".to_owned(),
            |x| format!("x = {} {length}", self.length(x)),
        );
        let mut line = format!(
            "slip = {}, {x}; y_max at S = {} {length} ({peak})\n           compaction: {}",
            sig(self.slip.get()),
            self.length(self.peak_displacement),
            self.compaction.as_str(),
        );
        if self.slope_deg > 0.0 {
            let _ = write!(
                line,
                "; slope {} deg: the soil carries W cos(theta), every DP subtracts W sin(theta)",
                sig(self.slope_deg)
            );
        }
        if self.bulldozing {
            line.push_str("; bulldozing counted");
        }
        if self.vci != VciConvention::Spreadsheet {
            let _ = write!(line, "; VCI: {}", self.vci.as_str());
        }
        if self.n_gamma != NGamma::Vesic {
            let _ = write!(line, "; N_gamma: {}", self.n_gamma.as_str());
        }
        if self.bearing_capacity {
            line.push_str("; bearing capacity reported");
        }
        line
    }

    fn units_title(&self) -> &'static str {
        match self.units {
            UnitSystem::Imperial => "inches, pounds-force, psi, degrees",
            UnitSystem::Si => "metres, newtons, pascals, degrees; WES rows in psi",
        }
    }

    fn pulls_most(&self) -> Option<String> {
        self.best_pull().map(|v| {
            let dp = self
                .value(v, Row::DrawbarPull)
                .map_or_else(String::new, sig);
            format!(
                "{} (DP = {dp} {})",
                v.name,
                Row::DrawbarPull.unit_in(self.units)
            )
        })
    }

    fn remarks(&self) -> Vec<String> {
        let warnings = self.vehicles.iter().flat_map(|v| {
            v.warnings
                .iter()
                .map(move |w| format!("Warning, {}: {w}", v.name))
        });
        let compaction = match self.compaction {
            Compaction::Spreadsheet => {
                "Compaction is the spreadsheet's form of eq. 23: total weight W over one print's length."
            }
            Compaction::PerTrack => {
                "Compaction is Bekker's per-track sum (W/N on each of N prints): the spreadsheet's / N^(1/n)."
            }
        };
        let wheel_models = self
            .vehicles
            .iter()
            .any(|v| v.verdict.rigid_wheel.is_some() || v.verdict.wong_reece.is_some())
            .then(|| WHEEL_MODELS.to_owned());
        let wr = &self.wong_reece;
        let wong_reece = self
            .vehicles
            .iter()
            .any(|v| v.rows.get(Row::WrSinkage).is_some())
            .then(|| {
                format!(
                    "Wong-Reece rows: theta_m = ({} + {} i) theta1, n(i) = n + {} i (a0 = 0.43, a1 = 0.32 are Wong and Reece's for sand, 1967; n1 as Ding et al., 2011, on depths in metres).",
                    sig(wr.theta_m_a0()),
                    sig(wr.theta_m_a1()),
                    sig(wr.slip_sinkage_n1())
                )
            });
        REMARKS[..1]
            .iter()
            .chain(std::iter::once(&compaction))
            .chain(&REMARKS[1..])
            .map(|r| (*r).to_owned())
            .chain(wheel_models)
            .chain(wong_reece)
            .chain(self.notes.iter().cloned())
            .chain(warnings)
            .collect()
    }

    /// The report as an aligned text table laid out like the spreadsheet: rows down, one
    /// column per vehicle, units shown, then the verdicts. Numbers carry six significant
    /// digits.
    pub fn render_text(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "BDTM: Bekker's Derived Terramechanics Model ({})",
            self.units_title()
        );
        let _ = writeln!(out);
        let [soil1, soil2] = self.soil_lines();
        let _ = writeln!(out, "Soil       {soil1}");
        let _ = writeln!(out, "           {soil2}");
        let _ = writeln!(out, "Operating  {}", self.operating_line());
        let _ = writeln!(out);
        let label_width = 28;
        let unit_width = 6;
        let width = self
            .vehicles
            .iter()
            .map(|v| v.name.chars().count() + 2)
            .max()
            .unwrap_or(0)
            // A format width must fit in 16 bits: a longer name is printed unpadded.
            .clamp(12, usize::from(u16::MAX));
        let write_line = |out: &mut String, label: &str, unit: &str, cells: &[String]| {
            let mut text = format!("{label:<label_width$}{unit:<unit_width$}");
            for cell in cells {
                let _ = write!(text, "{cell:>width$}");
            }
            let _ = writeln!(out, "{}", text.trim_end());
        };
        let names: Vec<String> = self.vehicles.iter().map(|v| v.name.clone()).collect();
        write_line(&mut out, "", "unit", &names);
        for block in self.blocks() {
            let _ = writeln!(out, "{}", block.title);
            for line in block.lines {
                write_line(
                    &mut out,
                    &format!("  {}", line.label),
                    line.unit,
                    &line.cells,
                );
            }
        }
        if let Some(best) = self.pulls_most() {
            let _ = writeln!(out, "Pulls most: {best}");
        }
        let _ = writeln!(out);
        let _ = writeln!(out, "Notes");
        let _ = writeln!(out, "  {LEGEND}");
        for remark in self.remarks() {
            let _ = writeln!(out, "{}", wrap_note(&remark));
        }
        out
    }

    /// The report as a Markdown document: a heading, the inputs, one table laid out like the
    /// spreadsheet and the notes.
    pub fn render_markdown(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "# BDTM report\n");
        let _ = writeln!(out, "Units: {}.\n", self.units_title());
        let [soil1, soil2] = self.soil_lines();
        let _ = writeln!(out, "- Soil: {soil1}; {soil2}");
        let _ = writeln!(
            out,
            "- Operating point: {}\n",
            self.operating_line().replace("\n           ", "; ")
        );
        let mut header = String::from("| Row | Unit |");
        let mut rule = String::from("|---|---|");
        for v in &self.vehicles {
            let _ = write!(header, " {} |", markdown_escape(&v.name));
            rule.push_str("---:|");
        }
        let _ = writeln!(out, "{header}\n{rule}");
        let blank = " |".repeat(self.vehicles.len());
        for block in self.blocks() {
            let _ = writeln!(out, "| **{}** | |{blank}", markdown_escape(block.title));
            for line in block.lines {
                let _ = write!(out, "| {} | {} |", markdown_escape(&line.label), line.unit);
                for cell in &line.cells {
                    let _ = write!(out, " {cell} |");
                }
                let _ = writeln!(out);
            }
        }
        let _ = writeln!(out);
        if let Some(best) = self.pulls_most() {
            let _ = writeln!(out, "**Pulls most:** {}\n", markdown_escape(&best));
        }
        let _ = writeln!(out, "{LEGEND}\n");
        for remark in self.remarks() {
            let _ = writeln!(out, "- {}", markdown_escape(&remark));
        }
        out
    }

    /// The report as an HTML fragment laid out like the spreadsheet, for a page to show: the
    /// soil and operating lines, one table with rows down and a column per vehicle (the
    /// cells as the text table prints them), then the notes. Each value row carries its JSON
    /// key (`data-row="dp_per_weight"`) and each cell its vehicle's index (`data-vehicle`);
    /// a verdict cell has the class `go` or `nogo`, a negative CI − VCI cell `negative`.
    /// Every name and note is escaped.
    ///
    /// ```
    /// use bekker_report::{Scenario, evaluate};
    /// let html = evaluate(&Scenario::spreadsheet()?)?.render_html();
    /// assert!(html.contains(r#"<tr data-row="dp_per_weight">"#));
    /// assert!(html.contains(r#"<td class="go" data-vehicle="0">GO</td>"#));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn render_html(&self) -> String {
        let mut out = String::new();
        let [soil1, soil2] = self.soil_lines();
        let _ = writeln!(
            out,
            "<p class=\"units\">{}</p>",
            html_escape(self.units_title())
        );
        let _ = writeln!(
            out,
            "<p class=\"soil\">Soil: {}<br>{}</p>",
            html_escape(&soil1),
            html_escape(&soil2)
        );
        let _ = writeln!(
            out,
            "<p class=\"operating\">Operating: {}</p>",
            self.operating_line()
                .split("\n           ")
                .map(html_escape)
                .collect::<Vec<_>>()
                .join("<br>")
        );
        out.push_str("<table class=\"report\">\n<thead><tr><th scope=\"col\">Row</th><th scope=\"col\">Unit</th>");
        for v in &self.vehicles {
            let _ = write!(out, "<th scope=\"col\">{}</th>", html_escape(&v.name));
        }
        out.push_str("</tr></thead>\n");
        let columns = self.vehicles.len() + 2;
        for block in self.blocks() {
            let _ = writeln!(
                out,
                "<tbody><tr class=\"section\"><th scope=\"rowgroup\" colspan=\"{columns}\">{}</th></tr>",
                html_escape(block.title)
            );
            for line in block.lines {
                html_line(&mut out, &line);
            }
            out.push_str("</tbody>\n");
        }
        out.push_str("</table>\n");
        if let Some(best) = self.pulls_most() {
            let _ = writeln!(
                out,
                "<p class=\"best\">Pulls most: {}</p>",
                html_escape(&best)
            );
        }
        let _ = writeln!(
            out,
            "<ul class=\"notes\">\n<li>{}</li>",
            html_escape(LEGEND)
        );
        for remark in self.remarks() {
            let _ = writeln!(out, "<li>{}</li>", html_escape(&remark));
        }
        out.push_str("</ul>\n");
        out
    }

    /// The report as CSV, one line per vehicle and row, every number with every digit:
    /// `vehicle,kind,row,value,unit`, then the verdicts as rows `verdict.drawbar_pull`,
    /// `verdict.one_pass` and `verdict.fifty_passes` with the value `GO` or `NO-GO`, and
    /// `verdict.pulls_most` = `yes` for the vehicle with the largest drawbar pull.
    pub fn render_csv(&self) -> String {
        let mut out = String::from("vehicle,kind,row,value,unit\n");
        let best = self.best_pull().map(|v| v.name.as_str());
        for vehicle in &self.vehicles {
            let name = csv_field(&vehicle.name);
            let kind = vehicle.kind.as_str();
            for row in Row::ALL {
                if let Some(value) = self.value(vehicle, row) {
                    let _ = writeln!(
                        out,
                        "{name},{kind},{},{value},{}",
                        row.key(),
                        row.unit_in(self.units)
                    );
                }
            }
            let verdicts = VERDICT_KEYS
                .iter()
                .map(|key| key.trim_start_matches("verdict."))
                .zip(verdicts_of(vehicle));
            for (key, go) in verdicts {
                if let Some(go) = go {
                    let _ = writeln!(out, "{name},{kind},verdict.{key},{},", go.as_str());
                }
            }
            if best == Some(vehicle.name.as_str()) {
                let _ = writeln!(out, "{name},{kind},verdict.pulls_most,yes,");
            }
        }
        out
    }
}

/// The report as JSON, every number in the report's unit system with every digit:
///
/// `{"unit_system", "units": {row: unit}, "vehicles": [{"name", "kind", "rows": {row: value},
/// "beyond": {row: value}, "verdict": {…}, "warnings"}], "pulls_most", "notes"}`. The row keys
/// are the JSON keys of [`Row::key`], in the spreadsheet's order; a vehicle without WES data
/// has no WES rows.
///
/// ```
/// use bekker_report::{Scenario, evaluate};
/// let report = evaluate(&Scenario::spreadsheet()?)?;
/// let json = serde_json::to_value(&report)?;
/// assert_eq!(json["vehicles"][1]["kind"], "wheeled");
/// assert_eq!(json["units"]["drawbar_pull"], "lb");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
impl Serialize for Report {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        ReportJson {
            unit_system: self.units.as_str(),
            units: Units(self.units),
            vehicles: self
                .vehicles
                .iter()
                .map(|vehicle| VehicleJson {
                    name: &vehicle.name,
                    kind: vehicle.kind,
                    rows: Values {
                        report: self,
                        vehicle,
                        rows: &Row::SPREADSHEET,
                    },
                    beyond: Values {
                        report: self,
                        vehicle,
                        rows: &Row::BEYOND,
                    },
                    verdict: &vehicle.verdict,
                    warnings: &vehicle.warnings,
                })
                .collect(),
            pulls_most: self.best_pull().map(|v| v.name.as_str()),
            notes: self.remarks(),
        }
        .serialize(serializer)
    }
}

/// The shape of a report's JSON.
#[derive(serde::Serialize)]
struct ReportJson<'a> {
    unit_system: &'static str,
    units: Units,
    vehicles: Vec<VehicleJson<'a>>,
    pulls_most: Option<&'a str>,
    notes: Vec<String>,
}

/// The shape of one vehicle's JSON.
#[derive(serde::Serialize)]
struct VehicleJson<'a> {
    name: &'a str,
    #[serde(serialize_with = "kind_name")]
    kind: Kind,
    rows: Values<'a>,
    beyond: Values<'a>,
    verdict: &'a Verdict,
    warnings: &'a [String],
}

fn kind_name<S: Serializer>(kind: &Kind, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_str(kind.as_str())
}

/// Every row's unit in a unit system, keyed by the row's JSON key in the spreadsheet's order.
struct Units(UnitSystem);

impl Serialize for Units {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_map(Row::ALL.iter().map(|row| (row.key(), row.unit_in(self.0))))
    }
}

/// A vehicle's present rows among `rows`, in the report's unit system, keyed by JSON key.
struct Values<'a> {
    report: &'a Report,
    vehicle: &'a VehicleReport,
    rows: &'a [Row],
}

impl Serialize for Values<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(None)?;
        for &row in self.rows {
            if let Some(value) = self.report.value(self.vehicle, row) {
                map.serialize_entry(row.key(), &value)?;
            }
        }
        map.end()
    }
}

/// The soil catalogue as a text table: each entry's name, values in their published units and
/// source (what `bdtm soils` prints).
///
/// ```
/// let table = bekker_report::render_catalogue();
/// assert!(table.lines().any(|line| line.starts_with("dry-sand-lll")));
/// ```
pub fn render_catalogue() -> String {
    let mut out = String::from(
        "Soil catalogue (Bekker values as tabulated by Wong; K1, K2 not tabulated: the paper's 0.3 /in and 2 apply)\n\n",
    );
    let _ = writeln!(
        out,
        "{:<22}{:>6}{:>9}{:>9}{:>7}{:>7}{:>6}  units (kc, kphi, c, K)",
        "name", "n", "kc", "kphi", "c", "phi", "K"
    );
    for entry in CATALOGUE {
        let [kc, kphi, c, k] = entry.native_units();
        let k_value = entry
            .shear_modulus_k
            .map_or_else(|| "-".to_owned(), |k| k.to_string());
        let _ = writeln!(
            out,
            "{:<22}{:>6}{:>9}{:>9}{:>7}{:>7}{:>6}  {kc}, {kphi}, {c}, {k}",
            entry.name,
            entry.n,
            entry.kc,
            entry.kphi,
            entry.cohesion,
            entry.friction_angle_deg,
            k_value
        );
        let native = match entry.native {
            NativeUnits::Imperial => "imperial",
            NativeUnits::Si => "SI",
        };
        let _ = writeln!(
            out,
            "{:<22}{} ({native}); {}",
            "", entry.description, entry.source
        );
    }
    out
}

/// The soil catalogue as serde data, what `bdtm soils --format json` prints: a list of
/// entries, each with its name, description, values in their published units (and those
/// units), and its source.
///
/// ```
/// let json = serde_json::to_value(bekker_report::Catalogue)?;
/// let lll = json.as_array().unwrap().iter().find(|e| e["name"] == "dry-sand-lll").unwrap();
/// assert_eq!(lll["native_units"], "imperial");
/// assert_eq!(lll["units"]["kphi"], "lb/in^(n+2)");
/// # Ok::<(), serde_json::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Catalogue;

/// One catalogue entry's JSON.
#[derive(serde::Serialize)]
struct CatalogueJson {
    name: &'static str,
    description: &'static str,
    native_units: &'static str,
    n: f64,
    kc: f64,
    kphi: f64,
    cohesion: f64,
    friction_angle_deg: f64,
    shear_modulus_k: Option<f64>,
    units: CatalogueUnits,
    source: &'static str,
}

/// The units of a catalogue entry's numbers.
#[derive(serde::Serialize)]
struct CatalogueUnits {
    kc: &'static str,
    kphi: &'static str,
    cohesion: &'static str,
    friction_angle_deg: &'static str,
    shear_modulus_k: &'static str,
}

impl Serialize for Catalogue {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(CATALOGUE.iter().map(|entry| {
            let [kc, kphi, cohesion, k] = entry.native_units();
            CatalogueJson {
                name: entry.name,
                description: entry.description,
                native_units: match entry.native {
                    NativeUnits::Imperial => "imperial",
                    NativeUnits::Si => "si",
                },
                n: entry.n,
                kc: entry.kc,
                kphi: entry.kphi,
                cohesion: entry.cohesion,
                friction_angle_deg: entry.friction_angle_deg,
                shear_modulus_k: entry.shear_modulus_k,
                units: CatalogueUnits {
                    kc,
                    kphi,
                    cohesion,
                    friction_angle_deg: "deg",
                    shear_modulus_k: k,
                },
                source: entry.source,
            }
        }))
    }
}

/// Quotes a CSV field when it holds a comma, a quote or a line break (RFC 4180).
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// `text` with the five characters that HTML gives a meaning escaped, control characters as
/// spaces.
fn html_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Escapes the characters that would break a Markdown table cell.
fn markdown_escape(text: &str) -> String {
    text.replace('|', "\\|")
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}
