//! `bdtm serve`: the calculator in the browser. A small HTTP/1.1 server on this machine (the
//! loopback address unless `--host` says otherwise) answers the page's files and the JSON
//! API of `serve/api.rs`, one thread a connection and one request a connection, until Ctrl-C
//! or SIGTERM.
//!
//! A slow or idle client holds its own thread only: the accept loop never waits, a request
//! has [`DEADLINE`] from its connection to its last byte (head and body, however slowly it
//! drips), up to [`MAX_CONNECTIONS`] are read at once and a connection beyond them is
//! answered 503 at once, and a stop ends the server within a second whatever the clients do.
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
use std::time::{Duration, Instant};

use super::args::ServeArgs;
use super::output::Failure;

pub(crate) mod api;
mod assets;

/// The most connections read and answered at once, a thread each (its stack is reserved,
/// not used: a thread reading a slow client costs ~20 KiB); a further one is answered 503.
const MAX_CONNECTIONS: usize = 512;

/// How long a connection may take to send its whole request, from the moment it is
/// accepted (an idle spare connection of a browser is closed after this), and to take its
/// answer.
const DEADLINE: Duration = Duration::from_secs(10);

/// The routes that compute (every POST) run at most this many at once, one a core, so that
/// a crowd of large requests queues instead of holding a body's parse each in memory.
struct Gate {
    running: Mutex<usize>,
    freed: Condvar,
    most: usize,
}

impl Gate {
    fn new() -> Gate {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        Gate {
            running: Mutex::new(0),
            freed: Condvar::new(),
            most: cores.max(2),
        }
    }

    /// Runs `work` once fewer than `most` others run; its slot is given back however `work`
    /// ends (a route that panics is answered 500, and must not keep its slot).
    fn through<T>(&self, work: impl FnOnce() -> T) -> T {
        if let Ok(mut running) = self.running.lock() {
            while *running >= self.most {
                running = match self.freed.wait(running) {
                    Ok(running) => running,
                    Err(poisoned) => poisoned.into_inner(),
                };
            }
            *running += 1;
        }
        let _slot = Slot(self);
        work()
    }
}

/// A slot of a [`Gate`], given back when dropped, on unwinding too.
struct Slot<'a>(&'a Gate);

impl Drop for Slot<'_> {
    fn drop(&mut self) {
        let mut running = match self.0.running.lock() {
            Ok(running) => running,
            Err(poisoned) => poisoned.into_inner(),
        };
        *running = running.saturating_sub(1);
        self.0.freed.notify_one();
    }
}

/// How long a stop waits for the answers under way.
const STOP_GRACE: Duration = Duration::from_millis(500);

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
    let stopping = stop_on_ctrl_c(local)?;
    // The first line is the address, for a person and for a program that started the
    // server on port 0; it comes once Ctrl-C and SIGTERM stop the server cleanly, so that a
    // program may stop it as soon as it has read the line.
    println!("bdtm serve: listening on {url} (Ctrl-C stops)");
    if args.open {
        open_browser(&url);
    }
    let site = Arc::new((api::Site::new(&args.host, local.port()), Gate::new()));
    let active = Arc::new((Mutex::new(0_usize), Condvar::new()));
    accept(&listener, &stopping, &site, &active);
    // Let the answers under way finish, for a moment: a stop is prompt whatever the clients
    // do, and the threads still reading end with the process.
    let (count, freed) = &*active;
    if let Ok(count) = count.lock() {
        let _ = freed.wait_timeout_while(count, STOP_GRACE, |n| *n > 0);
    }
    Ok(("bdtm serve: stopped\n".to_owned(), None))
}

/// A flag that Ctrl-C and SIGTERM raise, waking the accept loop on `local` with a
/// connection of the handler's own so that it sees the flag.
fn stop_on_ctrl_c(local: std::net::SocketAddr) -> Result<Arc<AtomicBool>, Failure> {
    let stopping = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stopping);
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
        flag.store(true, Ordering::SeqCst);
        let _ = TcpStream::connect_timeout(&wake, Duration::from_secs(1));
    })
    .map_err(|e| Failure::Io(format!("cannot handle Ctrl-C: {e}")))?;
    Ok(stopping)
}

/// The site and its gate, shared by the connections' threads.
type SharedSite = Arc<(api::Site, Gate)>;

/// The number of connections being answered, and the signal that one ended.
type Active = Arc<(Mutex<usize>, Condvar)>;

/// Accepts connections until `stopping`, each answered on a thread of its own, at most
/// [`MAX_CONNECTIONS`] at once (the others answered 503 at once).
fn accept(listener: &TcpListener, stopping: &AtomicBool, site: &SharedSite, active: &Active) {
    for stream in listener.incoming() {
        if stopping.load(Ordering::SeqCst) {
            break;
        }
        let Ok(stream) = stream else {
            // Out of file descriptors (EMFILE) or another passing failure: wait a moment
            // rather than spin on the same error.
            std::thread::sleep(Duration::from_millis(20));
            continue;
        };
        let admitted = active.0.lock().is_ok_and(|mut count| {
            let free = *count < MAX_CONNECTIONS;
            *count += usize::from(free);
            free
        });
        if !admitted {
            busy(stream);
            continue;
        }
        let (shared, site) = (Arc::clone(active), Arc::clone(site));
        let spawned = std::thread::Builder::new().spawn(move || {
            connection(stream, &site.0, &site.1);
            let (count, freed) = &*shared;
            if let Ok(mut count) = count.lock() {
                *count -= 1;
                freed.notify_all();
            }
        });
        if spawned.is_err()
            && let Ok(mut count) = active.0.lock()
        {
            *count -= 1;
        }
    }
}

/// Answers a connection beyond [`MAX_CONNECTIONS`] with 503 and closes it, without reading
/// it (the accept loop must not wait on a client).
fn busy(mut stream: TcpStream) {
    let _ = stream.set_nonblocking(true);
    let reply = api::Reply::error(
        503,
        &format!("the calculator is answering {MAX_CONNECTIONS} connections: try again"),
        "(request)",
    );
    let _ = write_reply(&mut stream, &reply, false);
}

/// Reads one request from `stream`, answers it and closes the connection.
fn connection(mut stream: TcpStream, site: &api::Site, gate: &Gate) {
    let deadline = Instant::now() + DEADLINE;
    let _ = stream.set_write_timeout(Some(DEADLINE));
    let _ = stream.set_nodelay(true);
    let (reply, head) = match read_request(&mut stream, (site, deadline)) {
        Ok(Some((request, body))) => {
            let answer = || {
                api::handle(
                    site,
                    &api::Request {
                        method: &request.method,
                        url: &request.url,
                        host: request.host.as_deref(),
                        origin: request.origin.as_deref(),
                        content_type: request.content_type.as_deref(),
                        body: &body,
                    },
                )
            };
            let reply = std::panic::catch_unwind(|| match request.method.as_str() {
                "POST" => gate.through(answer),
                _ => answer(),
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
    // Whatever the client still sends (a body refused unread) is read and dropped for a
    // second at most in all, so that closing the connection does not reset it before the
    // answer is read, and no client keeps its thread by sending on.
    let _ = stream.shutdown(Shutdown::Write);
    let drained = Instant::now() + Duration::from_secs(1);
    let mut sink = [0_u8; 8 << 10];
    while let Ok(read) = read_before(&mut stream, &mut sink, drained) {
        if read == 0 {
            break;
        }
    }
}

/// A request's head, as the routes need it.
struct Head {
    method: String,
    url: String,
    host: Option<String>,
    origin: Option<String>,
    content_type: Option<String>,
    /// The body's length (Content-Length).
    length: usize,
    /// Whether the client waits for `100 Continue` before it sends the body.
    expects_continue: bool,
}

/// Reads into `chunk` before `deadline`: the read's timeout is what is left of it, so a
/// client dripping a byte at a time cannot take longer than the deadline in all.
fn read_before(
    stream: &mut TcpStream,
    chunk: &mut [u8],
    deadline: Instant,
) -> std::io::Result<usize> {
    let left = deadline.saturating_duration_since(Instant::now());
    if left.is_zero() {
        return Err(std::io::ErrorKind::TimedOut.into());
    }
    stream.set_read_timeout(Some(left))?;
    stream.read(chunk)
}

fn late() -> api::Reply {
    api::Reply::error(
        408,
        &format!(
            "the request did not arrive within {} s of the connection",
            DEADLINE.as_secs()
        ),
        "(request)",
    )
}

/// The request on `stream`, whole before `deadline`: `Ok(None)` when the client sent
/// nothing (a spare connection), an error answer when the request is malformed, too large
/// or late.
fn read_request(
    stream: &mut TcpStream,
    (site, deadline): (&api::Site, Instant),
) -> Result<Option<(Head, Vec<u8>)>, api::Reply> {
    let mut chunk = [0_u8; 8 << 10];
    let Some((head, start, mut buffer)) = read_head(stream, &mut chunk, deadline)? else {
        return Ok(None);
    };
    if head.length > api::MAX_BODY {
        return Err(too_large());
    }
    // A request the routes would refuse for its head alone is answered before its body is
    // read (and before a client waiting for 100 Continue is told to send it).
    if let Some(refusal) = site.refuses(
        &head.method,
        head.host.as_deref(),
        head.origin.as_deref(),
        head.content_type.as_deref(),
    ) {
        return Err(refusal);
    }
    let mut body = buffer.split_off(start);
    body.truncate(head.length);
    if body.len() < head.length && head.expects_continue {
        // The client waits for this before it sends the body (curl does, for a second).
        let _ = stream.write_all(b"HTTP/1.1 100 Continue\r\n\r\n");
    }
    read_body(stream, (&mut chunk, deadline), head.length, &mut body)?;
    Ok(Some((head, body)))
}

/// The request's head, where its body starts and the bytes read so far (the head and the
/// body's first bytes); None where the client sent nothing before it closed.
fn read_head(
    stream: &mut TcpStream,
    chunk: &mut [u8],
    deadline: Instant,
) -> Result<Option<(Head, usize, Vec<u8>)>, api::Reply> {
    let mut buffer = Vec::with_capacity(8 << 10);
    loop {
        let read = match read_before(stream, chunk, deadline) {
            Ok(0) | Err(_) if buffer.is_empty() => return Ok(None),
            Err(e)
                if e.kind() == std::io::ErrorKind::TimedOut
                    || e.kind() == std::io::ErrorKind::WouldBlock =>
            {
                return Err(late());
            }
            Ok(0) | Err(_) => {
                return Err(api::Reply::error(
                    400,
                    "the request ended before its headers",
                    "(request)",
                ));
            }
            Ok(n) => n,
        };
        // The head is parsed once its end (a blank line) has arrived, searched for in the new
        // bytes only: a client dripping a byte at a time costs linear time, not quadratic.
        let from = buffer.len().saturating_sub(3);
        buffer.extend_from_slice(&chunk[..read]);
        let ended = buffer[from..].windows(2).any(|w| w == b"\n\n")
            || buffer[from..].windows(3).any(|w| w == b"\n\r\n");
        if (ended || buffer.len() > MAX_HEAD)
            && let Some((head, start)) = parse_head(&buffer)?
        {
            return Ok(Some((head, start, buffer)));
        }
    }
}

/// Reads the rest of the body into `body`, up to `length` bytes, before `deadline`.
fn read_body(
    stream: &mut TcpStream,
    (chunk, deadline): (&mut [u8], Instant),
    length: usize,
    body: &mut Vec<u8>,
) -> Result<(), api::Reply> {
    while body.len() < length {
        let want = (length - body.len()).min(chunk.len());
        match read_before(stream, &mut chunk[..want], deadline) {
            Ok(0) => {
                return Err(api::Reply::error(
                    400,
                    "the body ended before its Content-Length",
                    "(body)",
                ));
            }
            Ok(n) => body.extend_from_slice(&chunk[..n]),
            Err(e)
                if e.kind() == std::io::ErrorKind::TimedOut
                    || e.kind() == std::io::ErrorKind::WouldBlock =>
            {
                return Err(late());
            }
            Err(e) => {
                return Err(api::Reply::error(
                    400,
                    &format!("cannot read the body: {e}"),
                    "(body)",
                ));
            }
        }
    }
    Ok(())
}

/// The head of the request in `buffer` and where its body starts, `None` while it is
/// incomplete, or the answer to a malformed or too large one.
fn parse_head(buffer: &[u8]) -> Result<Option<(Head, usize)>, api::Reply> {
    let mut headers = [httparse::EMPTY_HEADER; 64];
    let mut request = httparse::Request::new(&mut headers);
    let start = match request.parse(buffer) {
        Ok(httparse::Status::Complete(start)) if start <= MAX_HEAD => start,
        Ok(httparse::Status::Partial) if buffer.len() <= MAX_HEAD => return Ok(None),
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
    };
    let values = |name: &str| -> Vec<String> {
        request
            .headers
            .iter()
            .filter(|h| h.name.eq_ignore_ascii_case(name))
            .map(|h| String::from_utf8_lossy(h.value).trim().to_owned())
            .collect()
    };
    // Host, Origin, Content-Type and Expect are read once: a repeated one is refused, not its
    // first value taken (RFC 9112, section 3.2, for Host).
    let once = |name: &str| -> Result<Option<String>, api::Reply> {
        let mut all = values(name).into_iter();
        let first = all.next();
        match all.next() {
            Some(_) => Err(api::Reply::error(
                400,
                &format!("the request gives the {name} header twice"),
                "(request)",
            )),
            None => Ok(first),
        }
    };
    let one = |name: &str| values(name).into_iter().next();
    if one("Transfer-Encoding").is_some() {
        return Err(api::Reply::error(
            411,
            "send the body with a Content-Length, not chunked",
            "(request)",
        ));
    }
    let expects_continue = match once("Expect")? {
        None => false,
        Some(value) if value.eq_ignore_ascii_case("100-continue") => true,
        Some(value) => {
            return Err(api::Reply::error(
                417,
                &format!("Expect: {value:?} is not supported: only 100-continue"),
                "(request)",
            ));
        }
    };
    let head = Head {
        method: request.method.unwrap_or("GET").to_owned(),
        url: request.path.unwrap_or("/").to_owned(),
        host: once("Host")?,
        origin: once("Origin")?,
        content_type: once("Content-Type")?,
        length: content_length(&values("Content-Length"))?,
        expects_continue,
    };
    Ok(Some((head, start)))
}

/// The body's length from the request's Content-Length headers: digits only (RFC 9112,
/// section 6.3: no sign, no list), and every one the same where several are sent.
fn content_length(values: &[String]) -> Result<usize, api::Reply> {
    let Some(first) = values.first() else {
        return Ok(0);
    };
    if let Some(other) = values.iter().find(|v| *v != first) {
        return Err(api::Reply::error(
            400,
            &format!("the request gives two Content-Lengths, {first:?} and {other:?}"),
            "(request)",
        ));
    }
    if first.is_empty() || !first.bytes().all(|b| b.is_ascii_digit()) {
        return Err(api::Reply::error(
            400,
            &format!("Content-Length = {first:?} is not a number of bytes"),
            "(request)",
        ));
    }
    // More digits than a usize holds is far more than MAX_BODY.
    Ok(first.parse::<usize>().unwrap_or(usize::MAX))
}

fn too_large() -> api::Reply {
    api::Reply::error(
        413,
        &format!(
            "the body is larger than {} KiB, the most a request may send",
            api::MAX_BODY >> 10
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
        403 => "Forbidden",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        411 => "Length Required",
        413 => "Content Too Large",
        415 => "Unsupported Media Type",
        417 => "Expectation Failed",
        431 => "Request Header Fields Too Large",
        503 => "Service Unavailable",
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
    // The whole answer within DEADLINE: each write's timeout is what is left of it, so a
    // client that reads a few bytes at a time cannot hold its thread longer.
    let deadline = Instant::now() + DEADLINE;
    let mut bytes = text.into_bytes();
    if !head {
        bytes.extend_from_slice(reply.body.as_bytes());
    }
    let mut part = &bytes[..];
    while !part.is_empty() {
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Err(std::io::ErrorKind::TimedOut.into());
        }
        stream.set_write_timeout(Some(left))?;
        match stream.write(part) {
            Ok(0) => return Err(std::io::ErrorKind::WriteZero.into()),
            Ok(written) => part = &part[written..],
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    stream.flush()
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A route that panics gives its slot back: with one slot, the next request still runs
    /// (a panic once kept the slot, and `most` panics would have stalled every POST).
    #[test]
    fn a_panicking_route_gives_its_slot_back() {
        let gate = Gate {
            running: Mutex::new(0),
            freed: Condvar::new(),
            most: 1,
        };
        let panicked = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            gate.through(|| panic!("a route's bug"))
        }));
        assert!(panicked.is_err());
        assert_eq!(gate.running.lock().map(|n| *n).ok(), Some(0));
        assert_eq!(gate.through(|| 7), 7);
    }
}
