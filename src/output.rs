//! Writing output files so that no reader ever sees half of one.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// Writes `path` through a temporary file in the same folder that is renamed
/// over `path` only once `write` has succeeded and the data is on disk. On any
/// error the temporary file is removed and a previous `path` is left intact.
///
/// While it runs the temporary file is listed in [`remove_pending`]'s
/// registry, so a signal handler can delete it before the process exits.
pub fn write_atomically<F>(path: &Path, write: F) -> io::Result<()>
where
    F: FnOnce(&mut BufWriter<File>) -> io::Result<()>,
{
    let tmp = temporary_sibling(path);
    pending().push(tmp.clone());
    let result = (|| {
        let file = File::create(&tmp)?;
        let mut out = BufWriter::new(file);
        write(&mut out)?;
        out.flush()?;
        out.get_ref().sync_all()?;
        // Renamed under the registry's lock: a signal handler in
        // `remove_pending` either waits for the rename or deletes the file first.
        let mut pending = pending();
        let renamed = fs::rename(&tmp, path);
        pending.retain(|p| p != &tmp);
        renamed
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
        pending().retain(|p| p != &tmp);
    }
    result
}

/// Temporary files being written now.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Deletes every temporary file a [`write_atomically`] is writing now, and
/// keeps the registry locked (so no write can rename one afterwards) until
/// the returned guard is dropped. For a signal handler about to exit.
pub fn remove_pending() -> MutexGuard<'static, Vec<PathBuf>> {
    let mut pending = pending();
    for tmp in pending.drain(..) {
        let _ = fs::remove_file(tmp);
    }
    pending
}

/// `dir/.name.gridlore-<pid>.tmp`: hidden, unique per process, same file system as `path`.
fn temporary_sibling(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp_name = format!(".{name}.gridlore-{}.tmp", std::process::id());
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.join(tmp_name),
        _ => PathBuf::from(tmp_name),
    }
}

/// True when `output` names the same file as one of `inputs` (so writing it would destroy an input).
pub fn is_same_file(output: &Path, inputs: &[&Path]) -> bool {
    let Ok(out) = fs::canonicalize(output) else {
        return false;
    };
    inputs.iter().any(|i| fs::canonicalize(i).is_ok_and(|i| i == out))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_write_keeps_previous_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("out.map");
        write_atomically(&path, |w| w.write_all(b"old\n")).expect("first write");
        let err = write_atomically(&path, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("interrupted"))
        });
        assert!(err.is_err());
        assert_eq!(fs::read_to_string(&path).expect("read"), "old\n");
        let leftovers: Vec<_> = fs::read_dir(dir.path()).expect("dir").collect();
        assert_eq!(leftovers.len(), 1, "the temporary file is removed");
    }
}
