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
    let tmp = write_temporary(path, write)?;
    rename_all(&[(tmp, path)]).map_err(|(_, e)| e)
}

/// Writes several files that belong together (a ROS map's YAML and image):
/// every file goes to its temporary sibling first, and only when all are on
/// disk are they renamed, in the order given, under the registry's lock, so
/// a signal never leaves one new file beside an old partner. On an error
/// before the renames nothing is replaced; the failing path is returned.
pub fn write_together(files: &[(&Path, &[u8])]) -> Result<(), (PathBuf, io::Error)> {
    let mut written: Vec<(PathBuf, &Path)> = Vec::with_capacity(files.len());
    for &(path, bytes) in files {
        match write_temporary(path, |w| w.write_all(bytes)) {
            Ok(tmp) => written.push((tmp, path)),
            Err(e) => {
                discard(written.into_iter().map(|(tmp, _)| tmp));
                return Err((path.to_owned(), e));
            }
        }
    }
    rename_all(&written)
}

/// Writes `path`'s temporary sibling and syncs it; registered in the pending
/// list until renamed or discarded. On error it is already removed.
fn write_temporary<F>(path: &Path, write: F) -> io::Result<PathBuf>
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
        out.get_ref().sync_all()
    })();
    match result {
        Ok(()) => Ok(tmp),
        Err(e) => {
            discard([tmp]);
            Err(e)
        }
    }
}

/// Renames every temporary file over its target under the registry's lock: a
/// signal handler in [`remove_pending`] either waits for all the renames or
/// deletes the files first. Stops at the first failure, removing the rest.
fn rename_all<P: AsRef<Path>>(files: &[(PathBuf, P)]) -> Result<(), (PathBuf, io::Error)> {
    let mut pending = pending();
    let mut result = Ok(());
    for (tmp, path) in files {
        if result.is_ok() {
            if let Err(e) = fs::rename(tmp, path.as_ref()) {
                result = Err((path.as_ref().to_owned(), e));
                let _ = fs::remove_file(tmp);
            }
        } else {
            let _ = fs::remove_file(tmp);
        }
        pending.retain(|p| p != tmp);
    }
    result
}

/// Removes temporary files and forgets them.
fn discard(tmps: impl IntoIterator<Item = PathBuf>) {
    let mut pending = pending();
    for tmp in tmps {
        let _ = fs::remove_file(&tmp);
        pending.retain(|p| p != &tmp);
    }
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

    #[test]
    fn files_written_together_replace_both_or_neither() {
        let dir = tempfile::tempdir().expect("tempdir");
        let (a, b) = (dir.path().join("a.yaml"), dir.path().join("a.pgm"));
        write_together(&[(&b, b"old image"), (&a, b"old yaml")]).expect("first write");
        write_together(&[(&b, b"new image"), (&a, b"new yaml")]).expect("second write");
        assert_eq!(fs::read(&b).expect("b"), b"new image");
        assert_eq!(fs::read(&a).expect("a"), b"new yaml");
        // The second file cannot be created (its folder is missing): the first is not replaced.
        let missing = dir.path().join("no_such_dir").join("a.yaml");
        let (failed, _) = write_together(&[(&b, b"newer image"), (&missing, b"x")]).expect_err("must fail");
        assert_eq!(failed, missing);
        assert_eq!(fs::read(&b).expect("b"), b"new image", "nothing replaced");
        let names: Vec<String> = fs::read_dir(dir.path())
            .expect("dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into())
            .collect();
        assert_eq!(names.len(), 2, "no temporary file left: {names:?}");
    }
}
