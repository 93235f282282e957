//! Finding input files and writing artifacts atomically (temporary file, then rename).

use super::EmitError;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Expands the command line's inputs: files as given, directories to their `*.toml` files
/// (sorted by name, not recursive).
pub fn collect_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let entries = std::fs::read_dir(input)
                .map_err(|e| format!("cannot read the directory {}: {e}", input.display()))?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "toml"))
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(format!("no .toml files in {}", input.display()));
            }
            out.extend(found);
        } else {
            out.push(input.clone());
        }
    }
    Ok(out)
}

fn io_error(path: &Path, e: std::io::Error) -> EmitError {
    EmitError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes `contents` to `path` through a temporary file in the same folder and a rename, so
/// that a reader never sees a half-written file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), EmitError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{file_name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io_error(path, e));
    }
    Ok(())
}

/// Writes every artifact into `out/name/`. The name was validated as `[a-z][a-z0-9_]*` by the
/// model; it is checked again here, and a symbolic link in place of the folder is refused.
pub fn write_folder(
    out: &Path,
    name: &str,
    artifacts: &[(String, Vec<u8>)],
) -> Result<PathBuf, EmitError> {
    let valid = name.starts_with(|c: char| c.is_ascii_lowercase())
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    let dir = out.join(name);
    if !valid {
        return Err(EmitError::Io {
            path: dir.display().to_string(),
            message: "the name must match [a-z][a-z0-9_]*".into(),
        });
    }
    if let Ok(meta) = std::fs::symlink_metadata(&dir) {
        if meta.file_type().is_symlink() {
            return Err(EmitError::Io {
                path: dir.display().to_string(),
                message: "is a symbolic link; refusing to write through it".into(),
            });
        }
    }
    std::fs::create_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
    for (file, contents) in artifacts {
        write_atomic(&dir.join(file), contents)?;
    }
    Ok(dir)
}
