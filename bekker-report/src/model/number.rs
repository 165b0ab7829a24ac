//! Numbers as the reports print them.

/// Significant digits of the text and Markdown tables: the spreadsheet printed five or six,
/// and six keep the tables stable across machines (f64 differences sit ten digits further
/// down). JSON and CSV carry every digit.
pub const SIGNIFICANT_DIGITS: usize = 6;

/// Formats `value` with `digits` significant digits, without trailing zeros (`0.58865`,
/// `549.615`, `-12.0528`), in scientific notation below 1e-5 and from 1e15 on (`8.88e-16`);
/// zero prints as `0`.
///
/// ```
/// use bekker_report::format_significant;
/// assert_eq!(format_significant(549.6152422706632, 6), "549.615");
/// assert_eq!(format_significant(0.000123456789, 3), "0.000123");
/// assert_eq!(format_significant(-0.0, 6), "0");
/// assert_eq!(format_significant(8.881784197001252e-16, 3), "8.88e-16");
/// assert_eq!(format_significant(9.122541603630855e305, 6), "9.12254e305");
/// ```
pub fn format_significant(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return if value.is_finite() {
            "0".to_owned()
        } else {
            value.to_string()
        };
    }
    let digits = digits.max(1);
    // Round first, so that 9.999996 becomes 10 with the decimals of 10.
    let rounded: f64 = format!("{value:.*e}", digits - 1).parse().unwrap_or(value);
    let magnitude = rounded.abs().log10().floor() as i64;
    if !(-5..15).contains(&magnitude) {
        // Scientific notation far from 1 (`9.12254e305`, `8.88e-16`), so that no number
        // prints as hundreds of digits.
        let text = format!("{rounded:.*e}", digits - 1);
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        let mantissa = if mantissa.contains('.') {
            mantissa.trim_end_matches('0').trim_end_matches('.')
        } else {
            mantissa
        };
        return format!("{mantissa}e{exponent}");
    }
    let decimals = (digits as i64 - 1 - magnitude).max(0) as usize;
    let mut text = format!("{rounded:.decimals$}");
    if text.contains('.') {
        let trimmed = text.trim_end_matches('0').trim_end_matches('.').len();
        text.truncate(trimmed);
    }
    if text == "-0" { "0".to_owned() } else { text }
}
