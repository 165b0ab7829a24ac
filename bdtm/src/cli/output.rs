//! What the subcommands share: reading files, writing output whole or not at all, and the
//! failures with their exit codes.

use std::io::{IsTerminal as _, Write as _};
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use bekker_files::{FileFormat, parse_scenario, parse_scenario_and_uncertainty};
use bekker_report::{Scenario, Uncertainty};
use bekker_study::{RiskError, RiskOption, SweepError};

/// A failure and its exit code.
pub(crate) enum Failure {
    /// Bad input: exit 2.
    Input(String),
    /// A file could not be read or written: exit 1.
    Io(String),
    /// Standard output was closed by its reader (`bdtm … | head`): the command ends quietly
    /// with exit 0, as Unix filters do.
    ClosedOutput,
}

/// The most worker threads a run starts.
const MAX_THREADS: usize = 256;

/// The one thread pool of a run of `--threads threads` (0: every core of the machine), which
/// the run's sweeps or analyses all use.
pub(crate) fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, Failure> {
    if threads > MAX_THREADS {
        return Err(Failure::Input(format!(
            "--threads {threads}: at most {MAX_THREADS} (0 takes every core of the machine)"
        )));
    }
    // 0 is every core of the machine, as the help says (rayon's own 0 would read
    // RAYON_NUM_THREADS, which the help does not mention).
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = if threads == 0 {
        cores.min(MAX_THREADS)
    } else {
        threads
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Failure::Io(format!("cannot start {threads} threads: {e}")))
}

/// A sweep's error in the CLI's words: an axis is the `--vary` that gave it.
pub(crate) fn sweep_message(error: &SweepError) -> String {
    match error {
        SweepError::Spec { spec, message } => format!("--vary {spec:?}: {message}"),
        other => other.to_string(),
    }
}

/// A risk analysis's error in the CLI's words: an axis is the `--vary` that gave it, an
/// option of the analysis the command-line option that sets it.
pub(crate) fn risk_message(error: &RiskError) -> String {
    match error {
        RiskError::Axes(error) => sweep_message(error),
        RiskError::Axis { axis, message } => format!("--vary {axis}: {message}"),
        RiskError::Option {
            option,
            value,
            allowed,
        } => {
            let option = match option {
                RiskOption::TargetWidth => "--target-ci".to_owned(),
                RiskOption::Samples => "--samples".to_owned(),
                other => other.to_string(),
            };
            format!("{option} = {value} is out of range: allowed {allowed}")
        }
        other => other.to_string(),
    }
}

/// The failure of a write to standard output: quiet when the reader has gone, else an IO
/// failure about `what`.
pub(crate) fn stdout_failure(what: &str, e: std::io::Error) -> Failure {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        Failure::ClosedOutput
    } else {
        Failure::Io(format!("cannot write {what} to standard output: {e}"))
    }
}

/// The temporary files being written, which the signal handler removes.
static PENDING: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());

/// Removes the temporary files being written when the user stops the command (Ctrl-C,
/// SIGTERM, SIGHUP), then exits with 130: the files they would have replaced stay as they
/// were, and nothing is left behind.
pub(crate) fn remove_temporaries_on_signals() {
    let _ = ctrlc::set_handler(|| {
        if let Ok(mut pending) = PENDING.lock() {
            for path in pending.drain(..) {
                let _ = std::fs::remove_file(path);
            }
        }
        std::process::exit(130);
    });
}

/// Refuses an output `target` that is one of the command's `inputs` (the same file, also
/// through links): writing it would replace the input with the output.
pub(crate) fn not_an_input(target: &Path, inputs: &[&Path]) -> Result<(), Failure> {
    use std::os::unix::fs::MetadataExt as _;
    let Ok(written) = std::fs::metadata(target) else {
        return Ok(());
    };
    for input in inputs {
        if let Ok(read) = std::fs::metadata(input)
            && read.dev() == written.dev()
            && read.ino() == written.ino()
        {
            return Err(Failure::Input(format!(
                "{} is the input {}: writing it would replace the input; give another file",
                target.display(),
                input.display()
            )));
        }
    }
    Ok(())
}

/// An error of the `tempfile` crate in the operating system's own words, without the
/// temporary file's name, which the user never gave (the crate appends ` at path "…"`).
fn without_path(error: &std::io::Error) -> String {
    let text = error.to_string();
    match text.split_once(" at path \"") {
        Some((words, _)) => words.to_owned(),
        None => text,
    }
}

/// Writes a file through a temporary file beside it, renamed into place on success (so a
/// failure leaves no half-written file, and a signal removes the temporary file). The
/// temporary file is created new with a random name (O_EXCL, so that nothing planted at its
/// name is followed) and given the target's permissions. Through a symbolic link, the file it
/// points to is replaced, not the link; a link that leads nowhere (dangling or looping) is
/// refused; a device such as /dev/null or a FIFO is written in place.
pub(crate) fn write_whole<T>(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<&mut std::fs::File>) -> std::io::Result<T>,
) -> Result<T, Failure> {
    let shown = path.display();
    let fail = |e: std::io::Error| Failure::Io(format!("cannot write {shown}: {e}"));
    let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    let real = match std::fs::metadata(path) {
        // A device (/dev/null, a terminal) or a FIFO is written in place: renaming a file
        // over it would replace it.
        Ok(meta) if !meta.is_file() && !meta.is_dir() => {
            let mut file = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(fail)?;
            let mut writer = std::io::BufWriter::with_capacity(1 << 20, &mut file);
            let value = write(&mut writer).map_err(fail)?;
            std::io::Write::flush(&mut writer).map_err(fail)?;
            return Ok(value);
        }
        // A regular file, perhaps through a link: the file is replaced, not the link.
        Ok(_) => std::fs::canonicalize(path).map_err(fail)?,
        Err(_) if is_link => {
            return Err(Failure::Io(format!(
                "cannot write {shown}: it is a symbolic link that leads to no file (dangling or looping); give the file itself"
            )));
        }
        Err(_) => path.to_owned(),
    };
    let file_name = real
        .file_name()
        .ok_or_else(|| Failure::Io(format!("cannot write {shown}: not a file name")))?;
    let directory = match real.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => std::path::PathBuf::from("."),
    };
    let mut prefix = std::ffi::OsString::from(".");
    prefix.push(file_name);
    prefix.push(".");
    // A new file gets 0666 less the umask, as any file the command creates; a replaced one
    // keeps its own permissions.
    let kept = std::fs::metadata(&real).ok().map(|m| m.permissions());
    let mut temporary = tempfile::Builder::new()
        .prefix(&prefix)
        .suffix(".tmp")
        .permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666))
        .tempfile_in(&directory)
        // The operating system's own words, without the temporary file's name.
        .map_err(|e| Failure::Io(format!("cannot write {shown}: {}", without_path(&e))))?;
    let temporary_path = temporary.path().to_owned();
    if let Ok(mut pending) = PENDING.lock() {
        pending.push(temporary_path.clone());
    }
    let forget = || {
        if let Ok(mut pending) = PENDING.lock() {
            pending.retain(|p| p != &temporary_path);
        }
    };
    let result = (|| {
        let value = {
            let mut writer = std::io::BufWriter::with_capacity(1 << 20, temporary.as_file_mut());
            let value = write(&mut writer)?;
            std::io::Write::flush(&mut writer)?;
            value
        };
        if let Some(permissions) = kept {
            std::fs::set_permissions(&temporary_path, permissions)?;
        }
        temporary.persist(&real).map_err(|e| e.error)?;
        Ok(value)
    })();
    forget();
    result.map_err(fail)
}

/// The largest input file (a scenario or measurements), in bytes: 16 MiB.
pub(crate) const MAX_INPUT_BYTES: u64 = 16 << 20;

/// A file's text: an IO failure when it cannot be read, an input failure when it is not text
/// (`what` says what it should have been).
pub(crate) fn read_text(path: &Path, what: &str) -> Result<String, Failure> {
    use std::io::Read as _;
    let shown = path.display();
    let io = |e: std::io::Error| Failure::Io(format!("cannot read {shown}: {e}"));
    // Read at most one byte past the limit (a FIFO has no length to ask for first).
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|file| file.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes))
        .map_err(io)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(Failure::Input(format!(
            "{shown}: larger than {} MiB, the most an input file may hold",
            MAX_INPUT_BYTES >> 20
        )));
    }
    String::from_utf8(bytes)
        .map_err(|_| Failure::Input(format!("{shown}: not UTF-8 text, so not {what}")))
}

/// Reads and checks a scenario file.
pub(crate) fn load(path: &Path) -> Result<Scenario, Failure> {
    let shown = path.display();
    let text = read_text(path, "a TOML or JSON scenario")?;
    let format = FileFormat::from_file_name(&path.to_string_lossy());
    parse_scenario(&text, format).map_err(|e| Failure::Input(format!("{shown}: {e}")))
}

/// Reads and checks a scenario file with its `[uncertainty]` table.
pub(crate) fn load_uncertain(path: &Path) -> Result<(Scenario, Uncertainty), Failure> {
    let shown = path.display();
    let text = read_text(path, "a TOML or JSON scenario")?;
    let format = FileFormat::from_file_name(&path.to_string_lossy());
    parse_scenario_and_uncertainty(&text, format)
        .map_err(|e| Failure::Input(format!("{shown}: {e}")))
}

/// Prefixes an input failure with the file it came from.
pub(crate) fn in_file(path: Option<&Path>, failure: Failure) -> Failure {
    match (path, failure) {
        (Some(path), Failure::Input(message)) => {
            Failure::Input(format!("{}: {message}", path.display()))
        }
        (_, failure) => failure,
    }
}

/// `value` as pretty-printed JSON with a final line break.
pub(crate) fn json_text(value: &impl serde::Serialize) -> Result<String, Failure> {
    let mut text = serde_json::to_string_pretty(value)
        .map_err(|e| Failure::Input(format!("cannot write JSON: {e}")))?;
    text.push('\n');
    Ok(text)
}

/// Prints `text`, or writes it to `path` through a temporary file renamed into place, so
/// that the file is written whole or not at all.
pub(crate) fn emit(text: &str, path: Option<&Path>) -> Result<(), Failure> {
    // `-` is standard output and `none` no output, for every command's --output.
    if path.is_some_and(|p| p == Path::new("none")) {
        return Ok(());
    }
    let Some(path) = path.filter(|p| *p != Path::new("-")) else {
        let mut stdout = std::io::stdout().lock();
        return stdout
            .write_all(text.as_bytes())
            .and_then(|()| stdout.flush())
            .map_err(|e| stdout_failure("the output", e));
    };
    write_whole(path, |writer| writer.write_all(text.as_bytes()))
}

/// Writes `bytes` (a PNG) to `path`, whole or not at all, as [`emit`] writes a text to a file.
pub(crate) fn emit_bytes(bytes: &[u8], path: &Path) -> Result<(), Failure> {
    write_whole(path, |writer| writer.write_all(bytes))
}

/// A progress bar on standard error, once a run has gone on for a second: `progress` of
/// `total` (in `unit`s) done, until `done`.
fn show_progress(
    (progress, done): (&AtomicU64, &AtomicBool),
    total: u64,
    started: Instant,
    unit: &str,
) {
    let mut shown = false;
    while !done.load(Ordering::Relaxed) {
        std::thread::sleep(std::time::Duration::from_millis(200));
        let elapsed = started.elapsed().as_secs_f64();
        if elapsed < 1.0 {
            continue;
        }
        let count = progress.load(Ordering::Relaxed);
        let fraction = if total > 0 {
            (count as f64 / total as f64).min(1.0)
        } else {
            1.0
        };
        let filled = (fraction * 40.0) as usize;
        eprint!(
            "\r[{}{}] {:5.1} % {:.2e} {unit}/s",
            "#".repeat(filled),
            " ".repeat(40 - filled),
            100.0 * fraction,
            count as f64 / elapsed
        );
        shown = true;
    }
    if shown {
        eprintln!();
    }
}

/// Runs `work` with a progress bar of `total` `unit`s on standard error when it is a
/// terminal (`work` adds to the counter it is given).
pub(crate) fn with_progress<T>(total: u64, unit: &str, work: impl FnOnce(&AtomicU64) -> T) -> T {
    let progress = AtomicU64::new(0);
    let done = AtomicBool::new(false);
    let started = Instant::now();
    /// Ends the bar however `work` ends (a panic must not leave the scope waiting on it).
    struct Done<'a>(&'a AtomicBool);
    impl Drop for Done<'_> {
        fn drop(&mut self) {
            self.0.store(true, Ordering::Relaxed);
        }
    }
    std::thread::scope(|scope| {
        if std::io::stderr().is_terminal() {
            scope.spawn(|| show_progress((&progress, &done), total, started, unit));
        }
        let _done = Done(&done);
        work(&progress)
    })
}
