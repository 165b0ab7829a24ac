//! `bdtm serve`: the calculator in the browser. A small HTTP/1.1 server on this machine (the
//! loopback address unless `--host` says otherwise) answers the page's files and the JSON
//! API of `serve/api.rs`, one thread a connection and one request a connection, until Ctrl-C
//! or SIGTERM.
//!
//! The transport is the standard library's `TcpListener` with `httparse` reading the request
//! head. It replaced tiny_http, whose thread pool can queue a new connection's task behind a
//! lost wake-up while its threads wait on idle connections (Chromium opens spare ones): a
//! fresh browser's page load then waited forever for one request in about 1 of 5 starts.

use std::io::{Read as _, Write as _};
use std::net::{Shutdown, TcpListener, TcpStream};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

use super::args::ServeArgs;
use super::output::Failure;

pub(crate) mod api;
mod assets;

/// The most connections answered at once; a further one waits for a free thread.
const MAX_CONNECTIONS: usize = 64;

/// How long a connection may take to send its request (an idle spare connection of a
/// browser is closed after this) and to take its answer.
const TIMEOUT: Duration = Duration::from_secs(10);

/// The largest request head (request line and headers), in bytes.
const MAX_HEAD: usize = 64 << 10;

/// Serves until stopped; the text is the line printed when the server stops.
pub(crate) fn serve(args: &ServeArgs) -> Result<(String, Option<PathBuf>), Failure> {
    let address = format!("{}:{}", args.host, args.port);
    let listener = TcpListener::bind(&address)
        .map_err(|e| Failure::Io(format!("cannot listen on {address}: {e}")))?;
    let local = listener
        .local_addr()
        .map_err(|e| Failure::Io(format!("cannot read the address listened on: {e}")))?;
    let loopback = local.ip().is_loopback();
    let url = format!("http://{local}/");
    if !loopback {
        eprintln!(
            "bdtm: warning: listening on {}: the calculator has no authentication, so every machine that reaches this address can use it",
            args.host
        );
    }
    let stopping = Arc::new(AtomicBool::new(false));
    {
        let stopping = Arc::clone(&stopping);
        // The accept loop wakes up on a connection: the handler makes one to itself.
        let wake = if local.ip().is_unspecified() {
            std::net::SocketAddr::new(
                if local.is_ipv6() {
                    std::net::Ipv6Addr::LOCALHOST.into()
                } else {
                    std::net::Ipv4Addr::LOCALHOST.into()
                },
                local.port(),
            )
        } else {
            local
        };
        ctrlc::set_handler(move || {
            stopping.store(true, Ordering::SeqCst);
            let _ = TcpStream::connect_timeout(&wake, Duration::from_secs(1));
        })
        .map_err(|e| Failure::Io(format!("cannot handle Ctrl-C: {e}")))?;
    }
    // The first line is the address, for a person and for a program that started the
    // server on port 0; it comes once Ctrl-C and SIGTERM stop the server cleanly, so that a
    // program may stop it as soon as it has read the line.
    println!("bdtm serve: listening on {url} (Ctrl-C stops)");
    if args.open {
        open_browser(&url);
    }
    let active = Arc::new((Mutex::new(0_usize), Condvar::new()));
    for stream in listener.incoming() {
        if stopping.load(Ordering::SeqCst) {
            break;
        }
        let Ok(stream) = stream else { continue };
        // Wait for a free thread when MAX_CONNECTIONS are being answered.
        {
            let (count, freed) = &*active;
            let Ok(mut count) = count.lock() else { break };
            while *count >= MAX_CONNECTIONS {
                count = match freed.wait(count) {
                    Ok(count) => count,
                    Err(_) => return Err(Failure::Io("a connection thread failed".to_owned())),
                };
            }
            *count += 1;
        }
        let shared = Arc::clone(&active);
        let spawned = std::thread::Builder::new().spawn(move || {
            connection(stream);
            let (count, freed) = &*shared;
            if let Ok(mut count) = count.lock() {
                *count -= 1;
                freed.notify_all();
            }
        });
        if spawned.is_err() {
            let (count, _) = &*active;
            if let Ok(mut count) = count.lock() {
                *count -= 1;
            }
        }
    }
    // Let the answers under way finish (each is bounded by the timeouts).
    let (count, freed) = &*active;
    if let Ok(count) = count.lock() {
        let _ = freed.wait_timeout_while(count, 2 * TIMEOUT, |n| *n > 0);
    }
    Ok(("bdtm serve: stopped\n".to_owned(), None))
}

/// Reads one request from `stream`, answers it and closes the connection.
fn connection(mut stream: TcpStream) {
    let _ = stream.set_read_timeout(Some(TIMEOUT));
    let _ = stream.set_write_timeout(Some(TIMEOUT));
    let _ = stream.set_nodelay(true);
    let (reply, head) = match read_request(&mut stream) {
        Ok(Some((request, body))) => {
            let reply = std::panic::catch_unwind(|| {
                api::handle(&api::Request {
                    method: &request.method,
                    url: &request.url,
                    content_type: request.content_type.as_deref(),
                    body: &body,
                })
            })
            // A route that panicked would be a bug; the server answers 500 and goes on.
            .unwrap_or_else(|_| {
                api::Reply::error(500, "internal error: the server could not answer", "(body)")
            });
            (reply, request.method == "HEAD")
        }
        Ok(None) => return,
        Err(reply) => (reply, false),
    };
    let _ = write_reply(&mut stream, &reply, head);
    // Whatever the client still sends (a body refused unread) is read and dropped, so that
    // closing the connection does not reset it before the answer is read.
    let _ = stream.shutdown(Shutdown::Write);
    let _ = stream.set_read_timeout(Some(Duration::from_secs(1)));
    let _ = std::io::copy(
        &mut (&mut stream).take(2 * api::MAX_BODY as u64),
        &mut std::io::sink(),
    );
}

/// A request's head, as the routes need it.
struct Head {
    method: String,
    url: String,
    content_type: Option<String>,
}

/// The request on `stream`: `Ok(None)` when the client sent nothing (a spare connection), an
/// error answer when the request is malformed or too large.
fn read_request(stream: &mut TcpStream) -> Result<Option<(Head, Vec<u8>)>, api::Reply> {
    let mut buffer = Vec::with_capacity(8 << 10);
    let mut chunk = [0_u8; 8 << 10];
    let (head, length, start) = loop {
        let read = match stream.read(&mut chunk) {
            Ok(0) | Err(_) if buffer.is_empty() => return Ok(None),
            Ok(0) | Err(_) => {
                return Err(api::Reply::error(
                    400,
                    "the request ended before its headers",
                    "(request)",
                ));
            }
            Ok(n) => n,
        };
        buffer.extend_from_slice(&chunk[..read]);
        let mut headers = [httparse::EMPTY_HEADER; 64];
        let mut request = httparse::Request::new(&mut headers);
        match request.parse(&buffer) {
            Ok(httparse::Status::Complete(start)) if start <= MAX_HEAD => {
                let header = |name: &str| {
                    request
                        .headers
                        .iter()
                        .find(|h| h.name.eq_ignore_ascii_case(name))
                        .map(|h| String::from_utf8_lossy(h.value).into_owned())
                };
                if header("Transfer-Encoding").is_some() {
                    return Err(api::Reply::error(
                        411,
                        "send the body with a Content-Length, not chunked",
                        "(request)",
                    ));
                }
                let length = match header("Content-Length") {
                    None => 0,
                    Some(text) => text.trim().parse::<usize>().map_err(|_| {
                        api::Reply::error(
                            400,
                            &format!("Content-Length = {text:?} is not a number of bytes"),
                            "(request)",
                        )
                    })?,
                };
                let head = Head {
                    method: request.method.unwrap_or("GET").to_owned(),
                    url: request.path.unwrap_or("/").to_owned(),
                    content_type: header("Content-Type"),
                };
                break (head, length, start);
            }
            Ok(httparse::Status::Partial) if buffer.len() <= MAX_HEAD => {}
            Ok(_) => {
                return Err(api::Reply::error(
                    431,
                    &format!(
                        "the request's headers are larger than {} KiB",
                        MAX_HEAD >> 10
                    ),
                    "(request)",
                ));
            }
            Err(e) => {
                return Err(api::Reply::error(
                    400,
                    &format!("not an HTTP request: {e}"),
                    "(request)",
                ));
            }
        }
    };
    if length > api::MAX_BODY {
        return Err(too_large());
    }
    let mut body = buffer.split_off(start);
    body.truncate(length);
    if body.len() < length {
        let missing = length - body.len();
        let before = body.len();
        body.resize(length, 0);
        stream
            .read_exact(&mut body[before..before + missing])
            .map_err(|e| api::Reply::error(400, &format!("cannot read the body: {e}"), "(body)"))?;
    }
    Ok(Some((head, body)))
}

fn too_large() -> api::Reply {
    api::Reply::error(
        413,
        &format!(
            "the body is larger than {} MiB, the most a request may send",
            api::MAX_BODY >> 20
        ),
        "(body)",
    )
}

/// Writes `reply` (without its body for a HEAD request).
fn write_reply(stream: &mut TcpStream, reply: &api::Reply, head: bool) -> std::io::Result<()> {
    let reason = match reply.status {
        200 => "OK",
        400 => "Bad Request",
        404 => "Not Found",
        405 => "Method Not Allowed",
        411 => "Length Required",
        413 => "Content Too Large",
        431 => "Request Header Fields Too Large",
        _ => "Internal Server Error",
    };
    let mut text = format!(
        "HTTP/1.1 {} {reason}\r\nContent-Type: {}\r\nContent-Length: {}\r\nCache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n",
        reply.status,
        reply.content_type,
        reply.body.len()
    );
    for (name, value) in &reply.headers {
        // A value never holds a line break: the names and values are the server's own.
        if !value.contains(['\r', '\n']) {
            text.push_str(&format!("{name}: {value}\r\n"));
        }
    }
    text.push_str("\r\n");
    let mut out = std::io::BufWriter::with_capacity(16 << 10, stream);
    out.write_all(text.as_bytes())?;
    if !head {
        out.write_all(reply.body.as_bytes())?;
    }
    out.flush()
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
