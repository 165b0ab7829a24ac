//! The calculator's routes: a request (method, path, query, body) to its answer, with no
//! network in sight, so that every route is one function of its input.
//!
//! Each answer is what the command line prints for the same input: `POST /api/evaluate` is
//! `bdtm run FILE --format json` byte for byte, `/api/chart/KIND` the SVG of `bdtm chart`,
//! `/api/risk` the JSON of `bdtm risk`, `/api/soils` that of `bdtm soils --format json`.
//! Errors are `{"error": MESSAGE, "field": PATH}` with the command line's message (without
//! the file name a file would have) and the path of the field it is about.

use std::borrow::Cow;

use bekker_charts::{ChartKind, chart_of_vehicle};
use bekker_files::{
    FileFormat, ScenarioError, convert_scenario, parse_scenario_and_uncertainty, scenario_toml,
    scenario_tree,
};
use bekker_report::{Catalogue, ReportError, Scenario, Uncertainty, UnitSystem, evaluate};
use bekker_study::{Risk, RiskError, RiskOptions};

use serde_json::json;

use super::super::args::Peak;
use super::super::run;
use super::assets;

/// The largest request body, in bytes: 256 KiB (a larger one is answered 413), some twice
/// the largest scenario a request may evaluate (64 vehicles with every key: ~100 KB), so that
/// parsing a body stays near 50 ms and ~40 MB.
pub(crate) const MAX_BODY: usize = 256 << 10;

/// The most vehicles one request may evaluate: enough for any comparison a page shows, and
/// few enough that every answer comes in well under 50 ms.
pub(crate) const MAX_VEHICLES: usize = 64;

/// The most vehicles a chart may draw (a line each, or a chart each).
pub(crate) const MAX_CHART_VEHICLES: usize = 16;

/// The most evaluations (samples × vehicles × evaluations per sample) one `/api/risk`
/// request may ask for: 20 ms or less of work on one core.
pub(crate) const MAX_RISK_EVALUATIONS: u64 = 10_000;

/// The most draws one `/api/risk` request may redraw (outside an allowed range): a redraw
/// costs ~0.4 µs, so this bounds the draws' work at ~10 ms, whatever the distributions.
pub(crate) const MAX_RISK_REDRAWS: u64 = 25_000;

/// The most parameters a query may give.
pub(crate) const MAX_QUERY_PARAMETERS: usize = 16;

/// The samples `/api/risk` draws when the request does not say.
pub(crate) const DEFAULT_RISK_SAMPLES: u64 = 2_000;

/// An answer: status, content type, body and extra headers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Reply {
    /// The HTTP status.
    pub(crate) status: u16,
    /// The body's media type.
    pub(crate) content_type: &'static str,
    /// The body.
    pub(crate) body: String,
    /// Other headers (name, value).
    pub(crate) headers: Vec<(&'static str, String)>,
}

const JSON: &str = "application/json";

impl Reply {
    fn ok(content_type: &'static str, body: String) -> Reply {
        Reply {
            status: 200,
            content_type,
            body,
            headers: Vec::new(),
        }
    }

    /// An error answer: `{"error": message, "field": field}`.
    pub(crate) fn error(status: u16, message: &str, field: &str) -> Reply {
        let body = json!({ "error": message, "field": field });
        Reply {
            status,
            content_type: JSON,
            body: format!("{body}\n"),
            headers: Vec::new(),
        }
    }

    fn bad(message: impl std::fmt::Display, field: &str) -> Reply {
        Reply::error(400, &message.to_string(), field)
    }
}

/// A request as the routes see it.
pub(crate) struct Request<'a> {
    /// `GET`, `POST`, …
    pub(crate) method: &'a str,
    /// The path and query (`/api/chart/dpw-vs-k?index=1`), as sent (percent-encoded).
    pub(crate) url: &'a str,
    /// The Host header, if any.
    pub(crate) host: Option<&'a str>,
    /// The Origin header, if any (a browser sends it with every POST and every cross-origin
    /// request).
    pub(crate) origin: Option<&'a str>,
    /// The Content-Type header, if any.
    pub(crate) content_type: Option<&'a str>,
    /// The body.
    pub(crate) body: &'a [u8],
}

/// The names the server answers to: `Host` values (`name:port`, lower case). A page of
/// another site can make a browser send requests to the calculator (a form's blind POST),
/// and a name of that site that resolves to this machine (DNS rebinding) can even read the
/// answers: only a loopback name or the address the server was started on is answered, and
/// a request whose Origin is not one of these is refused.
#[derive(Debug, Clone)]
pub(crate) struct Site {
    hosts: Vec<String>,
    /// The port, for a server on every address (`--host 0.0.0.0`), which answers any
    /// address of this machine by number too: a name of another site can resolve to this
    /// machine (DNS rebinding), an address literal is no other site's.
    any_address: Option<u16>,
}

impl Site {
    /// The names of a server started on `host` (as given to `--host`) at `port`.
    pub(crate) fn new(host: &str, port: u16) -> Site {
        let bare = host.trim_start_matches('[').trim_end_matches(']');
        let given = if bare.contains(':') {
            format!("[{bare}]")
        } else {
            bare.to_owned()
        };
        let mut hosts: Vec<String> = ["localhost", "127.0.0.1", "[::1]", given.as_str()]
            .iter()
            .map(|name| format!("{}:{port}", name.to_ascii_lowercase()))
            .collect();
        if port == 80 {
            let bare: Vec<String> = hosts
                .iter()
                .map(|h| h.trim_end_matches(":80").to_owned())
                .collect();
            hosts.extend(bare);
        }
        // The address started on is often one of the loopback names already.
        let mut seen = Vec::new();
        hosts.retain(|h| {
            let new = !seen.contains(h);
            seen.push(h.clone());
            new
        });
        let any_address = bare
            .parse::<std::net::IpAddr>()
            .is_ok_and(|ip| ip.is_unspecified())
            .then_some(port);
        Site { hosts, any_address }
    }

    /// Whether `host` (a Host header's value, or an origin's) names this server.
    fn names(&self, host: &str) -> bool {
        let host = host.trim().to_ascii_lowercase();
        self.hosts.contains(&host)
            || self.any_address.is_some_and(|port| {
                host.parse::<std::net::SocketAddr>()
                    .is_ok_and(|a| a.port() == port)
                    || (port == 80 && host.parse::<std::net::IpAddr>().is_ok())
            })
    }

    /// The answer to a request that its head alone refuses (a foreign Host or Origin, a
    /// POST that does not send a scenario), if it is refused: what the server answers
    /// before it reads the body.
    pub(crate) fn refuses(
        &self,
        method: &str,
        host: Option<&str>,
        origin: Option<&str>,
        content_type: Option<&str>,
    ) -> Option<Reply> {
        let head = Request {
            method,
            url: "",
            host,
            origin,
            content_type,
            body: b"",
        };
        if let Err(reply) = self.admits(&head) {
            return Some(reply);
        }
        (method == "POST")
            .then(|| scenario_format(content_type).err())
            .flatten()
    }

    /// Refuses a request without a Host, for another name, or from another origin.
    fn admits(&self, request: &Request) -> Result<(), Reply> {
        let Some(host) = request.host else {
            return Err(Reply::bad("the request has no Host header", "(request)"));
        };
        if !self.names(host) {
            return Err(Reply::error(
                403,
                &format!(
                    "Host {host:?} is not this calculator's: it answers {} only",
                    self.hosts.join(", ")
                ),
                "(request)",
            ));
        }
        match request.origin {
            Some(origin) if !self.is_own(origin) => Err(Reply::error(
                403,
                &format!(
                    "requests from {origin:?} are refused: the calculator answers its own page only"
                ),
                "(request)",
            )),
            _ => Ok(()),
        }
    }

    fn is_own(&self, origin: &str) -> bool {
        origin
            .strip_prefix("http://")
            .is_some_and(|host| self.names(host))
    }
}

/// The answer to `request`, made to `site`.
pub(crate) fn handle(site: &Site, request: &Request) -> Reply {
    if let Err(reply) = site.admits(request) {
        return reply;
    }
    let (path, query) = request.url.split_once('?').unwrap_or((request.url, ""));
    let (path, query) = match (decoded(path, "path"), Query::parse(query)) {
        (Ok(path), Ok(query)) => (path, query),
        (Err(reply), _) | (_, Err(reply)) => return reply,
    };
    let path = path.as_ref();
    let route = match path {
        "/" | "/index.html" => Route::Get(Get::Asset("index.html")),
        "/app.js" => Route::Get(Get::Asset("app.js")),
        "/style.css" => Route::Get(Get::Asset("style.css")),
        "/favicon.svg" => Route::Get(Get::Asset("favicon.svg")),
        "/api/soils" => Route::Get(Get::Soils),
        "/api/units" => Route::Get(Get::Units),
        "/api/schema" => Route::Get(Get::Schema),
        "/api/default" => Route::Get(Get::Default),
        "/api/evaluate" => Route::Post(Post::Evaluate),
        "/api/risk" => Route::Post(Post::Risk),
        "/api/scenario" => Route::Post(Post::Scenario),
        _ => match path.strip_prefix("/api/chart/") {
            Some(kind) => match ChartKind::ALL.into_iter().find(|k| k.name() == kind) {
                Some(kind) => Route::Post(Post::Chart(kind)),
                None => {
                    let names: Vec<&str> = ChartKind::ALL.iter().map(|k| k.name()).collect();
                    return Reply::error(
                        404,
                        &format!("no chart {kind:?}: the charts are {}", names.join(", ")),
                        "(url)",
                    );
                }
            },
            None => {
                return Reply::error(404, &format!("no such page or route: {path}"), "(url)");
            }
        },
    };
    let reply = match (route, request.method) {
        (Route::Get(get), "GET" | "HEAD") => get_route(get, &query),
        (Route::Post(post), "POST") => post_route(post, &query, request),
        (route, method) => {
            let allowed = match route {
                Route::Get(_) => "GET, HEAD",
                Route::Post(_) => "POST",
            };
            let mut reply = Reply::error(
                405,
                &format!("{method} is not allowed on {path}: use {allowed}"),
                "(method)",
            );
            reply.headers.push(("Allow", allowed.to_owned()));
            return reply;
        }
    };
    match query.unused().filter(|_| reply.status == 200) {
        Some(name) => Reply::bad(
            format!("{path} takes no query parameter {name:?}"),
            &format!("(query).{name}"),
        ),
        None => reply,
    }
}

enum Route {
    Get(Get),
    Post(Post),
}

enum Get {
    Asset(&'static str),
    Soils,
    Units,
    Schema,
    Default,
}

enum Post {
    Evaluate,
    Chart(ChartKind),
    Risk,
    Scenario,
}

fn get_route(get: Get, query: &Query) -> Reply {
    match get {
        Get::Asset(name) => match assets::asset(name) {
            Some((content_type, body)) => Reply::ok(content_type, body.to_owned()),
            None => Reply::error(404, &format!("no such page: /{name}"), "(url)"),
        },
        Get::Soils => json_reply(&Catalogue),
        Get::Units => match query.units("system") {
            Ok(system) => json_reply(&bekker_files::field_units(
                system.unwrap_or(UnitSystem::Imperial),
            )),
            Err(reply) => reply,
        },
        Get::Schema => match query.units("system") {
            Ok(system) => json_reply(&bekker_files::scenario_schema(
                system.unwrap_or(UnitSystem::Imperial),
            )),
            Err(reply) => reply,
        },
        Get::Default => match scenario_tree(assets::DEFAULT_SCENARIO, FileFormat::Toml) {
            Ok(tree) => json_reply(&tree),
            Err(e) => Reply::error(500, &e.to_string(), "(file)"),
        },
    }
}

/// The format of a POST's scenario by its Content-Type. A scenario is JSON or TOML and says
/// which: a cross-site form can send text/plain or form data without the browser asking
/// first, never these.
fn scenario_format(content_type: Option<&str>) -> Result<FileFormat, Reply> {
    let media = content_type.map(|t| {
        t.split(';')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_lowercase()
    });
    match media.as_deref() {
        Some("application/json") => Ok(FileFormat::Json),
        Some("application/toml") => Ok(FileFormat::Toml),
        _ => Err(Reply::error(
            415,
            &format!(
                "Content-Type {:?} is not a scenario's: send application/json or application/toml",
                content_type.unwrap_or("")
            ),
            "(request)",
        )),
    }
}

fn post_route(post: Post, query: &Query, request: &Request) -> Reply {
    let format = match scenario_format(request.content_type) {
        Ok(format) => format,
        Err(reply) => return reply,
    };
    let Ok(text) = std::str::from_utf8(request.body) else {
        return Reply::bad("the body is not UTF-8 text", "(body)");
    };
    let answer = match post {
        Post::Scenario => scenario_route(text, format, query),
        Post::Evaluate => evaluate_route(text, format, query),
        Post::Chart(kind) => chart_route(kind, text, format, query),
        Post::Risk => risk_route(text, format, query),
    };
    answer.unwrap_or_else(|reply| reply)
}

/// `POST /api/evaluate`: the report in the format the query names (JSON by default).
fn evaluate_route(text: &str, format: FileFormat, query: &Query) -> Result<Reply, Reply> {
    let (scenario, _) = read(text, format, MAX_VEHICLES)?;
    let scenario = with_peak(scenario, query)?;
    let report = evaluate(&scenario).map_err(|e| report_error(&e, &scenario))?;
    Ok(match query.text("format").unwrap_or("json") {
        "json" => json_reply(&report),
        "html" => Reply::ok("text/html; charset=utf-8", report.render_html()),
        "table" => Reply::ok("text/plain; charset=utf-8", report.render_text()),
        "markdown" => Reply::ok("text/markdown; charset=utf-8", report.render_markdown()),
        "csv" => Reply::ok("text/csv; charset=utf-8", report.render_csv()),
        other => Reply::bad(
            format!(
                "format = {other:?} is out of range: allowed json, html, table, markdown or csv"
            ),
            "(query).format",
        ),
    })
}

/// `POST /api/chart/KIND`: the SVG of the chart (or, with `format=csv`, the CSV of its
/// points), for the vehicle `index` of a chart drawn per vehicle.
fn chart_route(
    kind: ChartKind,
    text: &str,
    format: FileFormat,
    query: &Query,
) -> Result<Reply, Reply> {
    let (scenario, _) = read(text, format, MAX_CHART_VEHICLES)?;
    let scenario = with_peak(scenario, query)?;
    let index = query.number("index", 0, u64::MAX, "")?.unwrap_or(0);
    let count = scenario.vehicles.len();
    let per_vehicle = kind.per_vehicle();
    let at = usize::try_from(index).unwrap_or(usize::MAX);
    let file = chart_of_vehicle(&scenario, kind, at).map_err(|e| {
        let field = match e.field(&scenario) {
            f if f == "index" => "(query).index".to_owned(),
            f => f,
        };
        Reply::bad(e.message(kind, scenario.units), &field)
    })?;
    let mut reply = match query.text("format").unwrap_or("svg") {
        "svg" => Reply::ok("image/svg+xml", file.svg),
        "csv" => Reply::ok("text/csv; charset=utf-8", file.csv),
        other => {
            return Err(Reply::bad(
                format!("format = {other:?} is out of range: allowed svg or csv"),
                "(query).format",
            ));
        }
    };
    reply.headers.push((
        "X-Chart-Count",
        if per_vehicle { count } else { 1 }.to_string(),
    ));
    reply.headers.push(("X-Chart-Stem", file.stem));
    Ok(reply)
}

/// `POST /api/scenario`: the scenario's tree in the unit system `units` (default its own),
/// with the catalogue soil's values written out when `expand=true`, as JSON or (`format=toml`)
/// as the text of a TOML scenario file.
fn scenario_route(text: &str, format: FileFormat, query: &Query) -> Result<Reply, Reply> {
    let tree = scenario_tree(text, format).map_err(|e| scenario_error(&e))?;
    // A conversion evaluates nothing, but is bounded as the evaluation is.
    let vehicles = tree
        .get("vehicle")
        .and_then(|v| v.as_array())
        .map_or(0, Vec::len);
    at_most(vehicles, MAX_VEHICLES)?;
    let units = match query.units("units")? {
        Some(units) => units,
        None => match tree.get("units").and_then(|u| u.as_str()) {
            Some("si") => UnitSystem::Si,
            _ => UnitSystem::Imperial,
        },
    };
    let expand = query.flag("expand", false)?;
    let converted = convert_scenario(&tree, units, expand).map_err(|e| scenario_error(&e))?;
    Ok(match query.text("format").unwrap_or("json") {
        "json" => json_reply(&converted),
        "toml" => {
            let text = scenario_toml(&converted).map_err(|e| scenario_error(&e))?;
            Reply::ok("application/toml; charset=utf-8", text)
        }
        other => Reply::bad(
            format!("format = {other:?} is out of range: allowed json or toml"),
            "(query).format",
        ),
    })
}

/// `POST /api/risk`: `bdtm risk`'s JSON for the scenario's `[uncertainty]` table, on the
/// global thread pool that every request shares, with `samples` (default 2,000) bounded so that the work stays under
/// [`MAX_RISK_EVALUATIONS`], `seed` (default 1) and `sobol` (default true).
fn risk_route(text: &str, format: FileFormat, query: &Query) -> Result<Reply, Reply> {
    let (scenario, uncertainty) = read(text, format, MAX_CHART_VEHICLES)?;
    let vehicles = scenario.vehicles.len() as u64;
    let inputs = uncertainty.inputs.len() as u64;
    let sobol = query.flag("sobol", true)?;
    let per_sample = vehicles * if sobol { inputs + 2 } else { 1 };
    let most = MAX_RISK_EVALUATIONS / per_sample.max(1);
    let per = if sobol { "(inputs + 2)" } else { "1" };
    if most < RiskOptions::MIN_SAMPLES {
        // Even the fewest samples a run takes would exceed the budget.
        return Err(Reply::bad(
            format!(
                "{vehicles} vehicles x {per} = {per_sample} evaluations a sample: even {} samples exceed the {MAX_RISK_EVALUATIONS} evaluations the server makes a request; send fewer vehicles or uncertain inputs, or sobol=false (bdtm risk takes any number)",
                RiskOptions::MIN_SAMPLES
            ),
            "(body)",
        ));
    }
    let why = format!(
        " (the server evaluates at most {MAX_RISK_EVALUATIONS} rows a request: samples x vehicles x {per} with these inputs; bdtm risk takes any number)"
    );
    let samples = query
        .number("samples", 10, most, &why)?
        .unwrap_or(DEFAULT_RISK_SAMPLES.min(most));
    let seed = query.number("seed", 0, u64::MAX, "")?.unwrap_or(1);
    let risk = Risk::new(scenario, &uncertainty).map_err(|e| risk_error(&e))?;
    let options = RiskOptions {
        samples,
        seed,
        sobol,
        target_width: None,
        max_redraws: Some(MAX_RISK_REDRAWS),
    };
    // On the global pool, which every request shares (no pool is built per request).
    let report = risk.run(&options, None).map_err(|e| risk_error(&e))?;
    Ok(json_reply(&report))
}

/// Reads a scenario with its uncertainty, refusing more than `most` vehicles.
fn read(text: &str, format: FileFormat, most: usize) -> Result<(Scenario, Uncertainty), Reply> {
    let (scenario, uncertainty) =
        parse_scenario_and_uncertainty(text, format).map_err(|e| scenario_error(&e))?;
    at_most(scenario.vehicles.len(), most)?;
    Ok((scenario, uncertainty))
}

/// Refuses more than `most` vehicles a request.
fn at_most(vehicles: usize, most: usize) -> Result<(), Reply> {
    if vehicles > most {
        return Err(Reply::bad(
            format!(
                "vehicle: {vehicles} vehicles, the server takes at most {most} a request (bdtm run takes any number)"
            ),
            "vehicle",
        ));
    }
    Ok(())
}

/// The scenario with the peak rule the query's `peak` names, as `bdtm run --peak` sets it.
fn with_peak(scenario: Scenario, query: &Query) -> Result<Scenario, Reply> {
    let peak = match query.text("peak").unwrap_or("analytic") {
        "analytic" => Peak::Analytic,
        "spreadsheet" => Peak::Spreadsheet,
        other => {
            return Err(Reply::bad(
                format!("peak = {other:?} is out of range: allowed analytic or spreadsheet"),
                "(query).peak",
            ));
        }
    };
    Ok(run::with_peak(scenario, peak))
}

fn json_reply(value: &impl serde::Serialize) -> Reply {
    match serde_json::to_string_pretty(value) {
        Ok(mut text) => {
            text.push('\n');
            Reply::ok(JSON, text)
        }
        Err(e) => Reply::error(500, &format!("cannot write JSON: {e}"), "(body)"),
    }
}

fn scenario_error(error: &ScenarioError) -> Reply {
    Reply::bad(error, &error.path())
}

/// A report's error as the command line words it (in the scenario's units), with the field
/// it is about.
fn report_error(error: &ReportError, scenario: &Scenario) -> Reply {
    Reply::bad(error.in_units(scenario.units), &error.field(scenario))
}

fn risk_error(error: &RiskError) -> Reply {
    let field = match error {
        RiskError::Entry { entry, .. } => format!("uncertainty.\"{entry}\""),
        RiskError::Correlation { .. } => "uncertainty.correlation".to_owned(),
        RiskError::Option { .. } => "(query).samples".to_owned(),
        _ => "uncertainty".to_owned(),
    };
    Reply::bad(error, &field)
}

/// The percent-decoded text of a URL's part (RFC 3986: `%2D` is `-`; a `+` stays a `+`).
fn decoded<'a>(part: &'a str, what: &str) -> Result<Cow<'a, str>, Reply> {
    percent_encoding::percent_decode_str(part)
        .decode_utf8()
        .map_err(|_| {
            Reply::bad(
                format!("the {what} {part:?} is not UTF-8 once decoded"),
                "(url)",
            )
        })
}

/// A URL's query: `name=value` pairs, percent-decoded, each read at most once, the rest
/// refused.
struct Query<'a> {
    pairs: Vec<(Cow<'a, str>, Cow<'a, str>)>,
    read: std::cell::RefCell<Vec<&'a str>>,
}

impl<'a> Query<'a> {
    fn parse(query: &'a str) -> Result<Query<'a>, Reply> {
        let mut pairs: Vec<(Cow<'a, str>, Cow<'a, str>)> = Vec::new();
        for pair in query.split('&').filter(|p| !p.is_empty()) {
            // No route reads more than a few: a bound keeps the duplicate check short.
            if pairs.len() == MAX_QUERY_PARAMETERS {
                return Err(Reply::bad(
                    format!("the query has more than {MAX_QUERY_PARAMETERS} parameters"),
                    "(url)",
                ));
            }
            let (name, value) = pair.split_once('=').unwrap_or((pair, ""));
            let (name, value) = (decoded(name, "query")?, decoded(value, "query")?);
            if pairs.iter().any(|(n, _)| *n == name) {
                return Err(Reply::bad(
                    format!("the query gives {name:?} twice"),
                    &format!("(query).{name}"),
                ));
            }
            pairs.push((name, value));
        }
        Ok(Query {
            pairs,
            read: std::cell::RefCell::new(Vec::new()),
        })
    }

    fn text(&self, name: &'a str) -> Option<&str> {
        self.read.borrow_mut().push(name);
        self.pairs
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.as_ref())
    }

    /// The whole number `name` in [low, high], if given; `why` follows the range in the
    /// error.
    fn number(&self, name: &'a str, low: u64, high: u64, why: &str) -> Result<Option<u64>, Reply> {
        let Some(text) = self.text(name) else {
            return Ok(None);
        };
        let digits = !text.is_empty() && text.bytes().all(|b| b.is_ascii_digit());
        match text.parse::<u64>() {
            Ok(n) if digits && (low..=high).contains(&n) => Ok(Some(n)),
            _ => Err(Reply::bad(
                format!(
                    "{name} = {text:?} is out of range: allowed a whole number in [{low}, {high}]{why}"
                ),
                &format!("(query).{name}"),
            )),
        }
    }

    /// The flag `name`, `default` when not given.
    fn flag(&self, name: &'a str, default: bool) -> Result<bool, Reply> {
        match self.text(name) {
            None => Ok(default),
            Some("false") => Ok(false),
            Some("true") => Ok(true),
            Some(other) => Err(Reply::bad(
                format!("{name} = {other:?} is out of range: allowed true or false"),
                &format!("(query).{name}"),
            )),
        }
    }

    fn units(&self, name: &'a str) -> Result<Option<UnitSystem>, Reply> {
        match self.text(name) {
            None => Ok(None),
            Some("imperial") => Ok(Some(UnitSystem::Imperial)),
            Some("si") => Ok(Some(UnitSystem::Si)),
            Some(other) => Err(Reply::bad(
                format!("{name} = {other:?} is out of range: allowed imperial or si"),
                &format!("(query).{name}"),
            )),
        }
    }

    /// The first parameter the route did not read.
    fn unused(&self) -> Option<String> {
        let read = self.read.borrow();
        self.pairs
            .iter()
            .map(|(n, _)| n)
            .find(|n| !read.contains(&n.as_ref()))
            .map(|n| n.to_string())
    }
}

#[cfg(test)]
#[path = "../../../tests/support/server_errors.rs"]
mod server_errors;

#[cfg(test)]
mod tests {
    //! The routes as functions, with no socket: `tests/serve.rs` runs the same answers
    //! through a server a browser would talk to.

    use super::*;
    use server_errors::{assert_documented, documented};

    /// A server started on 127.0.0.1:8080.
    fn site() -> Site {
        Site::new("127.0.0.1", 8080)
    }

    fn post(url: &str, content_type: &str, body: &str) -> Reply {
        post_bytes(url, content_type, body.as_bytes())
    }

    /// A POST from the calculator's own page.
    fn post_bytes(url: &str, content_type: &str, body: &[u8]) -> Reply {
        handle(
            &site(),
            &Request {
                method: "POST",
                url,
                host: Some("127.0.0.1:8080"),
                origin: Some("http://127.0.0.1:8080"),
                content_type: Some(content_type),
                body,
            },
        )
    }

    fn get(url: &str) -> Reply {
        handle(
            &site(),
            &Request {
                method: "GET",
                url,
                host: Some("localhost:8080"),
                origin: None,
                content_type: None,
                body: b"",
            },
        )
    }

    /// The body's `{"error", "field"}`.
    fn error(reply: &Reply) -> (String, String) {
        let json: serde_json::Value = serde_json::from_str(&reply.body).unwrap();
        (
            json["error"].as_str().unwrap().to_owned(),
            json["field"].as_str().unwrap().to_owned(),
        )
    }

    /// The page's default scenario evaluates, and its JSON is the library's report of the
    /// same file: the route adds nothing and drops nothing.
    #[test]
    fn evaluating_the_default_scenario_answers_the_librarys_report() {
        let reply = post(
            "/api/evaluate",
            "application/toml",
            assets::DEFAULT_SCENARIO,
        );
        assert_eq!((reply.status, reply.content_type), (200, JSON));
        let scenario =
            bekker_files::parse_scenario(assets::DEFAULT_SCENARIO, FileFormat::Toml).unwrap();
        let report = evaluate(&scenario).unwrap();
        assert_eq!(reply.body, json_reply(&report).body);
        let table = post(
            "/api/evaluate?format=table",
            "application/toml; charset=utf-8",
            assets::DEFAULT_SCENARIO,
        );
        assert_eq!(table.body, report.render_text());
    }

    /// A path that is no route is 404 naming the URL, a chart that does not exist lists the
    /// charts, a method a route does not take is 405 with its Allow header, and a query
    /// parameter a route does not read is refused by name.
    #[test]
    fn bad_routes_methods_and_parameters_name_what_is_wrong() {
        let missing = get("/api/nothing");
        assert_eq!(
            (missing.status, error(&missing).1),
            (404, "(url)".to_owned())
        );
        let chart = post("/api/chart/pie", JSON, "{}");
        assert_eq!(chart.status, 404);
        assert!(
            error(&chart).0.contains("dpw-vs-k, tractive-force"),
            "{}",
            chart.body
        );
        let method = get("/api/evaluate");
        assert_eq!(method.status, 405);
        assert_eq!(method.headers, [("Allow", "POST".to_owned())]);
        let extra = get("/api/soils?colour=red");
        assert_eq!(
            (extra.status, error(&extra).1),
            (400, "(query).colour".to_owned())
        );
    }

    /// The bounds of a request's work: more vehicles than a request may evaluate are refused
    /// naming their count, a risk request beyond the evaluations a request may ask names its
    /// samples, and a body that is not UTF-8 names the body.
    #[test]
    fn requests_beyond_their_bounds_are_refused_by_field() {
        let head = assets::DEFAULT_SCENARIO
            .split("[[vehicle]]")
            .next()
            .unwrap()
            .to_owned();
        let mut many = head.clone();
        for i in 0..=MAX_VEHICLES {
            many.push_str(&format!(
                "[[vehicle]]\nname = \"v{i}\"\nkind = \"track\"\nweight = 900\nwidth = 3\nlength = 25\n"
            ));
        }
        let reply = post("/api/evaluate", "application/toml", &many);
        assert_eq!(reply.status, 400);
        assert!(
            error(&reply).0.contains(&MAX_VEHICLES.to_string()),
            "{}",
            reply.body
        );
        let uncertain = format!(
            "{}[[vehicle]]\nname = \"t\"\nkind = \"track\"\nweight = 900\nwidth = 3\nlength = 25\n[uncertainty]\n\"soil.kphi\" = {{ dist = \"normal\", cv = 0.2 }}\n",
            head
        );
        // One vehicle, one input: 3 evaluations a sample, so at most 3,333 samples.
        let risk = post("/api/risk?samples=5000", "application/toml", &uncertain);
        assert_eq!(
            (risk.status, error(&risk).1),
            (400, "(query).samples".to_owned())
        );
        let ok = post("/api/risk?samples=100", "application/toml", &uncertain);
        assert_eq!(ok.status, 200, "{}", ok.body);
        let binary = post_bytes("/api/evaluate", JSON, &[0xff, 0xfe]);
        assert_eq!(
            (binary.status, error(&binary).1),
            (400, "(body)".to_owned())
        );
        // A JSON object that gives a key twice is refused, as TOML refuses it (serde_json's
        // tree would keep the last value).
        let twice = post(
            "/api/evaluate",
            JSON,
            r#"{"units": "imperial", "units": "si"}"#,
        );
        assert_eq!((twice.status, error(&twice).1), (400, "(file)".to_owned()));
        assert!(
            error(&twice).0.contains("\"units\" is given twice"),
            "{}",
            twice.body
        );
    }

    /// The default scenario POSTed to /api/evaluate with these Host, Origin and
    /// Content-Type headers.
    fn request(
        host: Option<&'static str>,
        origin: Option<&'static str>,
        content_type: Option<&'static str>,
    ) -> Reply {
        handle(
            &site(),
            &Request {
                method: "POST",
                url: "/api/evaluate",
                host,
                origin,
                content_type,
                body: assets::DEFAULT_SCENARIO.as_bytes(),
            },
        )
    }

    /// A page of another site can make a browser send requests here (a form's blind POST,
    /// or a name of that site resolved to this machine): only this calculator's names and
    /// origin are answered.
    #[test]
    fn other_sites_are_refused() {
        let toml = Some("application/toml");
        for host in [
            "127.0.0.1:8080",
            "localhost:8080",
            "LOCALHOST:8080",
            "[::1]:8080",
        ] {
            assert_eq!(request(Some(host), None, toml).status, 200, "{host}");
        }
        // Another name (DNS rebinding), another port, no Host at all.
        for (host, status) in [
            (Some("evil.example:8080"), 403),
            (Some("127.0.0.1:9"), 403),
            (None, 400),
        ] {
            let reply = request(host, None, toml);
            assert_eq!(
                (reply.status, error(&reply).1),
                (status, "(request)".to_owned())
            );
        }
        // Another origin, even with the right Host; "null" (a sandboxed frame) too.
        for origin in [
            "http://evil.example",
            "null",
            "https://127.0.0.1:8080",
            "http://127.0.0.1:9",
        ] {
            let reply = request(Some("127.0.0.1:8080"), Some(origin), toml);
            assert_eq!(reply.status, 403, "{origin}");
            assert!(error(&reply).0.contains(origin), "{}", reply.body);
        }
        assert_eq!(
            request(Some("127.0.0.1:8080"), Some("http://localhost:8080"), toml).status,
            200
        );
    }

    /// A POST must say it sends a scenario (a form can send text/plain without the browser
    /// asking first, never application/json), and a server on another address answers
    /// that name.
    #[test]
    fn other_content_types_are_refused_and_other_addresses_answered() {
        // A scenario's media types only (parameters allowed), whatever the body.
        for content_type in [
            None,
            Some("text/plain"),
            Some("application/x-www-form-urlencoded"),
            Some("text/toml"),
        ] {
            let reply = request(Some("127.0.0.1:8080"), None, content_type);
            assert_eq!(reply.status, 415, "{content_type:?}");
        }
        let json = post("/api/evaluate", "Application/JSON; charset=utf-8", "{}");
        assert_ne!(json.status, 415);
        // A server started on another address answers that name too.
        let lan = Site::new("192.168.1.7", 80);
        let get = |host| {
            handle(
                &lan,
                &Request {
                    method: "GET",
                    url: "/api/soils",
                    host: Some(host),
                    origin: None,
                    content_type: None,
                    body: b"",
                },
            )
            .status
        };
        assert_eq!(
            (get("192.168.1.7"), get("192.168.1.7:80"), get("10.0.0.1")),
            (200, 200, 403)
        );
    }

    /// A query and a path are percent-decoded before they are read.
    #[test]
    fn queries_and_paths_are_percent_decoded() {
        let plain = post(
            "/api/evaluate?format=table",
            "application/toml",
            assets::DEFAULT_SCENARIO,
        );
        let encoded = post(
            "/api/evaluate?%66ormat=t%61ble",
            "application/toml",
            assets::DEFAULT_SCENARIO,
        );
        assert_eq!((plain.status, &plain.body), (encoded.status, &encoded.body));
        let chart = post(
            "/api/chart/dpw%2Dvs%2Dk",
            "application/toml",
            assets::DEFAULT_SCENARIO,
        );
        assert_eq!(chart.status, 200, "{}", chart.body);
        let bad = post(
            "/api/evaluate?format=%FF",
            "application/toml",
            assets::DEFAULT_SCENARIO,
        );
        assert_eq!((bad.status, error(&bad).1), (400, "(url)".to_owned()));
    }

    /// The risk budget counts every evaluation and every redraw: a request whose fewest
    /// samples exceed it is refused, and one whose distributions would redraw more than
    /// [`MAX_RISK_REDRAWS`] stops there.
    #[test]
    fn risk_requests_stay_within_the_budget() {
        // 16 vehicles and 61 uncertain inputs: 16 x 63 = 1,008 evaluations a sample, so
        // even the 10-sample floor is 10,080 > 10,000.
        let mut file = String::from(
            "units = \"imperial\"\n[soil]\ncohesion = 1\nfriction_angle_deg = 20\nkc = 5\nkphi = 3\nn = 0.8\nk1 = 1\nk2 = 2\n[operating]\nslip = 0.2\nx = 9\n",
        );
        let mut entries = String::new();
        for v in 0..16 {
            file.push_str(&format!("[[vehicle]]\nname = \"v{v}\"\nkind = \"track\"\nweight = 900\nwidth = 3\nlength = 25\ngrouser_height = 1\n"));
            for field in ["weight", "width", "length"] {
                entries.push_str(&format!(
                    "\"vehicle[v{v}].{field}\" = {{ dist = \"normal\", cv = 0.01 }}\n"
                ));
            }
            if v < 13 {
                entries.push_str(&format!(
                    "\"vehicle[v{v}].grouser_height\" = {{ dist = \"normal\", cv = 0.01 }}\n"
                ));
            }
        }
        let floor = post(
            "/api/risk?sobol=true",
            "application/toml",
            &format!("{file}[uncertainty]\n{entries}"),
        );
        assert_eq!(
            (floor.status, error(&floor).1),
            (400, "(body)".to_owned()),
            "{}",
            floor.body
        );
        assert_documented(floor.status, &floor.body);
        // Eight inputs each inside its range half the time (normal around 0.1 with sd 10,
        // the range starting at 0; K2 from 1): a sample is drawn 2^8 = 256 times on average,
        // ~250,000 redraws for the 1,000 samples allowed, far over the bound.
        let wide = "units = \"imperial\"\n[soil]\ncohesion = 0.1\nfriction_angle_deg = 0.1\nkc = 0.1\nkphi = 0.1\nn = 0.5\nk1 = 0.1\nk2 = 1.1\n[operating]\nslip = 0.1\nx = 9\n[[vehicle]]\nname = \"t\"\nkind = \"track\"\nweight = 900\nwidth = 3\nlength = 25\n[uncertainty]\n\"soil.cohesion\" = { dist = \"normal\", sd = 10 }\n\"soil.friction_angle_deg\" = { dist = \"normal\", sd = 10 }\n\"soil.kc\" = { dist = \"normal\", sd = 10 }\n\"soil.kphi\" = { dist = \"normal\", sd = 10 }\n\"soil.k1\" = { dist = \"normal\", sd = 10 }\n\"soil.k2\" = { dist = \"normal\", sd = 10 }\n\"operating.slip\" = { dist = \"normal\", sd = 0.1 }\n\"soil.n\" = { dist = \"normal\", sd = 0.5 }\n";
        let redraws = post(
            "/api/risk?sobol=false&samples=1000",
            "application/toml",
            wide,
        );
        assert_eq!(
            (redraws.status, error(&redraws).1),
            (400, "uncertainty".to_owned()),
            "{}",
            redraws.body
        );
        assert_documented(redraws.status, &redraws.body);
    }

    /// The refusals of this module's tests are docs/errors.md's rows, word for word.
    #[test]
    fn the_servers_refusals_are_the_documented_ones() {
        let rows = documented();
        assert_eq!(rows.len(), 13, "{rows:?}");
        let no_host = handle(
            &site(),
            &Request {
                method: "GET",
                url: "/",
                host: None,
                origin: None,
                content_type: None,
                body: b"",
            },
        );
        let evil_host = handle(
            &site(),
            &Request {
                method: "GET",
                url: "/",
                host: Some("evil.example:8080"),
                origin: None,
                content_type: None,
                body: b"",
            },
        );
        let evil_origin = handle(
            &site(),
            &Request {
                method: "GET",
                url: "/",
                host: Some("127.0.0.1:8080"),
                origin: Some("http://evil.example"),
                content_type: None,
                body: b"",
            },
        );
        let plain = post("/api/evaluate", "text/plain", "{}");
        let many = get(&format!(
            "/api/soils?{}",
            (0..17)
                .map(|i| format!("p{i}"))
                .collect::<Vec<_>>()
                .join("&")
        ));
        for reply in [no_host, evil_host, evil_origin, plain, many] {
            let (message, field) = error(&reply);
            assert!(
                rows.contains(&(reply.status, field, message)),
                "{}",
                reply.body
            );
        }
    }

    /// A server started on every address (`--host 0.0.0.0`) answers any address of the
    /// machine by number, with its port, and still no other name (DNS rebinding needs one).
    #[test]
    fn a_server_on_every_address_answers_its_addresses_by_number() {
        let any = Site::new("0.0.0.0", 8080);
        for (host, admitted) in [
            ("192.168.1.7:8080", true),
            ("[fe80::1]:8080", true),
            ("localhost:8080", true),
            ("192.168.1.7:9", false),
            ("evil.example:8080", false),
            ("192.168.1.7", false),
        ] {
            let request = Request {
                method: "GET",
                url: "/api/soils",
                host: Some(host),
                origin: None,
                content_type: None,
                body: b"",
            };
            assert_eq!(handle(&any, &request).status == 200, admitted, "{host}");
        }
        // On loopback only, an address by number is refused.
        let request = Request {
            method: "GET",
            url: "/api/soils",
            host: Some("192.168.1.7:8080"),
            origin: None,
            content_type: None,
            body: b"",
        };
        assert_eq!(handle(&site(), &request).status, 403);
    }

    /// Numbers in a query are digits (a sign is refused), queries are short, and a
    /// conversion is bounded in vehicles as an evaluation is.
    #[test]
    fn queries_and_conversions_are_bounded() {
        let signed = post(
            "/api/risk?samples=%2B100",
            "application/toml",
            include_str!("../../../../examples/uncertain-clay.toml"),
        );
        assert_eq!(
            (signed.status, error(&signed).1),
            (400, "(query).samples".to_owned())
        );
        let many = get(&format!(
            "/api/soils?{}",
            (0..17)
                .map(|i| format!("p{i}=1"))
                .collect::<Vec<_>>()
                .join("&")
        ));
        assert_eq!((many.status, error(&many).1), (400, "(url)".to_owned()));
        let vehicle = "[[vehicle]]\nname = \"v{i}\"\nkind = \"track\"\nweight = 900\nwidth = 3\nlength = 25\n";
        let file = |count: usize| {
            let mut text = String::from(
                "units = \"imperial\"\n[soil]\ncatalogue = \"lete-sand\"\n[operating]\nslip = 0.2\nx = 9\n",
            );
            for i in 0..count {
                text.push_str(&vehicle.replace("{i}", &i.to_string()));
            }
            text
        };
        assert_eq!(
            post(
                "/api/scenario?units=si",
                "application/toml",
                &file(MAX_VEHICLES)
            )
            .status,
            200
        );
        let over = post(
            "/api/scenario?units=si",
            "application/toml",
            &file(MAX_VEHICLES + 1),
        );
        assert_eq!((over.status, error(&over).1), (400, "vehicle".to_owned()));
    }
}
