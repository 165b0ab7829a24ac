//! The page's files, compiled into the binary: the calculator needs nothing from the disk or
//! the internet.

/// The scenario the page opens with: the paper's spreadsheet case, as
/// examples/spreadsheet.toml has it (a test keeps the two equal).
pub(crate) const DEFAULT_SCENARIO: &str = include_str!("../../../web/default.toml");

/// The media type and text of the page's file `name`.
pub(crate) fn asset(name: &str) -> Option<(&'static str, &'static str)> {
    match name {
        "index.html" => Some((
            "text/html; charset=utf-8",
            include_str!("../../../web/index.html"),
        )),
        "app.js" => Some((
            "text/javascript; charset=utf-8",
            include_str!("../../../web/app.js"),
        )),
        "favicon.svg" => Some(("image/svg+xml", include_str!("../../../web/favicon.svg"))),
        "style.css" => Some((
            "text/css; charset=utf-8",
            include_str!("../../../web/style.css"),
        )),
        _ => None,
    }
}
