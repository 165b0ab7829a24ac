//! What the subcommands share: reading files, writing output whole or not at all, and the
//! failures with their exit codes.

use std::io::Write as _;
use std::path::Path;

use bekker_report::{FileFormat, Scenario, parse_scenario};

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

/// The failure of a write to standard output: quiet when the reader has gone, else an IO
/// failure about `what`.
pub(crate) fn stdout_failure(what: &str, e: std::io::Error) -> Failure {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        Failure::ClosedOutput
    } else {
        Failure::Io(format!("cannot write {what} to standard output: {e}"))
    }
}

/// Writes a file through a temporary file beside it, renamed into place on success (so a
/// failure leaves no half-written file). Through a symbolic link, the file it points to is
/// replaced, not the link; a device such as /dev/null or a FIFO is written in place.
pub(crate) fn write_whole<T>(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<T>,
) -> Result<T, Failure> {
    let shown = path.display();
    let fail = |e: std::io::Error| Failure::Io(format!("cannot write {shown}: {e}"));
    let fill = |file: std::fs::File| {
        let mut writer = std::io::BufWriter::with_capacity(1 << 20, file);
        let value = write(&mut writer)?;
        writer.flush()?;
        Ok(value)
    };
    // What the path names, following symbolic links.
    let real = match std::fs::metadata(path) {
        // A device (/dev/null, a terminal) or a FIFO is written in place: renaming a file
        // over it would replace it.
        Ok(meta) if !meta.is_file() && !meta.is_dir() => {
            return std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .and_then(fill)
                .map_err(fail);
        }
        // A regular file, perhaps through a link: the file is replaced, not the link.
        Ok(_) => std::fs::canonicalize(path).map_err(fail)?,
        Err(_) => path.to_owned(),
    };
    let path = real.as_path();
    let file_name = path
        .file_name()
        .ok_or_else(|| Failure::Io(format!("cannot write {shown}: not a file name")))?;
    let mut temporary_name = std::ffi::OsString::from(".");
    temporary_name.push(file_name);
    temporary_name.push(format!(".{}.tmp", std::process::id()));
    let temporary = path.with_file_name(temporary_name);
    std::fs::File::create(&temporary)
        .and_then(fill)
        .and_then(|value| std::fs::rename(&temporary, path).map(|()| value))
        .map_err(|e| {
            let _ = std::fs::remove_file(&temporary);
            fail(e)
        })
}

/// A file's text: an IO failure when it cannot be read, an input failure when it is not text
/// (`what` says what it should have been).
pub(crate) fn read_text(path: &Path, what: &str) -> Result<String, Failure> {
    let shown = path.display();
    let bytes =
        std::fs::read(path).map_err(|e| Failure::Io(format!("cannot read {shown}: {e}")))?;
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
    let Some(path) = path else {
        let mut stdout = std::io::stdout().lock();
        return stdout
            .write_all(text.as_bytes())
            .and_then(|()| stdout.flush())
            .map_err(|e| stdout_failure("the output", e));
    };
    write_whole(path, |writer| writer.write_all(text.as_bytes()))
}
