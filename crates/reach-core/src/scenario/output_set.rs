//! All-or-nothing output sets: the files and folders one command writes (a plan, a GIF, a
//! frames folder, a timeline) are staged beside their final names and moved into place only
//! when all are complete, under an advisory lock, so that a reader never sees a mix of two
//! runs' outputs and an interrupted, killed or failed run leaves the previous set untouched.
//!
//! ```no_run
//! use reach_core::scenario::output_set::OutputSet;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let set = OutputSet::begin(["out/t.plan.json", "out/t/frames"])?;
//! std::fs::write(set.stage("out/t.plan.json"), b"{}")?;
//! std::fs::create_dir(set.stage("out/t/frames"))?;
//! set.commit()?; // or drop `set`: nothing under the final names changes
//! # Ok(()) }
//! ```
//!
//! # How a commit works, and why a reader never sees a mix
//!
//! For each folder holding a final name, [`OutputSet::begin`] makes a staging folder there
//! (`.KEY.HASH.stage-RANDOM`, by `tempfile`, so two writers never share one), with `new/`
//! for the outputs and `old/` for the versions they replace. An output staged at
//! `new/NAME` replaces `NAME`; an output of the set that was not staged is removed (a set is
//! exactly what was staged: the timeline of an earlier `--smooth` run does not stay beside a
//! stepwise GIF). [`OutputSet::commit`] then:
//!
//! 1. syncs every staged folder to disk (the files were synced by their writer,
//!    [`write_atomic`]);
//! 2. writes the journal `.KEY.commit` beside the first output (atomically, synced with its
//!    folder): the list of outputs and staging folders. From here on the commit is decided;
//! 3. moves every old version the set replaces or removes into `old/` (then syncs the
//!    folders), and only after all of them,
//! 4. moves every staged output to its final name (then syncs the folders);
//! 5. removes the journal, then the staging folders (and the old versions in them).
//!
//! Steps 3 and 4 are the only ones that touch the final names, and step 4 starts only when
//! step 3 has finished, so at every instant the final names hold outputs of one run only:
//! the old set, a part of it (during step 3), nothing, a part of the new set (during 4), or
//! the new set. A part is visible only while the journal exists: a reader that finds no
//! journal beside the first output sees one whole set. A run killed before step 2 changed
//! nothing under the final names; its staging folder is stale, and the next run of the set
//! removes it (staging is never read as output). A run killed after step 2 leaves the
//! journal; the next run of the set finishes the commit first (roll forward: the same steps
//! 3 to 5, which skip what was done), then removes stale staging. Step 3 and 4 are renames
//! within one folder, so they need no disk space; a power cut cannot undo a synced rename.
//!
//! # The lock
//!
//! Each output has a lock file beside it (`.NAME.lock`), locked (`flock`, advisory) from
//! [`OutputSet::begin`] until the set is committed or dropped, holding the pid and command
//! line of its holder, and removed (still locked) when the set is done. A second writer of any output of a held set is refused at
//! once with [`OutputError::Busy`], which names the holder: of two runs writing one set at
//! once, one writes its whole set and the other nothing. The lock is released by the kernel
//! when its holder dies, so a killed run never blocks the next.

use super::files::{sync_dir, write_atomic};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::ffi::OsString;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The `format` of a commit journal.
const JOURNAL_FORMAT: &str = "reach-output-set/1";

/// Why an output set cannot be written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum OutputError {
    /// A file or folder cannot be made, written, synced or moved.
    #[error("{path}: cannot write: {source}")]
    Io {
        /// The file or folder.
        path: String,
        /// Why.
        #[source]
        source: io::Error,
    },
    /// Another process holds the lock of one of the set's outputs.
    #[error(
        "{path}: another run of reach is writing this output ({holder}); nothing was written: \
         wait for it to finish, or write elsewhere"
    )]
    Busy {
        /// The output.
        path: String,
        /// Its holder: `pid N: COMMAND LINE`, as the lock file says.
        holder: String,
    },
    /// The same output was named twice.
    #[error("{path}: named twice among the outputs of one command")]
    Twice {
        /// The output.
        path: String,
    },
}

impl OutputError {
    fn io(path: &Path, source: io::Error) -> Self {
        Self::Io {
            path: path.display().to_string(),
            source,
        }
    }

    /// The operating system's error, when there is one.
    pub fn io_error(&self) -> Option<&io::Error> {
        match self {
            Self::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// One output of a set.
#[derive(Debug)]
struct Entry {
    /// As the caller named it.
    given: PathBuf,
    /// Its folder, absolute.
    dir: PathBuf,
    /// Its file name.
    name: OsString,
    /// Where it is staged.
    staged: PathBuf,
}

/// A set of outputs being written: see the [module](self) for the protocol.
#[derive(Debug)]
pub struct OutputSet {
    entries: Vec<Entry>,
    /// The journal's path (beside the first output).
    journal: PathBuf,
    /// One staging folder per folder of outputs. Declared before the locks, so that it is
    /// removed before they are released.
    stages: Vec<(PathBuf, tempfile::TempDir)>,
    /// The lock files and their paths.
    locks: Vec<(PathBuf, fs::File)>,
    /// Folders [`begin`](Self::begin) created, outermost first: removed again (when empty)
    /// if the set is dropped uncommitted, so a failed run leaves nothing where was nothing.
    created: Vec<PathBuf>,
    committed: bool,
}

impl Drop for OutputSet {
    /// Removes the staging (with the old versions, after a commit), then the lock files,
    /// still locked, then releases the locks.
    fn drop(&mut self) {
        self.stages.clear();
        for (path, _) in &self.locks {
            let _ = fs::remove_file(path);
        }
        if !self.committed {
            for d in self.created.iter().rev() {
                let _ = fs::remove_dir(d);
            }
        }
    }
}

/// What the journal records of one output.
#[derive(Debug, Serialize, Deserialize)]
struct JournalEntry {
    /// The output's folder.
    dir: String,
    /// The staging folder's name in it.
    stage: String,
    /// The output's file name.
    name: String,
    /// Whether a new version was staged (otherwise the output is removed).
    present: bool,
}

/// A commit journal.
#[derive(Debug, Serialize, Deserialize)]
struct Journal {
    format: String,
    entries: Vec<JournalEntry>,
}

fn exists(p: &Path) -> bool {
    fs::symlink_metadata(p).is_ok()
}

fn utf8<'a>(p: &'a Path, what: &Path) -> Result<&'a str, OutputError> {
    p.to_str().ok_or_else(|| {
        OutputError::io(
            what,
            io::Error::new(io::ErrorKind::InvalidInput, "the path is not UTF-8 text"),
        )
    })
}

/// The file name beside `name` in `dir`: `dir/.NAME.SUFFIX`.
fn beside(dir: &Path, name: &std::ffi::OsStr, suffix: &str) -> PathBuf {
    dir.join(format!(".{}.{suffix}", name.to_string_lossy()))
}

/// FNV-1a of a path, 8 hex digits: tells apart the staging of two sets whose first outputs
/// share a file name.
fn short_hash(p: &Path) -> String {
    let mut h: u32 = 0x811c_9dc5;
    for b in p.to_string_lossy().bytes() {
        h ^= u32::from(b);
        h = h.wrapping_mul(0x0100_0193);
    }
    format!("{h:08x}")
}

/// Opens and locks `path` for the output `shown`, recording the holder in it. The lock file
/// is removed when the set is done ([`OutputSet`]'s `Drop`), so a lock taken on a file
/// just removed is retried on the new one: the lock held is always the one at `path`.
fn lock(path: &Path, shown: &Path) -> Result<fs::File, OutputError> {
    loop {
        let mut f = fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(|e| OutputError::io(path, e))?;
        #[cfg(unix)]
        {
            use rustix::fs::{flock, FlockOperation};
            use std::os::unix::fs::MetadataExt;
            match flock(&f, FlockOperation::NonBlockingLockExclusive) {
                Ok(()) => {}
                Err(e) if e == rustix::io::Errno::WOULDBLOCK => {
                    let holder = fs::read_to_string(path).unwrap_or_default();
                    let holder = holder.trim();
                    return Err(OutputError::Busy {
                        path: shown.display().to_string(),
                        holder: if holder.is_empty() {
                            "a process that has not said which".to_string()
                        } else {
                            holder.to_string()
                        },
                    });
                }
                Err(e) => return Err(OutputError::io(path, e.into())),
            }
            let held = f.metadata().map_err(|e| OutputError::io(path, e))?;
            let same = fs::metadata(path)
                .is_ok_and(|now| now.ino() == held.ino() && now.dev() == held.dev());
            if !same {
                continue;
            }
        }
        let command: Vec<String> = std::env::args().collect();
        f.set_len(0)
            .and_then(|()| writeln!(f, "pid {}: {}", std::process::id(), command.join(" ")))
            .map_err(|e| OutputError::io(path, e))?;
        return Ok(f);
    }
}

/// Syncs a staged folder's entries, and those of every folder in it (the files themselves
/// are synced by their writer: [`write_atomic`] does, before its rename).
fn sync_tree(p: &Path) -> io::Result<()> {
    if fs::symlink_metadata(p)?.is_dir() {
        for e in fs::read_dir(p)? {
            let e = e?;
            if e.file_type()?.is_dir() {
                sync_tree(&e.path())?;
            }
        }
        sync_dir(p)?;
    }
    Ok(())
}

fn remove_any(p: &Path) -> io::Result<()> {
    if fs::symlink_metadata(p)?.is_dir() {
        fs::remove_dir_all(p)
    } else {
        fs::remove_file(p)
    }
}

/// Steps 3 to 5 of a commit (see the module), from a journal: the commit itself, and the
/// roll forward of one a killed run left. Each step skips what is already done.
fn roll_forward(journal: &Path) -> Result<(), OutputError> {
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |e| OutputError::io(&p, e)
    };
    let text = fs::read_to_string(journal).map_err(io(journal))?;
    let j: Journal = serde_json::from_str(&text)
        .ok()
        .filter(|j: &Journal| j.format == JOURNAL_FORMAT)
        .ok_or_else(|| {
            OutputError::io(
                journal,
                io::Error::new(
                    io::ErrorKind::InvalidData,
                    "not a commit journal of reach: remove it by hand",
                ),
            )
        })?;
    let paths = |e: &JournalEntry| {
        let dir = PathBuf::from(&e.dir);
        let stage = dir.join(&e.stage);
        (
            dir.join(&e.name),
            stage.join("new").join(&e.name),
            stage.join("old").join(&e.name),
        )
    };
    let dirs: BTreeSet<PathBuf> = j.entries.iter().map(|e| PathBuf::from(&e.dir)).collect();
    let stages: BTreeSet<PathBuf> = j
        .entries
        .iter()
        .map(|e| Path::new(&e.dir).join(&e.stage))
        .collect();
    // 3. Every old version out of the way first.
    for e in &j.entries {
        let (fin, new, old) = paths(e);
        let pending = !e.present || exists(&new);
        if pending && exists(&fin) {
            if exists(&old) {
                remove_any(&fin).map_err(io(&fin))?;
            } else {
                fs::rename(&fin, &old).map_err(io(&fin))?;
            }
        }
    }
    for d in &dirs {
        sync_dir(d).map_err(io(d))?;
    }
    // 4. Then every new one in.
    for e in j.entries.iter().filter(|e| e.present) {
        let (fin, new, _) = paths(e);
        if exists(&new) {
            fs::rename(&new, &fin).map_err(io(&fin))?;
        }
    }
    for d in &dirs {
        sync_dir(d).map_err(io(d))?;
    }
    // 5. Done: the journal goes, then the staging with the old versions.
    fs::remove_file(journal).map_err(io(journal))?;
    if let Some(d) = journal.parent() {
        sync_dir(d).map_err(io(d))?;
    }
    for s in &stages {
        let _ = fs::remove_dir_all(s);
    }
    Ok(())
}

impl OutputSet {
    /// Starts writing the outputs `finals` (files or folders; their folders are created):
    /// locks each one, finishes a commit a killed run left, removes stale staging, and
    /// makes the staging folders. Nothing under the final names changes until
    /// [`commit`](Self::commit). The first output names the set (its journal and staging).
    pub fn begin<P: AsRef<Path>>(finals: impl IntoIterator<Item = P>) -> Result<Self, OutputError> {
        let mut entries: Vec<Entry> = Vec::new();
        let mut created = Vec::new();
        for given in finals {
            let given = given.as_ref().to_path_buf();
            let name = given
                .file_name()
                .ok_or_else(|| {
                    OutputError::io(
                        &given,
                        io::Error::new(io::ErrorKind::InvalidInput, "not a file name"),
                    )
                })?
                .to_os_string();
            let parent = match given.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            let missing: Vec<PathBuf> = parent
                .ancestors()
                .take_while(|a| !a.as_os_str().is_empty() && !exists(a))
                .map(Path::to_path_buf)
                .collect();
            fs::create_dir_all(parent).map_err(|e| OutputError::io(parent, e))?;
            created.extend(missing.into_iter().rev());
            let dir = std::path::absolute(parent).map_err(|e| OutputError::io(parent, e))?;
            utf8(&dir, &given)?;
            utf8(Path::new(&name), &given)?;
            if entries.iter().any(|e| e.dir == dir && e.name == name) {
                return Err(OutputError::Twice {
                    path: given.display().to_string(),
                });
            }
            entries.push(Entry {
                given,
                dir,
                name,
                staged: PathBuf::new(),
            });
        }
        let Some(first) = entries.first() else {
            return Ok(Self {
                entries,
                journal: PathBuf::new(),
                stages: Vec::new(),
                locks: Vec::new(),
                created,
                committed: false,
            });
        };
        let journal = beside(&first.dir, &first.name, "commit");
        let prefix = format!(
            ".{}.{}.stage-",
            first.name.to_string_lossy(),
            short_hash(&first.dir.join(&first.name))
        );
        // Try-locks never wait, so the order of locking cannot deadlock.
        let mut locks = Vec::new();
        for e in &entries {
            let path = beside(&e.dir, &e.name, "lock");
            let file = lock(&path, &e.given)?;
            locks.push((path, file));
        }
        for e in &entries {
            let j = beside(&e.dir, &e.name, "commit");
            if exists(&j) {
                roll_forward(&j)?;
            }
        }
        let dirs: BTreeSet<PathBuf> = entries.iter().map(|e| e.dir.clone()).collect();
        let mut stages = Vec::new();
        for d in dirs {
            let listing = fs::read_dir(&d).map_err(|e| OutputError::io(&d, e))?;
            for stale in listing.flatten() {
                if stale.file_name().to_string_lossy().starts_with(&prefix) {
                    let p = stale.path();
                    remove_any(&p).map_err(|e| OutputError::io(&p, e))?;
                }
            }
            let stage = tempfile::Builder::new()
                .prefix(&prefix)
                .tempdir_in(&d)
                .map_err(|e| OutputError::io(&d, e))?;
            for sub in ["new", "old"] {
                let p = stage.path().join(sub);
                fs::create_dir(&p).map_err(|e| OutputError::io(&p, e))?;
            }
            stages.push((d, stage));
        }
        for e in &mut entries {
            let (_, stage) = stages
                .iter()
                .find(|(d, _)| *d == e.dir)
                .expect("a staging folder for every folder");
            e.staged = stage.path().join("new").join(&e.name);
        }
        Ok(Self {
            entries,
            journal,
            stages,
            locks,
            created,
            committed: false,
        })
    }

    /// Where to write the output `final_path` (as given to [`begin`](Self::begin)): a path
    /// of the same file name in the staging folder, not yet existing. Write a file there,
    /// or make a folder and fill it; leave it absent to remove the output. Write files with
    /// [`write_atomic`] (every writer of `reach` does), which syncs them to disk: the commit
    /// syncs the folders, not the files again.
    ///
    /// # Panics
    ///
    /// When `final_path` is not one of the set's outputs (a bug of the caller).
    pub fn stage(&self, final_path: impl AsRef<Path>) -> &Path {
        let p = final_path.as_ref();
        self.entries
            .iter()
            .find(|e| e.given == p)
            .map(|e| e.staged.as_path())
            .unwrap_or_else(|| panic!("{} is not an output of this set", p.display()))
    }

    /// Moves every staged output into place as one set (see the module), durably, and
    /// removes the outputs of the set that were not staged. On error the final names hold
    /// the old set, or the journal is left for the next run to finish the commit.
    pub fn commit(mut self) -> Result<(), OutputError> {
        // Once a commit starts, the folders may hold the set or its journal: they stay.
        self.committed = true;
        if self.entries.is_empty() {
            return Ok(());
        }
        let mut entries = Vec::new();
        for e in &self.entries {
            let present = exists(&e.staged);
            if present {
                sync_tree(&e.staged).map_err(|err| OutputError::io(&e.staged, err))?;
            }
            let stage = e
                .staged
                .parent()
                .and_then(Path::parent)
                .and_then(Path::file_name)
                .unwrap_or_default();
            entries.push(JournalEntry {
                dir: utf8(&e.dir, &e.given)?.to_string(),
                stage: stage.to_string_lossy().into_owned(),
                name: e.name.to_string_lossy().into_owned(),
                present,
            });
        }
        for (_, stage) in &self.stages {
            let new = stage.path().join("new");
            sync_dir(&new).map_err(|e| OutputError::io(&new, e))?;
        }
        let mut text = serde_json::to_string_pretty(&Journal {
            format: JOURNAL_FORMAT.to_string(),
            entries,
        })
        .map_err(|e| OutputError::io(&self.journal, e.into()))?;
        text.push('\n');
        write_atomic(&self.journal, text.as_bytes())
            .map_err(|e| OutputError::io(&self.journal, e))?;
        if let Some(d) = self.journal.parent() {
            sync_dir(d).map_err(|e| OutputError::io(d, e))?;
        }
        roll_forward(&self.journal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(p: &Path) -> String {
        fs::read_to_string(p).unwrap()
    }

    #[test]
    fn nothing_changes_until_commit_and_a_dropped_set_leaves_no_trace() {
        let d = tempfile::tempdir().unwrap();
        let a = d.path().join("a.txt");
        let f = d.path().join("sub/frames");
        fs::write(&a, "old a").unwrap();
        let set = OutputSet::begin([&a, &f]).unwrap();
        fs::write(set.stage(&a), "new a").unwrap();
        fs::create_dir(set.stage(&f)).unwrap();
        fs::write(set.stage(&f).join("0000.png"), "new frame").unwrap();
        assert_eq!(read(&a), "old a");
        assert!(!f.exists());
        drop(set);
        assert_eq!(read(&a), "old a");
        let left: Vec<_> = fs::read_dir(d.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(left, ["a.txt"]); // no lock, no staging, and not the `sub` it created
    }

    #[test]
    fn a_commit_replaces_the_whole_set_and_removes_what_was_not_staged() {
        let d = tempfile::tempdir().unwrap();
        let (a, b, f) = (
            d.path().join("a"),
            d.path().join("b"),
            d.path().join("x/frames"),
        );
        let set = OutputSet::begin([&a, &b, &f]).unwrap();
        fs::write(set.stage(&a), "1").unwrap();
        fs::write(set.stage(&b), "1").unwrap();
        fs::create_dir(set.stage(&f)).unwrap();
        fs::write(set.stage(&f).join("0001.png"), "1").unwrap();
        set.commit().unwrap();
        let set = OutputSet::begin([&a, &b, &f]).unwrap();
        fs::write(set.stage(&a), "2").unwrap();
        fs::create_dir(set.stage(&f)).unwrap();
        fs::write(set.stage(&f).join("0000.png"), "2").unwrap();
        set.commit().unwrap();
        assert_eq!(read(&a), "2");
        assert!(!b.exists(), "b was not staged: removed");
        let frames: Vec<_> = fs::read_dir(&f)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(frames, ["0000.png"]);
        // No staging, journal, old version or lock file is left.
        for dir in [d.path(), &d.path().join("x")] {
            for e in fs::read_dir(dir).unwrap() {
                let n = e.unwrap().file_name().to_string_lossy().into_owned();
                assert!(!n.starts_with('.'), "{n}");
            }
        }
    }

    #[test]
    fn a_second_writer_is_refused_naming_the_holder() {
        let d = tempfile::tempdir().unwrap();
        let a = d.path().join("a");
        let held = OutputSet::begin([&a]).unwrap();
        let e = OutputSet::begin([d.path().join("b"), a.clone()]).unwrap_err();
        let text = e.to_string();
        assert!(matches!(e, OutputError::Busy { .. }), "{text}");
        assert!(
            text.contains(&format!("(pid {}: ", std::process::id())),
            "{text}"
        );
        drop(held);
        OutputSet::begin([&a]).unwrap();
    }

    #[test]
    fn a_killed_commit_is_rolled_forward_and_stale_staging_removed() {
        let d = tempfile::tempdir().unwrap();
        let (a, b) = (d.path().join("a"), d.path().join("b"));
        let set = OutputSet::begin([&a, &b]).unwrap();
        fs::write(set.stage(&a), "1").unwrap();
        fs::write(set.stage(&b), "1").unwrap();
        set.commit().unwrap();
        // A commit killed after step 3 moved `a` aside: the journal is there, `a` is not.
        let set = OutputSet::begin([&a, &b]).unwrap();
        fs::write(set.stage(&a), "2").unwrap();
        fs::write(set.stage(&b), "2").unwrap();
        let stage = set
            .stage(&a)
            .parent()
            .unwrap()
            .parent()
            .unwrap()
            .to_path_buf();
        let journal = Journal {
            format: JOURNAL_FORMAT.into(),
            entries: ["a", "b"]
                .iter()
                .map(|n| JournalEntry {
                    dir: std::path::absolute(d.path())
                        .unwrap()
                        .to_str()
                        .unwrap()
                        .into(),
                    stage: stage.file_name().unwrap().to_str().unwrap().into(),
                    name: (*n).into(),
                    present: true,
                })
                .collect(),
        };
        fs::write(
            d.path().join(".a.commit"),
            serde_json::to_string(&journal).unwrap(),
        )
        .unwrap();
        fs::rename(&a, stage.join("old/a")).unwrap();
        // The process dies: its staging stays (forget skips the removal on drop).
        std::mem::forget(set);
        // A run killed before committing left stale staging too.
        let stale = d.path().join(format!(
            ".a.{}.stage-killed",
            short_hash(&std::path::absolute(&a).unwrap())
        ));
        fs::create_dir_all(stale.join("new")).unwrap();
        // The forgotten set still holds its locks in this process; its lock files are left
        // as after a kill, but locked: removing them stands for the kernel's release.
        for n in [".a.lock", ".b.lock"] {
            fs::remove_file(d.path().join(n)).unwrap();
        }
        let set = OutputSet::begin([&a, &b]).unwrap();
        assert_eq!((read(&a), read(&b)), ("2".into(), "2".into()));
        assert!(!d.path().join(".a.commit").exists());
        assert!(!stage.exists() && !stale.exists());
        drop(set);
    }
}
