//! The server's rows of docs/errors.md, read by the server's unit tests
//! (`src/cli/serve/api.rs`) and its integration tests (`tests/serve.rs`) alike.

/// The rows (status, field, message) of docs/errors.md's section on the server.
pub fn documented() -> Vec<(u16, String, String)> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/errors.md");
    let doc = std::fs::read_to_string(path).unwrap();
    let (_, server) = doc.split_once("## The calculator's server").unwrap();
    server
        .lines()
        .filter_map(|line| {
            let cells: Vec<&str> = line.split(" | ").collect();
            let status = cells.first()?.trim_start_matches("| ").parse().ok()?;
            let unquote = |cell: &str| cell.trim_matches('`').to_owned();
            Some((status, unquote(cells[1]), unquote(cells[2])))
        })
        .collect()
}

/// Asserts that an error answer (its status and `{"error", "field"}` body) is a row.
pub fn assert_documented(status: u16, body: &str) {
    let json: serde_json::Value =
        serde_json::from_str(body).unwrap_or_else(|e| panic!("{e}: {body}"));
    let row = (
        status,
        json["field"].as_str().unwrap_or_default().to_owned(),
        json["error"].as_str().unwrap_or_default().to_owned(),
    );
    assert!(
        documented().contains(&row),
        "{row:?} is not in docs/errors.md"
    );
}
