//! Writing output files.

use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary file beside `path` that is renamed over it.
fn temporary(path: &Path) -> PathBuf {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "plan".into());
    dir.join(format!(".{file_name}.{}.tmp", std::process::id()))
}

fn write_synced(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut f = std::fs::File::create(path)?;
    f.write_all(bytes)?;
    f.sync_all()
}

/// Writes `bytes` to a temporary file beside `path`, flushes it to disk and renames it over
/// `path`: readers see the old file or the whole new one, never a part (an interrupted run
/// leaves at most the temporary file, which is removed on any error here).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_all(&[(path, bytes)]).map_err(|(_, e)| e)
}

/// [`write_atomic`] for several files: every temporary file is written and synced before the
/// first rename, so an error while writing leaves none of the files changed (the temporary
/// ones are removed). The error names the file it is about.
pub fn write_atomic_all(files: &[(&Path, &[u8])]) -> Result<(), (PathBuf, std::io::Error)> {
    let temps: Vec<PathBuf> = files.iter().map(|(p, _)| temporary(p)).collect();
    let cleanup = |from: usize| {
        for t in &temps[from..] {
            let _ = std::fs::remove_file(t);
        }
    };
    for (i, (path, bytes)) in files.iter().enumerate() {
        if let Err(e) = write_synced(&temps[i], bytes) {
            cleanup(0);
            return Err((path.to_path_buf(), e));
        }
    }
    for (i, (path, _)) in files.iter().enumerate() {
        if let Err(e) = std::fs::rename(&temps[i], path) {
            cleanup(i);
            return Err((path.to_path_buf(), e));
        }
    }
    Ok(())
}
