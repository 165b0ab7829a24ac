//! `bdtm sweep`: a design-space sweep, its CSV streamed to a file or standard output and its
//! summary printed.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use bekker_study::{Axis, Sweep, SweepRun};

use super::args::{SummaryFormat, SweepArgs};
use super::output::{
    Failure, load, not_an_input, stdout_failure, sweep_message, thread_pool, with_progress,
    write_whole,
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
    let started = Instant::now();
    let pool = thread_pool(threads)?;
    let threads_used = pool.current_num_threads();
    let outcome = with_progress(plan.configs(), "configs", |progress| {
        let pool = Some(&pool);
        match output {
            Some("none") => plan
                .run::<std::io::Error>(pool, None, progress)
                .map_err(|e| Failure::Io(e.to_string())),
            Some(file) => write_whole(Path::new(file), |writer| {
                writer.write_all(plan.csv_header().as_bytes())?;
                let mut sink = |text: &str| writer.write_all(text.as_bytes());
                plan.run(pool, Some(&mut sink), progress)
            }),
            None => {
                let mut stdout = std::io::BufWriter::new(std::io::stdout().lock());
                let run = stdout
                    .write_all(plan.csv_header().as_bytes())
                    .and_then(|()| {
                        let mut sink = |text: &str| stdout.write_all(text.as_bytes());
                        plan.run(pool, Some(&mut sink), progress)
                    });
                run.and_then(|summary| stdout.flush().map(|()| summary))
                    .map_err(|e| stdout_failure("the sweep's CSV", e))
            }
        }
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
