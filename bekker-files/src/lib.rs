//! # bekker-files
//!
//! One job: read and write the text forms of Bekker's Derived Terramechanics Model (BDTM)
//! inputs. Scenario files in TOML or JSON, in imperial or SI units, with their `[uncertainty]`
//! table ([`parse_scenario`], [`parse_scenario_and_uncertainty`]); a scenario converted
//! between unit systems ([`convert_scenario`]); and field measurements in CSV (plate sinkage,
//! shear strength, shear displacement) fitted to soil parameters ([`fit_measurements`]). The
//! crate reads text and returns the model types of `bekker-report`; it opens no file itself.
//!
//! ## Units
//! A file's numbers are in the unit system it names (`units = "imperial"`: inches, pounds-force,
//! psi, lb/in^(n+1) and lb/in^(n+2); `"si"`: metres, newtons, pascals, N/m^(n+1) and
//! N/m^(n+2)), degrees for angles; they are converted to the model's internal system
//! (inches, pounds-force, psi, degrees) at this boundary and nowhere else.
//!
//! ## Invariants
//! - A file names its unit system once; every number is checked in the file's own units, so
//!   an error names the field by its path in the file (`vehicle[1].width`), the value as
//!   written and the range allowed in those units, and is converted afterwards.
//! - Unknown and repeated keys are errors, with the closest known key where one is close.
//! - Converting a scenario to the other unit system and back reproduces its report within
//!   [`CONVERSION_TOLERANCE`].
//!
//! ```
//! use bekker_files::{FileFormat, parse_scenario};
//!
//! let text = r#"
//! units = "si"
//! [soil]
//! catalogue = "lete-sand"
//! [operating]
//! slip = 0.2
//! [[vehicle]]
//! name = "rover"
//! kind = "wheeled"
//! weight = 1500
//! width = 0.1
//! length = 0.08
//! axles = 3
//! "#;
//! let scenario = parse_scenario(text, FileFormat::Toml)?;
//! let report = bekker_report::evaluate(&scenario)?;
//! assert_eq!(report.vehicles[0].name, "rover");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod file;
mod measure;

pub use file::{
    CONVERSION_TOLERANCE, FileFormat, ScenarioError, convert_scenario, field_units, parse_scenario,
    parse_scenario_and_uncertainty, scenario_schema, scenario_toml, scenario_tree,
};
pub use measure::{
    FitKind, FitReport, FittedParameter, MeasurementError, fit_measurements,
    fit_measurements_delimited,
};
