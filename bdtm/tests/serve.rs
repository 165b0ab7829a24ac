//! `bdtm serve` without a browser: the binary started on a free port and asked over HTTP.
//! Every route, every error status, the examples' reports byte for byte against `bdtm run`,
//! 1,000 mutated request bodies and 50 concurrent clients.

use std::io::{BufRead as _, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

#[path = "support/server_errors.rs"]
mod server_errors;

/// A running `bdtm serve`, stopped (SIGTERM) when dropped.
struct Server {
    child: Child,
    url: String,
    agent: ureq::Agent,
}

/// An answer: status, content type, a header the test asks for, and the body.
struct Answer {
    status: u16,
    content_type: String,
    body: String,
    headers: Vec<(String, String)>,
}

impl Answer {
    fn json(&self) -> serde_json::Value {
        serde_json::from_str(&self.body).unwrap_or_else(|e| panic!("not JSON ({e}): {}", self.body))
    }

    fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
}

impl Server {
    fn start(args: &[&str]) -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_bdtm"))
            .args(["serve", "--port", "0"])
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut line = String::new();
        BufReader::new(child.stdout.as_mut().unwrap())
            .read_line(&mut line)
            .unwrap();
        let url = line
            .split_whitespace()
            .find(|w| w.starts_with("http://"))
            .unwrap_or_else(|| panic!("no address in {line:?}"))
            .trim_end_matches('/')
            .to_owned();
        let agent = ureq::Agent::config_builder()
            .http_status_as_error(false)
            .build()
            .into();
        Server { child, url, agent }
    }

    fn get(&self, path: &str) -> Answer {
        let response = self.agent.get(format!("{}{path}", self.url)).call();
        answer(response.unwrap())
    }

    fn post(&self, path: &str, content_type: &str, body: &str) -> Answer {
        let response = self
            .agent
            .post(format!("{}{path}", self.url))
            .header("Content-Type", content_type)
            .send(body);
        answer(response.unwrap())
    }

    fn post_json(&self, path: &str, body: &serde_json::Value) -> Answer {
        self.post(path, "application/json", &body.to_string())
    }

    /// Stops the server with SIGTERM; its exit status and standard output after the address.
    fn stop(mut self) -> (std::process::ExitStatus, String, String) {
        terminate(&self.child);
        let status = self.child.wait().unwrap();
        let mut out = String::new();
        let mut err = String::new();
        use std::io::Read as _;
        self.child
            .stdout
            .take()
            .unwrap()
            .read_to_string(&mut out)
            .unwrap();
        self.child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut err)
            .unwrap();
        std::mem::forget(self);
        (status, out, err)
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        terminate(&self.child);
        let _ = self.child.wait();
    }
}

fn terminate(child: &Child) {
    let _ = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .stderr(Stdio::null())
        .status();
}

fn answer(mut response: ureq::http::Response<ureq::Body>) -> Answer {
    let status = response.status().as_u16();
    let headers = response
        .headers()
        .iter()
        .map(|(n, v)| (n.as_str().to_owned(), v.to_str().unwrap_or("").to_owned()))
        .collect::<Vec<_>>();
    let content_type = headers
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case("content-type"))
        .map(|(_, v)| v.clone())
        .unwrap_or_default();
    let body = response
        .body_mut()
        .with_config()
        .limit(64 << 20)
        .read_to_string()
        .unwrap();
    Answer {
        status,
        content_type,
        body,
        headers,
    }
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(name)
}

fn bdtm(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bdtm"))
        .args(args)
        .output()
        .unwrap()
}

/// A TOML scenario file as the JSON scenario file has it.
fn json_of(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap();
    let table: toml::Table = text.parse().unwrap();
    serde_json::to_value(table).unwrap()
}

fn golden() -> serde_json::Value {
    json_of(&example("spreadsheet.toml"))
}

fn examples() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(example(""))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// The page's default scenario is the paper's spreadsheet case as the example file has it.
#[test]
fn the_page_opens_on_the_spreadsheet_example() {
    let web = Path::new(env!("CARGO_MANIFEST_DIR")).join("web/default.toml");
    assert_eq!(
        std::fs::read_to_string(web).unwrap(),
        std::fs::read_to_string(example("spreadsheet.toml")).unwrap()
    );
}

/// The acceptance point: for every file in examples/, the API's report is `bdtm run FILE
/// --format json` byte for byte, posted as JSON (the scenario file's JSON form) and as TOML.
#[test]
fn the_api_report_of_each_example_is_bdtm_run_byte_for_byte() {
    let server = Server::start(&[]);
    let files = examples();
    assert!(files.len() >= 10);
    for file in files {
        let cli = bdtm(&["run", file.to_str().unwrap(), "--format", "json"]);
        assert!(cli.status.success(), "{}", file.display());
        let expected = String::from_utf8(cli.stdout).unwrap();
        let as_json = server.post_json("/api/evaluate", &json_of(&file));
        assert_eq!(as_json.status, 200, "{}: {}", file.display(), as_json.body);
        assert_eq!(as_json.content_type, "application/json");
        assert_eq!(as_json.body, expected, "{} as JSON", file.display());
        let text = std::fs::read_to_string(&file).unwrap();
        let as_toml = server.post("/api/evaluate", "application/toml", &text);
        assert_eq!(as_toml.body, expected, "{} as TOML", file.display());
    }
}

#[test]
fn every_route_answers() {
    let server = Server::start(&[]);
    let page = server.get("/");
    assert_eq!(page.status, 200);
    assert!(page.content_type.starts_with("text/html"));
    assert!(page.body.contains(r#"src="/app.js""#));
    // One request a connection (see cli/serve.rs: tiny_http's kept connections stalled a
    // browser's request).
    assert_eq!(page.header("Connection"), Some("close"));
    // No file of the page comes from elsewhere (no CDN): every src and href is local.
    for attribute in ["src=\"", "href=\""] {
        for part in page.body.split(attribute).skip(1) {
            assert!(
                part.starts_with('/'),
                "{attribute}{}",
                &part[..20.min(part.len())]
            );
        }
    }
    assert_eq!(server.get("/index.html").body, page.body);
    let script = server.get("/app.js");
    assert_eq!(script.status, 200);
    assert!(script.content_type.starts_with("text/javascript"));
    assert!(!script.body.contains("http://") && !script.body.contains("https://"));
    assert!(
        server
            .get("/style.css")
            .content_type
            .starts_with("text/css")
    );

    // The catalogue is `bdtm soils --format json`.
    let soils = bdtm(&["soils", "--format", "json"]);
    assert_eq!(
        server.get("/api/soils").body,
        String::from_utf8(soils.stdout).unwrap()
    );
    assert_eq!(
        server.get("/api/units?system=si").json()["vehicle"]["weight"],
        "N"
    );
    assert_eq!(server.get("/api/units").json()["soil"]["cohesion"], "psi");
    // The schema the page builds its form from: every key, its unit in the system asked for.
    let schema = server.get("/api/schema?system=si").json();
    let width = schema
        .as_array()
        .unwrap()
        .iter()
        .find(|k| k["name"] == "width" && k["kinds"] == serde_json::json!(["track"]))
        .unwrap();
    assert_eq!(width["unit"], "m");
    assert_eq!(width["label"], "Track width b");
    assert_eq!(server.get("/api/schema?system=cgs").status, 400);
    assert_eq!(server.get("/api/default").json(), golden());

    // Every report format is the command line's.
    for (format, cli) in [("table", "table"), ("markdown", "markdown"), ("csv", "csv")] {
        let answer = server.post_json(&format!("/api/evaluate?format={format}"), &golden());
        let out = bdtm(&[
            "run",
            example("spreadsheet.toml").to_str().unwrap(),
            "--format",
            cli,
        ]);
        assert_eq!(
            answer.body,
            String::from_utf8(out.stdout).unwrap(),
            "{format}"
        );
    }
    let html = server.post_json("/api/evaluate?format=html", &golden());
    assert!(html.body.contains(r#"<tr data-row="dp_per_weight">"#));
    // The spreadsheet peak rule, as `bdtm run --peak spreadsheet`.
    let peak = server.post_json("/api/evaluate?peak=spreadsheet", &golden());
    let out = bdtm(&[
        "run",
        example("spreadsheet.toml").to_str().unwrap(),
        "--format",
        "json",
        "--peak",
        "spreadsheet",
    ]);
    assert_eq!(peak.body, String::from_utf8(out.stdout).unwrap());

    // Each chart is the SVG `bdtm chart` writes.
    let dir = std::env::temp_dir().join(format!("bdtm-serve-{}", std::process::id()));
    let out = bdtm(&["chart", "all", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success());
    for (kind, stem, index) in [
        ("dpw-vs-k", "dpw-vs-k", 0),
        ("tractive-force", "tractive-force-tracked", 0),
        ("tractive-force", "tractive-force-wheeled", 1),
        ("tractive-effort-vs-slip", "tractive-effort-vs-slip", 0),
        ("dp-vs-slip", "dp-vs-slip", 0),
    ] {
        let answer = server.post_json(&format!("/api/chart/{kind}?index={index}"), &golden());
        assert_eq!(answer.status, 200, "{kind}: {}", answer.body);
        assert_eq!(answer.content_type, "image/svg+xml");
        assert_eq!(answer.header("X-Chart-Stem"), Some(stem));
        let file = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        assert_eq!(answer.body, file, "{kind}");
        // The CSV of its points is the file `bdtm chart` writes beside the SVG.
        let csv = server.post_json(
            &format!("/api/chart/{kind}?index={index}&format=csv"),
            &golden(),
        );
        assert_eq!(csv.status, 200, "{kind}: {}", csv.body);
        assert_eq!(csv.content_type, "text/csv; charset=utf-8");
        let file = std::fs::read_to_string(dir.join(format!("{stem}.csv"))).unwrap();
        assert_eq!(csv.body, file, "{kind}");
    }
    let bad = server.post_json("/api/chart/dpw-vs-k?format=png", &golden());
    assert_eq!(bad.status, 400);
    assert!(bad.body.contains("\"(query).format\""), "{}", bad.body);
    let _ = std::fs::remove_dir_all(&dir);

    // Risk: `bdtm risk --format json` for the same samples and seed (but its timing).
    let file = example("uncertain-clay.toml");
    let risk = server.post(
        "/api/risk?samples=200&seed=7",
        "application/toml",
        &std::fs::read_to_string(&file).unwrap(),
    );
    assert_eq!(risk.status, 200, "{}", risk.body);
    let out = bdtm(&[
        "risk",
        file.to_str().unwrap(),
        "--samples",
        "200",
        "--seed",
        "7",
        "--threads",
        "1",
        "--format",
        "json",
    ]);
    let without_timing = |mut v: serde_json::Value| {
        let map = v.as_object_mut().unwrap();
        map.remove("seconds");
        map.remove("samples_per_second");
        v
    };
    assert_eq!(
        without_timing(risk.json()),
        without_timing(serde_json::from_slice(&out.stdout).unwrap())
    );

    // The scenario route: SI and back gives the file's tree; TOML text that bdtm run reads.
    let si = server.post_json("/api/scenario?units=si", &golden());
    assert_eq!(si.json()["units"], "si");
    assert_eq!(si.json()["operating"]["x"], 0.2286);
    let back = server.post_json("/api/scenario?units=imperial", &si.json());
    assert_eq!(back.json(), golden());
    let toml = server.post_json("/api/scenario?format=toml", &si.json());
    assert!(toml.content_type.starts_with("application/toml"));
    assert!(toml.body.starts_with("units = \"si\""));
    let lete = serde_json::json!({"units": "si", "soil": {"catalogue": "lete-sand"}});
    let expanded = server.post_json("/api/scenario?expand=true", &lete).json();
    assert_eq!(expanded["soil"]["friction_angle_deg"], 31.1);
    assert_eq!(expanded["soil"]["k2"], 2);
}

#[test]
fn every_error_has_its_status_and_names_its_field() {
    let server = Server::start(&[]);
    let not_found = server.get("/nowhere");
    assert_eq!(not_found.status, 404);
    assert_eq!(not_found.json()["field"], "(url)");
    let chart = server.post_json("/api/chart/pie", &golden());
    assert_eq!(chart.status, 404);
    assert!(chart.json()["error"].as_str().unwrap().contains("dpw-vs-k"));
    let method = server.get("/api/evaluate");
    assert_eq!(method.status, 405);
    assert_eq!(method.header("Allow"), Some("POST"));
    assert_eq!(
        server.post("/api/soils", "application/json", "{}").status,
        405
    );

    // A negative width: 400 with the command line's message and the field's path.
    let mut scenario = golden();
    scenario["vehicle"][1]["width"] = serde_json::json!(-4);
    let answer = server.post_json("/api/evaluate", &scenario);
    assert_eq!(answer.status, 400);
    let error = answer.json();
    assert_eq!(error["field"], "vehicle[1].width");
    let file = std::env::temp_dir().join(format!("bdtm-serve-{}.json", std::process::id()));
    std::fs::write(&file, scenario.to_string()).unwrap();
    let cli = bdtm(&["run", file.to_str().unwrap()]);
    let _ = std::fs::remove_file(&file);
    assert_eq!(cli.status.code(), Some(2));
    let expected = format!(
        "bdtm: error: {}: {}\n",
        file.display(),
        error["error"].as_str().unwrap()
    );
    assert_eq!(String::from_utf8(cli.stderr).unwrap(), expected);

    // Syntax, type and range errors name their place.
    let syntax = server.post("/api/evaluate", "application/json", "{\"units\": ");
    assert_eq!(
        (syntax.status, syntax.json()["field"].clone()),
        (400, "(file)".into())
    );
    let toml = server.post("/api/evaluate", "application/toml", "units = = 3");
    assert!(
        toml.json()["error"]
            .as_str()
            .unwrap()
            .starts_with("TOML syntax error")
    );
    let mut typed = golden();
    typed["soil"]["kphi"] = serde_json::json!("three");
    assert_eq!(
        server.post_json("/api/evaluate", &typed).json()["field"],
        "soil.kphi"
    );
    let mut slip = golden();
    slip["operating"]["slip"] = serde_json::json!(1.5);
    assert_eq!(
        server.post_json("/api/evaluate", &slip).json()["field"],
        "operating.slip"
    );
    let binary = server.post("/api/evaluate", "application/json", "\u{0}\u{1}");
    assert_eq!(binary.status, 400);

    // Bounds on the work a request may ask for.
    let mut many = golden();
    let vehicle = many["vehicle"][0].clone();
    many["vehicle"] = serde_json::Value::Array(
        (0..65)
            .map(|i| {
                let mut v = vehicle.clone();
                v["name"] = serde_json::json!(format!("v{i}"));
                v
            })
            .collect(),
    );
    let answer = server.post_json("/api/evaluate", &many);
    assert_eq!(
        (answer.status, answer.json()["field"].clone()),
        (400, "vehicle".into())
    );
    let file = std::fs::read_to_string(example("uncertain-clay.toml")).unwrap();
    let risk = server.post("/api/risk?samples=100000", "application/toml", &file);
    assert_eq!(risk.status, 400);
    assert_eq!(risk.json()["field"], "(query).samples");
    let empty = server.post_json("/api/risk", &golden());
    assert_eq!(
        (empty.status, empty.json()["field"].clone()),
        (400, "uncertainty".into())
    );
    // A per-vehicle chart's error names the vehicle of the request (here 1, the one whose
    // compaction overflows), with the message of bdtm chart.
    let mut heavy = golden();
    heavy["vehicle"][1]["weight"] = serde_json::json!(1e300);
    let answer = server.post_json("/api/chart/tractive-force?index=1", &heavy);
    assert_eq!(
        (answer.status, answer.json()["field"].clone()),
        (400, "vehicle[1]".into())
    );
    assert!(
        answer.json()["error"]
            .as_str()
            .unwrap()
            .starts_with("tractive-force: vehicle 'wheeled': ")
    );
    let index = server.post_json("/api/chart/tractive-force?index=2", &golden());
    assert_eq!(
        (index.status, index.json()["field"].clone()),
        (400, "(query).index".into())
    );
    let unknown = server.post_json("/api/evaluate?colour=red", &golden());
    assert_eq!(unknown.json()["field"], "(query).colour");
    let format = server.post_json("/api/evaluate?format=pdf", &golden());
    assert_eq!(format.json()["field"], "(query).format");

    // A body over 256 KiB is 413, and the server goes on.
    let large = " ".repeat((256 << 10) + 1);
    let answer = server.post("/api/evaluate", "application/json", &large);
    assert_eq!(answer.status, 413);
    assert_eq!(answer.json()["field"], "(body)");
    assert_eq!(server.post_json("/api/evaluate", &golden()).status, 200);
}

/// A small deterministic generator (xorshift64*), so that a failing body can be found again.
struct Random(u64);

impl Random {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// One mutation of `text`: a byte changed, removed or repeated, a cut, a number replaced by
/// an extreme one, a key renamed, or a value nested deep.
fn mutate(text: &str, random: &mut Random) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    let at = random.below(bytes.len());
    match random.below(8) {
        0 => bytes[at] = (random.next() & 0xff) as u8,
        1 => {
            bytes.remove(at);
        }
        2 => bytes.truncate(at),
        3 => {
            let run = bytes[at..(at + 8).min(bytes.len())].to_vec();
            bytes.splice(at..at, run);
        }
        4 => {
            let extreme = [
                "-1",
                "0",
                "1e308",
                "-1e-320",
                "9999999999999999999",
                "1e999",
                "\"x\"",
                "null",
                "[]",
                "{}",
                "true",
            ];
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let numbers: Vec<usize> = text
                .char_indices()
                .filter(|(i, c)| {
                    c.is_ascii_digit()
                        && !text[..*i].ends_with(|p: char| p.is_ascii_digit() || p == '.')
                })
                .map(|(i, _)| i)
                .collect();
            if let Some(&start) = numbers.get(random.below(numbers.len().max(1))) {
                let end = text[start..]
                    .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                    .map_or(text.len(), |e| start + e);
                let replacement = extreme[random.below(extreme.len())];
                return format!("{}{replacement}{}", &text[..start], &text[end..]).into_bytes();
            }
        }
        5 => {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let keys = [
                "\"width\"",
                "\"kphi\"",
                "\"vehicle\"",
                "\"units\"",
                "\"slip\"",
                "\"kind\"",
            ];
            let key = keys[random.below(keys.len())];
            return text.replacen(key, "\"wdith\"", 1).into_bytes();
        }
        6 => {
            let depth = 1 + random.below(2000);
            let nested = format!("{}1{}", "[".repeat(depth), "]".repeat(depth));
            let text = String::from_utf8_lossy(&bytes).into_owned();
            return text.replacen("0.2", &nested, 1).into_bytes();
        }
        _ => {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            return text.replacen("\"track\"", "\"wheeled\"", 1).into_bytes();
        }
    }
    bytes
}

/// 1,000 mutated bodies on every POST route: each is answered with 200 or a 4xx error in the
/// API's shape (never a crash, never a 500), and the server answers afterwards as before.
#[test]
fn mutated_bodies_never_crash_the_server() {
    let server = Server::start(&[]);
    let base = golden().to_string();
    let uncertain = std::fs::read_to_string(example("uncertain-clay.toml")).unwrap();
    let routes = [
        "/api/evaluate",
        "/api/evaluate?format=html",
        "/api/chart/dpw-vs-k",
        "/api/chart/tractive-force",
        "/api/chart/dp-vs-slip",
        "/api/scenario?units=si",
        "/api/scenario?format=toml",
        "/api/risk?samples=20",
    ];
    let before = server.post_json("/api/evaluate", &golden()).body;
    let mut random = Random(0x9E37_79B9_7F4A_7C15);
    let mut statuses = std::collections::BTreeMap::new();
    for i in 0..1000 {
        let route = routes[i % routes.len()];
        let (body, content_type) = if route.starts_with("/api/risk") {
            (mutate(&uncertain, &mut random), "application/toml")
        } else {
            (mutate(&base, &mut random), "application/json")
        };
        let response = server
            .agent
            .post(format!("{}{route}", server.url))
            .header("Content-Type", content_type)
            .send(&body[..])
            .unwrap_or_else(|e| panic!("request {i} on {route}: {e}"));
        let answer = answer(response);
        *statuses.entry(answer.status).or_insert(0) += 1;
        assert!(
            answer.status == 200 || answer.status == 400,
            "request {i} on {route}: {} {}",
            answer.status,
            answer.body
        );
        if answer.status == 400 {
            let error = answer.json();
            assert!(error["error"].as_str().is_some_and(|e| !e.is_empty()));
            assert!(error["field"].is_string());
        } else if answer.content_type == "application/json" {
            let text = &answer.body;
            assert!(
                !text.contains("NaN") && !text.contains("inf"),
                "request {i}: {text}"
            );
        }
    }
    // Both kinds of answer occur, so the mutations reach past the parser.
    assert!(
        statuses.get(&200).copied().unwrap_or(0) > 50,
        "{statuses:?}"
    );
    assert!(
        statuses.get(&400).copied().unwrap_or(0) > 50,
        "{statuses:?}"
    );
    assert_eq!(server.post_json("/api/evaluate", &golden()).body, before);
}

/// 50 clients at once, 20 requests each, on different scenarios and routes: every answer
/// equals the one the same request got alone.
#[test]
fn concurrent_clients_get_the_sequential_answers() {
    let server = Server::start(&[]);
    let request = |client: usize, k: usize| -> (String, serde_json::Value) {
        let mut scenario = golden();
        scenario["soil"]["kphi"] = serde_json::json!(1.0 + (client * 20 + k) as f64 / 100.0);
        let route = match k % 4 {
            0 => "/api/evaluate",
            1 => "/api/evaluate?format=html",
            2 => "/api/chart/dp-vs-slip",
            _ => "/api/scenario?units=si",
        };
        (route.to_owned(), scenario)
    };
    let mut expected = Vec::new();
    for client in 0..50 {
        let mut answers = Vec::new();
        for k in 0..20 {
            let (route, scenario) = request(client, k);
            let answer = server.post_json(&route, &scenario);
            assert_eq!(answer.status, 200);
            answers.push(answer.body);
        }
        expected.push(answers);
    }
    let server = &server;
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..50)
            .map(|client| {
                scope.spawn(move || {
                    (0..20)
                        .map(|k| {
                            let (route, scenario) = request(client, k);
                            server.post_json(&route, &scenario).body
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for (client, handle) in handles.into_iter().enumerate() {
            let answers = handle.join().unwrap();
            for (k, answer) in answers.iter().enumerate() {
                assert!(
                    answer == &expected[client][k],
                    "client {client}, request {k}"
                );
            }
        }
    });
}

/// SIGTERM stops the server cleanly (exit 0, a last line); a non-loopback address warns.
#[test]
fn a_signal_stops_the_server_and_an_open_address_warns() {
    let server = Server::start(&[]);
    assert_eq!(server.get("/api/soils").status, 200);
    let (status, out, err) = server.stop();
    assert!(status.success(), "{status:?}: {err}");
    assert_eq!(out, "bdtm serve: stopped\n");
    assert_eq!(err, "");
    let open = Server::start(&["--host", "0.0.0.0"]);
    let (status, _, err) = open.stop();
    assert!(status.success());
    assert!(err.contains("no authentication"), "{err}");
}

/// The transport: what is not HTTP is 400, a chunked body 411, a head over 64 KiB 431, and
/// spare connections that send nothing (a browser opens some) hold up no other request.
#[test]
fn the_transport_refuses_what_is_not_http_and_idle_connections_block_nothing() {
    use std::io::{Read as _, Write as _};
    let server = Server::start(&[]);
    let address = server.url.trim_start_matches("http://").to_owned();
    let raw = |bytes: &[u8]| {
        let mut stream = std::net::TcpStream::connect(&address).unwrap();
        stream.write_all(bytes).unwrap();
        let mut answer = String::new();
        stream.read_to_string(&mut answer).unwrap();
        answer
    };
    assert!(raw(b"\x00\x01\x02 nonsense\r\n\r\n").starts_with("HTTP/1.1 400 "));
    let chunked = raw(
        b"POST /api/evaluate HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
    );
    assert!(chunked.starts_with("HTTP/1.1 411 "), "{chunked}");
    let mut long = b"GET / HTTP/1.1\r\nX-Long: ".to_vec();
    long.extend(std::iter::repeat_n(b'a', 70 << 10));
    long.extend_from_slice(b"\r\n\r\n");
    let answer = raw(&long);
    assert!(
        answer.starts_with("HTTP/1.1 431 "),
        "{}",
        &answer[..answer.len().min(200)]
    );
    // Ten spare connections stay open without a byte; requests go on being answered.
    let idle: Vec<_> = (0..10)
        .map(|_| std::net::TcpStream::connect(&address).unwrap())
        .collect();
    for _ in 0..20 {
        assert_eq!(server.post_json("/api/evaluate", &golden()).status, 200);
    }
    drop(idle);
}

/// Connections that hold the server: `idle` that send nothing, and `slow` that each send a
/// request's first byte and then one more a second from a thread of their own, until
/// dropped. (Before whole-request deadlines, 64 such clients left every other request
/// unanswered for as long as they dripped, and 194 idle ones delayed one by ~29 s.)
struct Holders {
    idle: Vec<std::net::TcpStream>,
    stop: std::sync::Arc<std::sync::atomic::AtomicBool>,
    dripper: Option<std::thread::JoinHandle<Vec<String>>>,
}

impl Holders {
    fn open(address: &str, idle: usize, slow: usize) -> Holders {
        use std::io::Write as _;
        let idle = (0..idle)
            .map(|_| std::net::TcpStream::connect(address).unwrap())
            .collect();
        let mut slow: Vec<std::net::TcpStream> = (0..slow)
            .map(|_| std::net::TcpStream::connect(address).unwrap())
            .collect();
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let flag = std::sync::Arc::clone(&stop);
        let dripper = std::thread::spawn(move || {
            let head =
                b"GET /api/soils HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: aaaaaaaaaaaaaaaaaaaa";
            let mut at = 0;
            while !flag.load(std::sync::atomic::Ordering::SeqCst) && at < head.len() {
                for stream in &mut slow {
                    let _ = stream.write_all(&head[at..at + 1]);
                }
                at += 1;
                std::thread::sleep(std::time::Duration::from_millis(500));
            }
            // What each slow client was answered, if anything, once the dripping stopped.
            slow.iter_mut()
                .map(|stream| {
                    use std::io::Read as _;
                    let _ = stream.set_read_timeout(Some(std::time::Duration::from_secs(15)));
                    let mut answer = String::new();
                    let _ = stream.read_to_string(&mut answer);
                    answer
                })
                .collect()
        });
        Holders {
            idle,
            stop,
            dripper: Some(dripper),
        }
    }

    /// Stops the dripping; the slow clients' answers.
    fn finish(mut self) -> Vec<String> {
        self.stop.store(true, std::sync::atomic::Ordering::SeqCst);
        self.idle.clear();
        self.dripper
            .take()
            .map(|d| d.join().unwrap())
            .unwrap_or_default()
    }
}

/// A raw answer's status and its `{"error", "field"}` are one of docs/errors.md's rows.
fn assert_documented(answer: &str) {
    let (head, body) = answer.split_once("\r\n\r\n").unwrap_or((answer, ""));
    let status: u16 = head
        .split(' ')
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    server_errors::assert_documented(status, body);
}

/// 64 slow clients and 300 idle connections at once: a normal request is still answered
/// (an agent that gives up after 5 s would fail here before), a connection beyond 512 is
/// answered 503 at once, and a slow client gets 408 once its request has taken 10 s,
/// however it drips.
#[test]
fn slow_clients_and_idle_connections_stall_no_one() {
    let server = Server::start(&[]);
    let address = server.url.trim_start_matches("http://").to_owned();
    let holders = Holders::open(&address, 300, 64);
    std::thread::sleep(std::time::Duration::from_secs(1));
    let patient = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(std::time::Duration::from_secs(5)))
        .build();
    let agent: ureq::Agent = patient.into();
    for _ in 0..5 {
        let response = agent
            .get(format!("{}/api/soils", server.url))
            .call()
            .unwrap();
        assert_eq!(response.status().as_u16(), 200);
    }
    // Keep dripping past the deadline: the dripper sends its 70-odd bytes over ~35 s, so the
    // server's 10 s cut each slow client off first.
    std::thread::sleep(std::time::Duration::from_secs(10));
    let answers = holders.finish();
    assert_eq!(answers.len(), 64);
    for answer in &answers {
        assert!(
            answer.starts_with("HTTP/1.1 408 "),
            "{}",
            &answer[..answer.len().min(300)]
        );
        assert_documented(answer);
    }
}

/// SIGTERM stops the server and it exits 0 while 300 idle and 64 slow clients hold
/// connections (it once waited for a free thread and went on serving for 40 s and more).
#[test]
fn sigterm_stops_the_server_whatever_the_clients_do() {
    let mut server = Server::start(&[]);
    let address = server.url.trim_start_matches("http://").to_owned();
    let holders = Holders::open(&address, 300, 64);
    std::thread::sleep(std::time::Duration::from_secs(1));
    terminate(&server.child);
    // A liveness bound, not a timing: the server's own grace is half a second.
    let mut status = None;
    for _ in 0..50 {
        status = server.child.try_wait().unwrap();
        if status.is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let status = status.expect("the server still runs 5 s after SIGTERM");
    assert!(status.success(), "{status:?}");
    holders.finish();
}

/// The request head, strictly: two Content-Lengths that differ, or one with a sign, are 400
/// (RFC 9112, section 6.3; the first value was used); `Expect: 100-continue` is answered
/// `100 Continue` before the body is read (curl waited a second for it); another
/// expectation is 417.
#[test]
fn content_lengths_are_strict_and_100_continue_is_answered() {
    use std::io::{Read as _, Write as _};
    let server = Server::start(&[]);
    let address = server.url.trim_start_matches("http://").to_owned();
    let host = format!("Host: {address}\r\n");
    let raw = |bytes: &[u8]| {
        let mut stream = std::net::TcpStream::connect(&address).unwrap();
        stream
            .set_read_timeout(Some(std::time::Duration::from_secs(5)))
            .unwrap();
        stream.write_all(bytes).unwrap();
        let mut answer = String::new();
        let _ = stream.read_to_string(&mut answer);
        answer
    };
    for lengths in [
        "Content-Length: 2\r\nContent-Length: 100\r\n",
        "Content-Length: +2\r\n",
        "Content-Length: 2, 2\r\n",
    ] {
        let request = format!(
            "POST /api/evaluate HTTP/1.1\r\n{host}Content-Type: application/json\r\n{lengths}\r\n{{}}"
        );
        let answer = raw(request.as_bytes());
        assert!(answer.starts_with("HTTP/1.1 400 "), "{lengths:?}: {answer}");
        assert!(answer.contains("Content-Length"), "{answer}");
        if !lengths.contains(", ") {
            assert_documented(&answer);
        }
    }
    let expect = format!(
        "POST /api/evaluate HTTP/1.1\r\n{host}Content-Type: application/json\r\nExpect: teapot\r\nContent-Length: 2\r\n\r\n{{}}"
    );
    let teapot = raw(expect.as_bytes());
    assert!(teapot.starts_with("HTTP/1.1 417 "), "{teapot}");
    assert_documented(&teapot);
    // The head alone; the body only once the server says to go on.
    let body = golden().to_string();
    let mut stream = std::net::TcpStream::connect(&address).unwrap();
    stream
        .set_read_timeout(Some(std::time::Duration::from_secs(5)))
        .unwrap();
    let head = format!(
        "POST /api/evaluate HTTP/1.1\r\n{host}Content-Type: application/json\r\nExpect: 100-continue\r\nContent-Length: {}\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes()).unwrap();
    let mut interim = [0_u8; 25];
    stream.read_exact(&mut interim).unwrap();
    assert_eq!(&interim, b"HTTP/1.1 100 Continue\r\n\r\n");
    stream.write_all(body.as_bytes()).unwrap();
    let mut answer = String::new();
    stream.read_to_string(&mut answer).unwrap();
    assert!(
        answer.starts_with("HTTP/1.1 200 "),
        "{}",
        &answer[..answer.len().min(300)]
    );
}

/// After its answer a connection is closed within a second or so whatever the client goes
/// on sending (it once held its thread while it dripped a byte under a second apart, so 512
/// such clients kept everyone else at 503); a header the server reads once, given twice, is
/// refused rather than its first value taken; and a request its head refuses is answered
/// before a client waiting for `100 Continue` sends its body.
#[test]
fn the_transport_reads_heads_strictly_and_lets_no_client_linger() {
    use std::io::{Read as _, Write as _};
    let server = Server::start(&[]);
    let address = server.url.trim_start_matches("http://").to_owned();
    let mut lingering = std::net::TcpStream::connect(&address).unwrap();
    lingering.write_all(b"x\r\n\r\n").unwrap();
    let mut closed = false;
    for _ in 0..20 {
        std::thread::sleep(std::time::Duration::from_millis(300));
        if lingering.write_all(b"x").is_err() {
            closed = true;
            break;
        }
    }
    assert!(closed, "the connection was still open 6 s after its answer");
    let raw = |bytes: String| {
        let mut stream = std::net::TcpStream::connect(&address).unwrap();
        stream
            .set_read_timeout(Some(std::time::Duration::from_secs(3)))
            .unwrap();
        stream.write_all(bytes.as_bytes()).unwrap();
        let mut answer = String::new();
        let _ = stream.read_to_string(&mut answer);
        answer
    };
    let twice = raw(format!(
        "GET /api/soils HTTP/1.1\r\nHost: {address}\r\nHost: evil.example\r\n\r\n"
    ));
    assert!(twice.starts_with("HTTP/1.1 400 "), "{twice}");
    assert_documented(&twice);
    let origins = raw(format!(
        "GET /api/soils HTTP/1.1\r\nHost: {address}\r\nOrigin: http://{address}\r\nOrigin: http://evil.example\r\n\r\n"
    ));
    assert!(origins.starts_with("HTTP/1.1 400 "), "{origins}");
    // The head says the body is text/plain: 415 at once, not 100 Continue and a wait.
    let waiting = raw(format!(
        "POST /api/evaluate HTTP/1.1\r\nHost: {address}\r\nContent-Type: text/plain\r\nExpect: 100-continue\r\nContent-Length: 100\r\n\r\n"
    ));
    assert!(waiting.starts_with("HTTP/1.1 415 "), "{waiting}");
}
