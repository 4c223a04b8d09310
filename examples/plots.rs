//! Writes the simulation figures of a mission as `<mission stem>-<figure>.svg` into a directory
//! (the pictures of the README and `docs/img/`):
//!
//! ```text
//! cargo run --release --example plots -- missions/updated-planning.mission docs/img/
//! ```

use missionc::diagnostic::{render, render_diagnostic};
use missionc::sim::flight::fly;
use missionc::sim::plot::figures;
use missionc::wind::WindField;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [file, dir] = args.as_slice() else {
        eprintln!("usage: plots MISSION_FILE OUTPUT_DIR");
        return ExitCode::from(2);
    };
    match run(Path::new(file), Path::new(dir)) {
        Ok(written) => {
            for p in written {
                println!("wrote {}", p.display());
            }
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprint!("{message}");
            ExitCode::from(1)
        }
    }
}

fn run(file: &Path, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let name = file.display().to_string();
    let source =
        std::fs::read_to_string(file).map_err(|e| format!("error: cannot read {name}: {e}\n"))?;
    let outcome = missionc::check_source(&source);
    let has_errors = outcome.has_errors();
    let Some(mission) = outcome.mission.clone().filter(|_| !has_errors) else {
        let problems: Vec<String> = outcome
            .problems
            .iter()
            .map(|p| render(&name, &source, p, false))
            .collect();
        return Err(problems.concat());
    };
    let plan = missionc::plan::compile(&mission)
        .map_err(|e| render_diagnostic(&name, &source, e, false))?;
    let flight = fly(&mission, &plan, &WindField::new(&mission.wind))
        .map_err(|e| render_diagnostic(&name, &source, e, false))?;
    let figures = figures(&mission, &plan, &flight)
        .map_err(|e| render_diagnostic(&name, &source, e, false))?;
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "mission".to_string());
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("error: cannot create {}: {e}\n", dir.display()))?;
    // Everything is drawn before anything is written: a failure leaves no partial set.
    figures
        .into_iter()
        .map(|f| {
            let path = dir.join(format!("{stem}-{}", f.file_name));
            std::fs::write(&path, f.svg)
                .map_err(|e| format!("error: cannot write {}: {e}\n", path.display()))?;
            Ok(path)
        })
        .collect()
}
