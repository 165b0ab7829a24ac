//! Arbitrary bytes through scenario parsing (TOML and JSON), validation, evaluation and every
//! output format. Nothing may panic, and no rendered output may hold NaN or an infinity.

#![no_main]

use bekker_files::{FileFormat, parse_scenario};
use bekker_report::evaluate;
use libfuzzer_sys::fuzz_target;

fn assert_finite_text(text: &str) {
    for word in text.split(|c: char| c.is_whitespace() || c == ',' || c == '|' || c == '"') {
        assert!(
            !matches!(word, "NaN" | "inf" | "-inf" | "nan"),
            "non-finite number in output: {text}"
        );
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for format in [FileFormat::Toml, FileFormat::Json] {
        let Ok(scenario) = parse_scenario(text, format) else {
            continue;
        };
        let Ok(report) = evaluate(&scenario) else {
            continue;
        };
        assert_finite_text(&report.render_text());
        assert_finite_text(&report.render_markdown());
        assert_finite_text(&report.render_csv());
        let json = serde_json::to_string(&report).expect("a report serialises");
        assert_finite_text(&json);
        for vehicle in &report.vehicles {
            for (_, value) in vehicle.rows.iter() {
                assert!(value.is_finite());
            }
        }
    }
});
