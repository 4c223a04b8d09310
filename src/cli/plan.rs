//! `missionc plan`: check, compile (with a progress bar on a terminal), emit, write
//! (atomically when to files).

use super::{checked, color, output::write_atomic_all, Checked, EXIT_ERRORS, EXIT_USAGE};
use crate::PlanFormat;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use missionc::diagnostic::render_diagnostic;
use missionc::emit::{EmitError, Format};
use missionc::plan::{Progress, Stage};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::mpsc;
use std::time::Duration;

/// A run shorter than this shows no progress bar.
const PROGRESS_DELAY: Duration = Duration::from_millis(500);

pub fn plan(file: &Path, output: Option<&Path>, format: PlanFormat) -> ExitCode {
    let Checked {
        name,
        source,
        mission,
    } = match checked(file) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let compiled =
        match with_progress_bar(|report| missionc::plan::compile_with_progress(&mission, report)) {
            Ok(p) => p,
            Err(e) => {
                eprint!("{}", render_diagnostic(&name, &source, e, color()));
                return ExitCode::from(EXIT_ERRORS);
            }
        };
    let format = match format {
        PlanFormat::Json => Format::Json,
        PlanFormat::Qgc => Format::Qgc,
        PlanFormat::Waypoints => Format::Waypoints,
        PlanFormat::Kml => Format::Kml,
        PlanFormat::Geojson => Format::GeoJson,
        PlanFormat::Csv => Format::Csv,
    };
    let texts = match missionc::emit::emit(&compiled, &mission, format) {
        Ok(t) => t,
        Err(e) => {
            eprint!("{}", render_diagnostic(&name, &source, e, color()));
            return ExitCode::from(EXIT_ERRORS);
        }
    };
    match output {
        None => {
            let [text] = texts.as_slice() else {
                eprintln!(
                    "error: the plan has {} tours, one file each: give `-o OUT` (writes OUT-tour1.{}, ...)",
                    texts.len(),
                    extension(format)
                );
                return ExitCode::from(EXIT_USAGE);
            };
            let mut stdout = std::io::stdout().lock();
            if stdout.write_all(text.as_bytes()).is_err() {
                return ExitCode::from(EXIT_USAGE);
            }
        }
        Some(path) => {
            let paths = output_paths(path, texts.len(), extension(format));
            let files: Vec<(&Path, &[u8])> = paths
                .iter()
                .map(PathBuf::as_path)
                .zip(texts.iter().map(|t| t.as_bytes()))
                .collect();
            if let Err((p, e)) = write_atomic_all(&files) {
                let e = EmitError::Write {
                    path: p.display().to_string(),
                    reason: e.to_string(),
                };
                eprint!("{}", render_diagnostic(&name, &source, e, color()));
                return ExitCode::from(EXIT_USAGE);
            }
        }
    }
    ExitCode::SUCCESS
}

/// The extension of a format's files when OUT has none.
fn extension(format: Format) -> &'static str {
    match format {
        Format::Json => "json",
        Format::Qgc => "plan",
        Format::Waypoints => "waypoints",
        Format::Kml => "kml",
        Format::GeoJson => "geojson",
        Format::Csv => "csv",
    }
}

/// One file: OUT itself. Several (one per tour): OUT's stem, `-tour<k>` (1-based), OUT's
/// extension or `default_ext`: `-o flight.plan` gives `flight-tour1.plan`, ...
pub fn output_paths(out: &Path, count: usize, default_ext: &str) -> Vec<PathBuf> {
    if count == 1 {
        return vec![out.to_path_buf()];
    }
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "plan".into());
    let ext = out
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_else(|| default_ext.into());
    (1..=count)
        .map(|k| out.with_file_name(format!("{stem}-tour{k}.{ext}")))
        .collect()
}

/// Runs `work` with a progress bar on stderr, drawn only when stderr is a terminal and the
/// work takes longer than [`PROGRESS_DELAY`]; the bar is cleared when it ends.
pub fn with_progress_bar<T>(work: impl FnOnce(&dyn Fn(Progress)) -> T) -> T {
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    if let Ok(style) =
        ProgressStyle::with_template("{spinner} {msg:<24} [{bar:30}] {pos}/{len} {elapsed}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    let (done, wait) = mpsc::channel::<()>();
    let timer = (std::io::stderr().is_terminal()).then(|| {
        let shown = bar.clone();
        std::thread::spawn(move || {
            if wait.recv_timeout(PROGRESS_DELAY) == Err(mpsc::RecvTimeoutError::Timeout) {
                shown.set_draw_target(ProgressDrawTarget::stderr());
                shown.enable_steady_tick(Duration::from_millis(100));
            }
        })
    });
    let result = work(&|p: Progress| {
        bar.set_message(match p.stage {
            Stage::Matrix => "travel-time matrix",
            Stage::Routing => "routing",
            Stage::Legs => "legs",
        });
        bar.set_length(p.total as u64);
        bar.set_position(p.done as u64);
    });
    drop(done);
    if let Some(t) = timer {
        let _ = t.join();
    }
    bar.finish_and_clear();
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_file_is_out_several_are_numbered_tours() {
        assert_eq!(
            output_paths(Path::new("out/flight.plan"), 1, "plan"),
            vec![PathBuf::from("out/flight.plan")]
        );
        assert_eq!(
            output_paths(Path::new("out/flight.plan"), 2, "plan"),
            vec![
                PathBuf::from("out/flight-tour1.plan"),
                PathBuf::from("out/flight-tour2.plan")
            ]
        );
        assert_eq!(
            output_paths(Path::new("flight"), 2, "plan")[1],
            PathBuf::from("flight-tour2.plan")
        );
        assert_eq!(
            output_paths(Path::new("out/flight"), 2, "waypoints")[0],
            PathBuf::from("out/flight-tour1.waypoints")
        );
    }
}
