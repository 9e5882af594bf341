//! Writing output files so that no reader ever sees half of one.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// Writes `path` so that no reader ever sees half of it:
/// - a regular file (or a new one) through a temporary file in the same folder,
///   created exclusively under an unpredictable name, synced, and renamed over
///   `path` only once `write` has succeeded; on any error the temporary file is
///   removed and a previous `path` is left intact;
/// - a symbolic link: the same for the file it points to (the link stays);
/// - `-`, a character device or a FIFO: written straight through as a stream
///   (`-o /dev/null` must not replace the device);
/// - a directory, socket or block device: an error, before anything is written.
///
/// While it runs the temporary file is listed in [`remove_pending`]'s
/// registry, so a signal handler can delete it before the process exits.
///
/// # Errors
/// An [`io::Error`] when `path` is a folder, socket or block device, its links nest more than 40 deep, the temporary
/// file cannot be created (folder missing or read-only), or `write`, flushing, syncing or the rename fails.
pub fn write_atomically<F>(path: &Path, write: F) -> io::Result<()>
where
    F: FnOnce(&mut BufWriter<File>) -> io::Result<()>,
{
    match target_of(path)? {
        Target::File(target) => {
            let tmp = write_temporary(&target, write)?;
            rename_all(&[(tmp, target)]).map_err(|(_, e)| e)
        }
        Target::Stream(file) => {
            let mut out = BufWriter::new(file);
            write(&mut out)?;
            out.flush()
        }
    }
}

/// Whether writing `path` streams the bytes rather than replacing a file: `-`, a
/// character device or a FIFO (links followed), as [`write_atomically`] tells them.
pub fn is_stream(path: &Path) -> bool {
    matches!(kind_of(path), Ok(Kind::Stdout | Kind::Stream))
}

/// Where the bytes for an output path go.
enum Target {
    /// A regular file, replaced atomically (the final target of any links).
    File(PathBuf),
    /// A stream opened for writing: standard output, a character device or a FIFO.
    Stream(File),
}

/// What a path names for writing, found before anything is opened: the one
/// classification behind [`write_atomically`] and [`check_writable`].
enum Kind {
    /// `-`.
    Stdout,
    /// A character device or a FIFO (links followed, `/dev/stdout` too).
    Stream,
    /// A regular file or nothing yet: the final target of any links.
    File(PathBuf),
}

fn kind_of(path: &Path) -> io::Result<Kind> {
    use std::os::unix::fs::FileTypeExt;
    if path.as_os_str() == "-" {
        return Ok(Kind::Stdout);
    }
    match fs::metadata(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Kind::File(resolve_links(path)?)),
        Err(e) => Err(e),
        Ok(m) if m.is_file() => Ok(Kind::File(resolve_links(path)?)),
        Ok(m) if m.file_type().is_char_device() || m.file_type().is_fifo() => Ok(Kind::Stream),
        Ok(m) => {
            let kind = if m.is_dir() { "a folder" } else { "not a regular file, device or FIFO" };
            Err(io::Error::other(format!("`{}` is {kind}", path.display())))
        }
    }
}

/// What writing `path` means; see [`write_atomically`].
fn target_of(path: &Path) -> io::Result<Target> {
    match kind_of(path)? {
        Kind::Stdout => {
            use std::os::fd::AsFd;
            Ok(Target::Stream(File::from(io::stdout().as_fd().try_clone_to_owned()?)))
        }
        Kind::Stream => Ok(Target::Stream(fs::OpenOptions::new().write(true).open(path)?)),
        Kind::File(target) => Ok(Target::File(target)),
    }
}

/// The path a chain of symbolic links ends at (which may not exist yet).
fn resolve_links(path: &Path) -> io::Result<PathBuf> {
    let mut current = path.to_owned();
    for _ in 0..40 {
        match fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let next = fs::read_link(&current)?;
                current = match current.parent() {
                    Some(dir) if next.is_relative() => dir.join(next),
                    _ => next,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(io::Error::other(format!("`{}`: too many levels of symbolic links", path.display())))
}

/// Checks before any work that `path` can be written by [`write_atomically`]:
/// not a folder or socket, and its folder exists.
///
/// # Errors
/// What would make the write fail, with the path in the message.
pub fn check_writable(path: &Path) -> io::Result<()> {
    let Kind::File(target) = kind_of(path)? else {
        return Ok(());
    };
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => PathBuf::from("."),
    };
    if dir.is_dir() {
        Ok(())
    } else {
        Err(io::Error::new(io::ErrorKind::NotFound, format!("the folder `{}` does not exist", dir.display())))
    }
}

/// Writes one file of a group given to [`write_together`].
pub type Writer<'a> = Box<dyn FnOnce(&mut BufWriter<File>) -> io::Result<()> + 'a>;

/// Writes several files that belong together (a ROS map's YAML and image, a
/// `.npy` and its frame): every file goes to its temporary sibling first, and
/// only when all are on disk are they renamed, in the order given, under the
/// registry's lock, so a signal never leaves one new file beside an old
/// partner. On an error before the renames nothing is replaced; the failing
/// path is returned.
///
/// # Errors
/// The first path that fails and its [`io::Error`], for the reasons of [`write_atomically`]; a stream target is already
/// written then, and a failed rename leaves the files renamed before it replaced.
pub fn write_together(files: Vec<(&Path, Writer<'_>)>) -> Result<(), (PathBuf, io::Error)> {
    let mut written: Vec<(PathBuf, PathBuf)> = Vec::with_capacity(files.len());
    for (path, write) in files {
        let target = match target_of(path) {
            Ok(Target::File(target)) => target,
            Ok(Target::Stream(file)) => {
                let mut out = BufWriter::new(file);
                if let Err(e) = write(&mut out).and_then(|()| out.flush()) {
                    discard(written.into_iter().map(|(tmp, _)| tmp));
                    return Err((path.to_owned(), e));
                }
                continue;
            }
            Err(e) => {
                discard(written.into_iter().map(|(tmp, _)| tmp));
                return Err((path.to_owned(), e));
            }
        };
        match write_temporary(&target, write) {
            Ok(tmp) => written.push((tmp, target)),
            Err(e) => {
                discard(written.into_iter().map(|(tmp, _)| tmp));
                return Err((path.to_owned(), e));
            }
        }
    }
    rename_all(&written)
}

/// The bytes of one file for [`write_together`].
pub fn bytes_writer(bytes: &[u8]) -> Writer<'_> {
    Box::new(move |w: &mut BufWriter<File>| w.write_all(bytes))
}

/// An output written at offsets rather than front to back (a map written a
/// window at a time): its temporary sibling, created as [`write_atomically`]
/// creates one and sized to the final length, is renamed over the output by
/// [`commit`](InPlaceOutput::commit) and removed if dropped before, so nothing
/// half-written ever appears under the output's name. Offsets need a regular file:
/// `-`, a device or a FIFO is an error. Writes take `&self` (positioned writes), so
/// threads may write disjoint parts at once.
pub struct InPlaceOutput {
    file: File,
    tmp: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl InPlaceOutput {
    /// The temporary sibling of `path` (the final target of any links), `len` bytes of zeros.
    ///
    /// # Errors
    /// [`io::ErrorKind::InvalidInput`] for `-`, a character device or a FIFO; otherwise those of
    /// [`write_atomically`] and of sizing the file.
    pub fn create(path: &Path, len: u64) -> io::Result<InPlaceOutput> {
        let target = match kind_of(path)? {
            Kind::File(target) => target,
            Kind::Stdout | Kind::Stream => {
                return Err(io::Error::new(io::ErrorKind::InvalidInput, "not a regular file"));
            }
        };
        let (file, tmp) = {
            let mut pending = pending();
            let (file, tmp) = temporary_sibling(&target)?;
            pending.push(tmp.clone());
            (file, tmp)
        };
        let out = InPlaceOutput { file, tmp, target, committed: false };
        // Sparse until written; a full disk shows when the windows are written.
        out.file.set_len(len)?;
        Ok(out)
    }

    /// Writes `bytes` at `offset` of the temporary file.
    ///
    /// # Errors
    /// The operating system's, e.g. a full disk.
    pub fn write_at(&self, bytes: &[u8], offset: u64) -> io::Result<()> {
        std::os::unix::fs::FileExt::write_all_at(&self.file, bytes, offset)
    }

    /// Reads back `bytes.len()` bytes at `offset` of the temporary file.
    ///
    /// # Errors
    /// The operating system's.
    pub fn read_at(&self, bytes: &mut [u8], offset: u64) -> io::Result<()> {
        std::os::unix::fs::FileExt::read_exact_at(&self.file, bytes, offset)
    }

    /// Syncs the file, writes `companions` (e.g. a `.npy`'s frame) to their temporary
    /// siblings, and renames this output and then them, in order, as [`write_together`] does.
    ///
    /// # Errors
    /// The path that failed and its error; nothing is renamed unless every file was written.
    pub fn commit(mut self, companions: Vec<(&Path, Writer<'_>)>) -> Result<(), (PathBuf, io::Error)> {
        self.file.sync_all().map_err(|e| (self.target.clone(), e))?;
        let mut written = vec![(self.tmp.clone(), self.target.clone())];
        for (path, write) in companions {
            let done = match target_of(path) {
                Ok(Target::File(target)) => write_temporary(&target, write).map(|tmp| written.push((tmp, target))),
                Ok(Target::Stream(_)) => Err(io::Error::new(io::ErrorKind::InvalidInput, "not a regular file")),
                Err(e) => Err(e),
            };
            if let Err(e) = done {
                // This output's own temporary file goes when `self` is dropped.
                discard(written.into_iter().skip(1).map(|(tmp, _)| tmp));
                return Err((path.to_owned(), e));
            }
        }
        // From here the temporary files are renamed or removed by `rename_all`.
        self.committed = true;
        rename_all(&written)
    }
}

impl Drop for InPlaceOutput {
    fn drop(&mut self) {
        if !self.committed {
            discard([self.tmp.clone()]);
        }
    }
}

/// Writes `path`'s temporary sibling and syncs it; registered in the pending
/// list until renamed or discarded. On error it is already removed.
fn write_temporary<F>(path: &Path, write: F) -> io::Result<PathBuf>
where
    F: FnOnce(&mut BufWriter<File>) -> io::Result<()>,
{
    // Created exclusively (O_EXCL) under a random name: a link planted beside the
    // output can neither be followed nor guessed.
    // Created and registered under the registry's lock: a signal handler
    // either runs before the file exists or sees it in the list.
    let (file, tmp) = {
        let mut pending = pending();
        let (file, tmp) = temporary_sibling(path)?;
        pending.push(tmp.clone());
        (file, tmp)
    };
    let result = (|| {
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
/// Inside a [`Batch`] the files are kept for its commit instead.
fn rename_all<P: AsRef<Path>>(files: &[(PathBuf, P)]) -> Result<(), (PathBuf, io::Error)> {
    let mut pending = pending();
    if let Some(batch) = batch().as_mut() {
        for (tmp, path) in files {
            batch.stage(Step::Rename(tmp.clone(), path.as_ref().to_owned()), &mut pending);
        }
        return Ok(());
    }
    rename_now(files, &mut pending)
}

fn rename_now<P: AsRef<Path>>(files: &[(PathBuf, P)], pending: &mut Vec<PathBuf>) -> Result<(), (PathBuf, io::Error)> {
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

/// A command's outputs as one transaction: while a batch is open, every file
/// written (by [`write_atomically`], [`write_together`] or an
/// [`InPlaceOutput`]) stays in its temporary sibling, and [`Batch::commit`]
/// renames them all at the end, so a command that fails on its second output
/// has replaced none (`solve -o a.map --picture b.png` on a full disk leaves
/// `a.map` as it was). Dropped without a commit, the batch removes them.
/// Streams (`-`, devices, FIFOs) are written straight through all the same.
pub struct Batch(());

enum Step {
    /// A temporary file and the target it replaces.
    Rename(PathBuf, PathBuf),
    /// A file to remove (a stale sidecar), if it exists.
    Remove(PathBuf),
}

#[derive(Default)]
struct Staged {
    steps: Vec<Step>,
}

impl Staged {
    /// Adds `step`; a second write of one target replaces the first's temporary file.
    fn stage(&mut self, step: Step, pending: &mut Vec<PathBuf>) {
        let target = match &step {
            Step::Rename(_, target) | Step::Remove(target) => target.clone(),
        };
        self.steps.retain(|old| match old {
            Step::Rename(tmp, t) if *t == target => {
                let _ = fs::remove_file(tmp);
                pending.retain(|p| p != tmp);
                false
            }
            Step::Remove(t) => *t != target,
            Step::Rename(..) => true,
        });
        self.steps.push(step);
    }
}

static BATCH: Mutex<Option<Staged>> = Mutex::new(None);

fn batch() -> MutexGuard<'static, Option<Staged>> {
    BATCH.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl Batch {
    /// Opens the batch of this process (one at a time: a second `begin` before the first ends is `None`).
    pub fn begin() -> Option<Batch> {
        let mut batch = batch();
        if batch.is_some() {
            return None;
        }
        *batch = Some(Staged::default());
        Some(Batch(()))
    }

    /// Where the bytes written for `target` are until the commit: its temporary file, or `target` itself when
    /// nothing is staged for it (for a command that reads an output back, e.g. to draw it).
    pub fn staged(target: &Path) -> PathBuf {
        let target = resolve_links(target).unwrap_or_else(|_| target.to_owned());
        batch()
            .as_ref()
            .and_then(|b| {
                b.steps.iter().rev().find_map(|s| match s {
                    Step::Rename(tmp, t) if *t == target => Some(tmp.clone()),
                    _ => None,
                })
            })
            .unwrap_or(target)
    }

    /// Renames every staged file over its target and removes the staged removals, in the order written, under the
    /// registry's lock.
    ///
    /// # Errors
    /// The first target that could not be replaced or removed; the files after it are removed, not renamed.
    pub fn commit(self) -> Result<(), (PathBuf, io::Error)> {
        let staged = batch().take().unwrap_or_default();
        let mut pending = pending();
        let mut result = Ok(());
        for step in staged.steps {
            match step {
                Step::Rename(tmp, target) => {
                    if result.is_ok() {
                        result = rename_now(&[(tmp, target)], &mut pending);
                    } else {
                        let _ = fs::remove_file(&tmp);
                        pending.retain(|p| p != &tmp);
                    }
                }
                Step::Remove(path) if result.is_ok() => match fs::remove_file(&path) {
                    Err(e) if e.kind() != io::ErrorKind::NotFound => result = Err((path, e)),
                    _ => {}
                },
                Step::Remove(_) => {}
            }
        }
        result
    }
}

impl Drop for Batch {
    fn drop(&mut self) {
        let Some(staged) = batch().take() else { return };
        let mut pending = pending();
        for step in staged.steps {
            if let Step::Rename(tmp, _) = step {
                let _ = fs::remove_file(&tmp);
                pending.retain(|p| p != &tmp);
            }
        }
    }
}

/// Removes `path` if it exists; inside a [`Batch`], at its commit (a stale sidecar goes with the new map, not before).
///
/// # Errors
/// The operating system's, when `path` exists and cannot be removed.
pub fn remove_file(path: &Path) -> io::Result<()> {
    let mut pending = pending();
    if let Some(batch) = batch().as_mut() {
        batch.stage(Step::Remove(path.to_owned()), &mut pending);
        return Ok(());
    }
    drop(pending);
    match fs::remove_file(path) {
        Err(e) if e.kind() != io::ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    }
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

/// Deletes every temporary file a [`write_atomically`] is writing now and
/// every folder given to `remove_on_signal`, and keeps the registry locked
/// (so no write can rename one afterwards) until the returned guard is
/// dropped. For a signal handler about to exit.
pub fn remove_pending() -> MutexGuard<'static, Vec<PathBuf>> {
    let mut pending = pending();
    for tmp in pending.drain(..) {
        let _ = fs::remove_file(tmp);
    }
    let mut folders = SCRATCH.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    for folder in folders.drain(..) {
        let _ = fs::remove_dir_all(folder);
    }
    pending
}

/// Scratch folders to delete if a signal ends the process.
static SCRATCH: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// A scratch folder of this process, deleted when dropped, on a signal
/// ([`remove_pending`]) and on any error path: benchmarks write gigabytes there.
pub struct ScratchDir(tempfile::TempDir);

impl ScratchDir {
    /// A new folder `PREFIX-XXXXXX` (random) in `base`.
    ///
    /// # Errors
    /// An [`io::Error`] when the folder cannot be created in `base` (e.g. `base` does not exist or is read-only).
    pub fn new_in(base: &Path, prefix: &str) -> io::Result<ScratchDir> {
        let dir = tempfile::Builder::new().prefix(&format!("{prefix}-")).tempdir_in(base)?;
        remove_on_signal(dir.path());
        Ok(ScratchDir(dir))
    }

    /// Where the folder is.
    pub fn path(&self) -> &Path {
        self.0.path()
    }
}

impl Drop for ScratchDir {
    fn drop(&mut self) {
        let mut folders = SCRATCH.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        folders.retain(|f| f != self.0.path());
    }
}

fn remove_on_signal(folder: &Path) {
    SCRATCH.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).push(folder.to_owned());
}

/// A new file `dir/.name.PID.XXXXXX.gridlore.tmp` beside `path` (same file
/// system, so the rename is atomic), created exclusively under a random name.
/// Temporary files of `path` left by gridlore processes that are gone (killed
/// by SIGKILL, a power cut) are deleted first.
fn temporary_sibling(path: &Path) -> io::Result<(File, PathBuf)> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.to_owned(),
        _ => PathBuf::from("."),
    };
    remove_stale_siblings(&dir, &name);
    use std::os::unix::fs::PermissionsExt;
    // The mode `File::create` would give (0666 less the umask), or the replaced file's own.
    let mode = fs::metadata(path).map_or(fs::Permissions::from_mode(0o666), |m| m.permissions());
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}.{}.", std::process::id()))
        .suffix(".gridlore.tmp")
        .permissions(mode)
        .tempfile_in(dir)?;
    tmp.keep().map_err(|e| e.error)
}

/// Deletes `dir/.name.PID.*.gridlore.tmp` files whose process no longer runs
/// (told by `/proc/PID`; without `/proc` nothing is deleted). Unlinking a
/// planted symbolic link removes the link, never its target.
fn remove_stale_siblings(dir: &Path, name: &str) {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return;
    }
    let Ok(entries) = fs::read_dir(dir) else { return };
    let prefix = format!(".{name}.");
    for entry in entries.flatten() {
        let file = entry.file_name();
        let Some(rest) = file.to_str().and_then(|f| f.strip_prefix(&prefix)?.strip_suffix(".gridlore.tmp")) else {
            continue;
        };
        let Some(pid) = rest.split_once('.').and_then(|(pid, _)| pid.parse::<u32>().ok()) else { continue };
        if pid != std::process::id() && !proc.join(pid.to_string()).exists() {
            let _ = fs::remove_file(entry.path());
        }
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
        write_together(vec![(&b, bytes_writer(b"old image")), (&a, bytes_writer(b"old yaml"))]).expect("first write");
        write_together(vec![(&b, bytes_writer(b"new image")), (&a, bytes_writer(b"new yaml"))]).expect("second write");
        assert_eq!(fs::read(&b).expect("b"), b"new image");
        assert_eq!(fs::read(&a).expect("a"), b"new yaml");
        // The second file cannot be created (its folder is missing): the first is not replaced.
        let missing = dir.path().join("no_such_dir").join("a.yaml");
        let (failed, _) = write_together(vec![(&b, bytes_writer(b"newer image")), (&missing, bytes_writer(b"x"))])
            .expect_err("must fail");
        assert_eq!(failed, missing);
        assert_eq!(fs::read(&b).expect("b"), b"new image", "nothing replaced");
        let names: Vec<String> = fs::read_dir(dir.path())
            .expect("dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into())
            .collect();
        assert_eq!(names.len(), 2, "no temporary file left: {names:?}");
    }

    #[test]
    fn an_output_written_in_place_appears_whole_or_not_at_all() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("m.npy");
        fs::write(&path, "old").expect("old");
        let count = || fs::read_dir(dir.path()).expect("dir").count();
        // Parts written out of order; dropped before the commit, nothing changes.
        let out = InPlaceOutput::create(&path, 6).expect("create");
        out.write_at(b"def", 3).expect("write");
        assert_eq!(count(), 2, "the temporary file lies beside the output");
        drop(out);
        assert_eq!((fs::read(&path).expect("read"), count()), (b"old".to_vec(), 1));
        // A companion that cannot be written: neither file is replaced, no temporary file stays.
        let out = InPlaceOutput::create(&path, 6).expect("create");
        out.write_at(b"abc", 0).expect("write");
        let missing = dir.path().join("no/such/folder/m.frame.json");
        let (failed, _) = out.commit(vec![(&missing, bytes_writer(b"{}"))]).expect_err("a missing folder");
        assert_eq!(failed, missing);
        assert_eq!((fs::read(&path).expect("read"), count()), (b"old".to_vec(), 1));
        // Committed with its companion: both appear; unwritten bytes are zeros.
        let out = InPlaceOutput::create(&path, 6).expect("create");
        out.write_at(b"ab", 0).expect("write");
        let sidecar = dir.path().join("m.frame.json");
        out.commit(vec![(&sidecar, bytes_writer(b"{}"))]).expect("commit");
        assert_eq!(fs::read(&path).expect("read"), b"ab\0\0\0\0");
        assert_eq!((fs::read(&sidecar).expect("sidecar"), count()), (b"{}".to_vec(), 2));
        assert!(InPlaceOutput::create(Path::new("-"), 1).is_err() && is_stream(Path::new("/dev/null")));
    }

    #[test]
    fn a_symlink_is_followed_and_its_target_replaced() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().expect("tempdir");
        let target = dir.path().join("victim.txt");
        fs::write(&target, "old").expect("write");
        fs::set_permissions(&target, fs::Permissions::from_mode(0o640)).expect("chmod");
        let link = dir.path().join("out.map");
        std::os::unix::fs::symlink("victim.txt", &link).expect("symlink");
        write_atomically(&link, |w| w.write_all(b"new")).expect("write");
        assert!(fs::symlink_metadata(&link).expect("link").file_type().is_symlink(), "the link stays");
        assert_eq!(fs::read_to_string(&target).expect("read"), "new");
        assert_eq!(fs::metadata(&target).expect("meta").permissions().mode() & 0o777, 0o640, "mode kept");
        assert_eq!(fs::read_dir(dir.path()).expect("dir").count(), 2, "no temporary file left");
    }

    #[test]
    fn devices_and_fifos_are_streams_and_folders_are_errors() {
        use std::os::unix::fs::FileTypeExt;
        write_atomically(Path::new("/dev/null"), |w| w.write_all(b"gone")).expect("write");
        assert!(fs::metadata("/dev/null").expect("meta").file_type().is_char_device());
        let dir = tempfile::tempdir().expect("tempdir");
        let fifo = dir.path().join("f.map");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo").success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || fs::read_to_string(fifo).expect("read fifo"))
        };
        write_atomically(&fifo, |w| w.write_all(b"through")).expect("write fifo");
        assert_eq!(reader.join().expect("reader"), "through");
        assert!(fs::metadata(&fifo).expect("meta").file_type().is_fifo(), "the FIFO stays");
        let err = write_atomically(dir.path(), |w| w.write_all(b"x")).expect_err("a folder");
        assert!(err.to_string().contains("is a folder"), "{err}");
        assert!(check_writable(&dir.path().join("no/such/dir/x.map")).is_err());
    }

    #[test]
    fn temporary_names_are_unpredictable_and_exclusive() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("d.map");
        let (_, a) = temporary_sibling(&path).expect("first");
        let (_, b) = temporary_sibling(&path).expect("second");
        assert_ne!(a, b);
        assert!(a.file_name().expect("name").to_string_lossy().starts_with(".d.map."));
    }

    #[test]
    fn a_link_planted_at_a_temporary_name_is_never_followed() {
        let dir = tempfile::tempdir().expect("tempdir");
        let victim = dir.path().join("victim.txt");
        fs::write(&victim, "precious").expect("write");
        let path = dir.path().join("d.map");
        // The old predictable name, and this process's prefix with guessed endings.
        let mut planted = vec![dir.path().join(format!(".d.map.gridlore-{}.tmp", std::process::id()))];
        planted.extend(
            ["AAAAAA", "000000", "aaaaaa"]
                .map(|g| dir.path().join(format!(".d.map.{}.{g}.gridlore.tmp", std::process::id()))),
        );
        for link in &planted {
            std::os::unix::fs::symlink(&victim, link).expect("symlink");
        }
        write_atomically(&path, |w| w.write_all(b"derived\n")).expect("write");
        assert_eq!(fs::read_to_string(&victim).expect("victim"), "precious");
        assert!(fs::symlink_metadata(&path).expect("meta").file_type().is_file(), "the output is a plain file");
        assert_eq!(fs::read(&path).expect("read"), b"derived\n");
    }

    #[test]
    fn temporary_files_of_dead_processes_are_removed() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("d.map");
        // PID 4194305 is above Linux's largest PID (2^22): no such process.
        let dead = dir.path().join(".d.map.4194305.AbCdEf.gridlore.tmp");
        let alive = dir.path().join(format!(".d.map.{}.AbCdEf.gridlore.tmp", std::process::id()));
        let other = dir.path().join(".e.map.4194305.AbCdEf.gridlore.tmp");
        for f in [&dead, &alive, &other] {
            fs::write(f, b"half").expect("plant");
        }
        write_atomically(&path, |w| w.write_all(b"new\n")).expect("write");
        assert!(!dead.exists(), "a dead process's temporary file is removed");
        assert!(alive.exists(), "a running process's temporary file stays");
        assert!(other.exists(), "another output's temporary file stays");
        assert_eq!(fs::read(&path).expect("read"), b"new\n");
    }
}
