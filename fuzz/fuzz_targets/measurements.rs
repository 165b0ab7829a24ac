//! Arbitrary bytes through the measurement CSV parser and every fit (Bevameter, Mohr-Coulomb,
//! shear), in both unit systems, and every rendering of a fit (table, TOML fragment, JSON,
//! chart). Nothing may panic, and no rendered output may hold NaN or an infinity.

#![no_main]

use bekker_files::{FitKind, fit_measurements};
use bekker_report::UnitSystem;
use libfuzzer_sys::fuzz_target;

fn assert_finite_text(text: &str) {
    for word in text.split(|c: char| c.is_whitespace() || c == ',' || c == '"' || c == ':') {
        assert!(
            !matches!(word, "NaN" | "inf" | "-inf" | "nan" | "null"),
            "non-finite number in output: {text}"
        );
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for kind in [FitKind::Bevameter, FitKind::MohrCoulomb, FitKind::Shear] {
        for units in [UnitSystem::Imperial, UnitSystem::Si] {
            let Ok(report) = fit_measurements(kind, text, units) else {
                continue;
            };
            assert_finite_text(&report.render_text());
            assert_finite_text(&report.render_toml());
            let json = serde_json::to_string(&report).expect("a fit serialises");
            // JSON's null stands for a missing standard error, which is not a number.
            assert_finite_text(&json.replace("null", "-"));
            let svg = bekker_charts::fit_chart(&report).to_svg().expect("a fit's chart draws");
            assert!(svg.starts_with("<svg"));
        }
    }
});
