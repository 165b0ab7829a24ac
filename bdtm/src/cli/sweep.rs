//! `bdtm sweep`: a design-space sweep, its CSV streamed to a file or standard output and its
//! summary printed.

use std::io::{IsTerminal as _, Write as _};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use bekker_study::{Axis, Sweep, SweepRun, SweepSummary};

use super::args::{SummaryFormat, SweepArgs};
use super::output::{
    Failure, load, not_an_input, stdout_failure, sweep_message, thread_pool, write_whole,
};

/// Runs the sweep `args` describes: the CSV goes where `--output` says, the summary to
/// standard output (to standard error when the CSV goes to standard output).
pub(crate) fn sweep(args: &SweepArgs) -> Result<(String, Option<PathBuf>), Failure> {
    let (vary, threads, all_rows) = (&args.vary, args.threads, args.all_rows);
    let scenario = load(&args.scenario)?;
    // `-` is standard output, as when the option is omitted.
    let output = args.output.as_deref().filter(|&o| o != "-");
    if let Some(file) = output.filter(|&o| o != "none") {
        not_an_input(Path::new(file), &[&args.scenario])?;
    }
    let axes = vary
        .iter()
        .map(|spec| Axis::parse(spec))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| Failure::Input(sweep_message(&e)))?;
    let plan = Sweep::new(scenario, axes.clone(), all_rows)
        .map_err(|e| Failure::Input(sweep_message(&e)))?;
    let progress = AtomicU64::new(0);
    let done = AtomicBool::new(false);
    let started = Instant::now();
    let pool = thread_pool(threads)?;
    let threads_used = pool.current_num_threads();
    let outcome = std::thread::scope(|scope| {
        if std::io::stderr().is_terminal() {
            scope.spawn(|| show_progress(&progress, &done, plan.configs(), started));
        }
        let pool = Some(&pool);
        let result: Result<SweepSummary, Failure> = match output {
            Some("none") => plan
                .run::<std::io::Error>(pool, None, &progress)
                .map_err(|e| Failure::Io(e.to_string())),
            Some(file) => write_whole(Path::new(file), |writer| {
                writer.write_all(plan.csv_header().as_bytes())?;
                let mut sink = |text: &str| writer.write_all(text.as_bytes());
                plan.run(pool, Some(&mut sink), &progress)
            }),
            None => {
                let mut stdout = std::io::BufWriter::new(std::io::stdout().lock());
                let run = stdout
                    .write_all(plan.csv_header().as_bytes())
                    .and_then(|()| {
                        let mut sink = |text: &str| stdout.write_all(text.as_bytes());
                        plan.run(pool, Some(&mut sink), &progress)
                    });
                run.and_then(|summary| stdout.flush().map(|()| summary))
                    .map_err(|e| stdout_failure("the sweep's CSV", e))
            }
        };
        done.store(true, Ordering::Relaxed);
        result
    });
    let seconds = started.elapsed().as_secs_f64();
    let summary = outcome?;
    let run = SweepRun {
        summary: &summary,
        axes: &axes,
        seconds,
        threads: threads_used,
    };
    let text = match args.summary {
        SummaryFormat::Text => run.render_text(),
        SummaryFormat::Json => {
            let mut text = serde_json::to_string(&run)
                .map_err(|e| Failure::Input(format!("cannot write JSON: {e}")))?;
            text.push('\n');
            text
        }
    };
    if output.is_none() {
        // The CSV went to standard output: the summary goes to standard error.
        eprint!("{text}");
        Ok((String::new(), None))
    } else {
        Ok((text, None))
    }
}

/// A progress bar on standard error, once the sweep has run for a second.
fn show_progress(progress: &AtomicU64, done: &AtomicBool, total: u64, started: Instant) {
    let mut shown = false;
    while !done.load(Ordering::Relaxed) {
        std::thread::sleep(std::time::Duration::from_millis(200));
        let elapsed = started.elapsed().as_secs_f64();
        if elapsed < 1.0 {
            continue;
        }
        let count = progress.load(Ordering::Relaxed);
        let fraction = if total > 0 {
            count as f64 / total as f64
        } else {
            1.0
        };
        let filled = (fraction * 40.0) as usize;
        eprint!(
            "\r[{}{}] {:5.1} % {:.2e} configs/s",
            "#".repeat(filled.min(40)),
            " ".repeat(40 - filled.min(40)),
            100.0 * fraction,
            count as f64 / elapsed
        );
        shown = true;
    }
    if shown {
        eprintln!();
    }
}
