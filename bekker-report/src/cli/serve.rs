//! `bdtm serve`: the calculator in the browser. A small HTTP server on this machine (the
//! loopback address unless `--host` says otherwise) answers the page's files and the JSON
//! API of `serve/api.rs` on a few worker threads, until Ctrl-C or SIGTERM.

use std::io::Read as _;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use super::args::ServeArgs;
use super::output::Failure;

pub(crate) mod api;
mod assets;

/// The worker threads answering requests: the model answers in microseconds to
/// milliseconds, so a few keep the page immediate while another client's risk runs.
const WORKERS: usize = 4;

/// Serves until stopped; the text is the line printed when the server stops.
pub(crate) fn serve(args: &ServeArgs) -> Result<(String, Option<PathBuf>), Failure> {
    let address = format!("{}:{}", args.host, args.port);
    let server = tiny_http::Server::http(&address)
        .map_err(|e| Failure::Io(format!("cannot listen on {address}: {e}")))?;
    let server = Arc::new(server);
    let port = server.server_addr().to_ip().map_or(args.port, |a| a.port());
    let loopback = matches!(args.host.as_str(), "127.0.0.1" | "localhost" | "::1");
    let shown_host = if args.host.contains(':') {
        format!("[{}]", args.host)
    } else {
        args.host.clone()
    };
    let url = format!("http://{shown_host}:{port}/");
    if !loopback {
        eprintln!(
            "bdtm: warning: listening on {}: the calculator has no authentication, so every machine that reaches this address can use it",
            args.host
        );
    }
    // The first line is the address, for a person and for a program that started the
    // server on port 0.
    println!("bdtm serve: listening on {url} (Ctrl-C stops)");
    let stopping = Arc::new(AtomicBool::new(false));
    {
        let server = Arc::clone(&server);
        let stopping = Arc::clone(&stopping);
        ctrlc::set_handler(move || {
            stopping.store(true, Ordering::SeqCst);
            server.unblock();
        })
        .map_err(|e| Failure::Io(format!("cannot handle Ctrl-C: {e}")))?;
    }
    if args.open {
        open_browser(&url);
    }
    let workers: Vec<_> = (0..WORKERS)
        .map(|_| {
            let server = Arc::clone(&server);
            let stopping = Arc::clone(&stopping);
            std::thread::spawn(move || {
                while !stopping.load(Ordering::SeqCst) {
                    match server.recv() {
                        Ok(request) => answer(request),
                        Err(_) => break,
                    }
                }
                // Wake the next worker still waiting (unblock wakes one).
                server.unblock();
            })
        })
        .collect();
    for worker in workers {
        let _ = worker.join();
    }
    Ok(("bdtm serve: stopped\n".to_owned(), None))
}

/// Reads one request (its body at most [`api::MAX_BODY`] bytes) and answers it.
fn answer(mut request: tiny_http::Request) {
    let content_type = request
        .headers()
        .iter()
        .find(|h| h.field.equiv("Content-Type"))
        .map(|h| h.value.as_str().to_owned());
    let too_large = request.body_length().is_some_and(|n| n > api::MAX_BODY);
    let mut body = Vec::new();
    let reply = if too_large {
        too_large_reply()
    } else {
        let read = request
            .as_reader()
            .take(api::MAX_BODY as u64 + 1)
            .read_to_end(&mut body);
        match read {
            Err(e) => api::Reply::error(400, &format!("cannot read the body: {e}"), "(body)"),
            Ok(_) if body.len() > api::MAX_BODY => too_large_reply(),
            Ok(_) => {
                let method = request.method().as_str().to_owned();
                let url = request.url().to_owned();
                // A route that panicked would be a bug; the server answers 500 and goes on.
                std::panic::catch_unwind(|| {
                    api::handle(&api::Request {
                        method: &method,
                        url: &url,
                        content_type: content_type.as_deref(),
                        body: &body,
                    })
                })
                .unwrap_or_else(|_| {
                    api::Reply::error(500, "internal error: the server could not answer", "(body)")
                })
            }
        }
    };
    let head = request.method() == &tiny_http::Method::Head;
    let mut response = tiny_http::Response::from_data(if head {
        Vec::new()
    } else {
        reply.body.into_bytes()
    })
    .with_status_code(reply.status);
    let headers = [
        ("Content-Type", reply.content_type.to_owned()),
        ("Cache-Control", "no-store".to_owned()),
        // One request a connection. With keep-alive, Chromium's page load (a dozen requests
        // on its six connections, five of them at once) left a request on a kept
        // connection unread by tiny_http in 1 to 2 of 8 fresh browser starts, and the page
        // waited for it forever; with each connection closed after its answer, none in 40.
        // A new connection on the loopback costs a tenth of a millisecond.
        ("Connection", "close".to_owned()),
        ("X-Content-Type-Options", "nosniff".to_owned()),
    ];
    for (name, value) in headers.into_iter().chain(reply.headers) {
        if let Ok(header) = tiny_http::Header::from_bytes(name.as_bytes(), value.as_bytes()) {
            response.add_header(header);
        }
    }
    // A client that went away is no concern of the others.
    let _ = request.respond(response);
}

fn too_large_reply() -> api::Reply {
    api::Reply::error(
        413,
        &format!(
            "the body is larger than {} MiB, the most a request may send",
            api::MAX_BODY >> 20
        ),
        "(body)",
    )
}

/// Opens `url` in the desktop's browser, or says how to.
fn open_browser(url: &str) {
    let opened = ["xdg-open", "open"].iter().any(|program| {
        std::process::Command::new(program)
            .arg(url)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .is_ok()
    });
    if !opened {
        eprintln!("bdtm: could not open a browser: open {url} yourself");
    }
}
