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
//! A commit is one rename: the only step that changes what the final names show is atomic,
//! so at every instant they show one whole set, the old one or the new one (or nothing,
//! when there was none). How, depends on the set:
//!
//! - **One output** (a plan file, a trajectory, a page, a folder such as `simulate`'s
//!   `--out`): it is staged beside its final name (in `.KEY.stage-RANDOM/new/`, by
//!   `tempfile`, so two writers never share a staging folder) and renamed over it. A file
//!   replaces a file in one `rename`; a folder replaces a folder (or a file the other) in one
//!   `renameat2(RENAME_EXCHANGE)` on Linux, after which the old version, now in the staging
//!   folder, is removed. Elsewhere (or on a file system without `RENAME_EXCHANGE`) a folder
//!   replacing a folder takes the journaled moves below.
//! - **Several outputs, on Unix** (`run`: plan, GIF, timeline and frames folder; `render`,
//!   `bench`, `trajectory` with CSV and JSON, `gen`): every final name is a relative symbolic
//!   link through one name, `.KEY.set`, beside the first output, which links to the set's
//!   folder `.KEY.set-RANDOM` holding the outputs themselves (`d0/` for those of the first
//!   output's folder, `d1/` for the next folder, and so on). `out/cluttered.gif` links to
//!   `.cluttered.plan.json.HASH.set/d0/cluttered.gif`, `out/cluttered/frames` to
//!   `../.cluttered.plan.json.HASH.set/d1/frames`. A run writes a fresh set folder; the
//!   commit syncs it, makes the links it lacks (they dangle until the swap: an output the
//!   old set did not have stays absent), then renames a new `.KEY.set` link over the old
//!   one, the one atomic step, and after it removes the links of outputs the new set lacks
//!   (they dangle: already absent) and the old set folder. A set owns exactly its final
//!   names, `.KEY.set`, the `.KEY.set-*` folders and the lock files: nothing else in the
//!   folders is touched. `KEY` is the first output's name and a hash of the list of outputs
//!   relative to its folder: a command writing other outputs (`render` without `--svg`
//!   after one with it) is another set, which takes over the names they share by the
//!   journaled moves and leaves the other names, and the other set's folder, as they were;
//!   when it took the other set's last name (a set folder lists its names in `names`), that
//!   set's link and folder are removed after the commit.
//!   A copied or moved folder (`cp -R` keeps links) is the same set.
//! - **Otherwise** (Windows; a final name that is not yet such a link, as written by an
//!   earlier version of `reach`, by hand or by another command sharing one output): the
//!   journaled moves below, where an output's new version is its link, when there is one.
//!
//! A set is exactly what was staged: an output of the set that was not staged is removed
//! (the timeline of an earlier `--smooth` run does not stay beside a stepwise GIF). A run
//! killed before its commit's rename changed nothing under the final names; its staging is
//! stale, and the next run of the set removes it (staging is never read as output).
//!
//! ## The journaled moves
//!
//! 1. sync every staged folder to disk (the files were synced by their writer,
//!    [`write_atomic`]);
//! 2. write the journal `.KEY.commit` beside the first output (atomically, synced with its
//!    folder): the list of outputs and staging folders. From here on the commit is decided;
//! 3. move every old version the set replaces or removes into `old/` (then sync the
//!    folders), and only after all of them,
//! 4. move every staged output to its final name (then sync the folders);
//! 5. remove the journal, then the staging folders (and the old versions in them).
//!
//! Here the final names hold a part of one set while the journal exists (during steps 3
//! and 4): a reader that finds no journal beside the first output sees one whole set. A run
//! killed after step 2 leaves the journal; the next run of the set finishes the commit first
//! (roll forward: the same steps 3 to 5, which skip what was done). Renames within one
//! folder need no disk space; a power cut cannot undo a synced rename.
//!
//! ## Measured
//!
//! `tests/all/faults.rs` kills (SIGKILL) or interrupts (SIGINT) every writing command at seeded
//! random points while it replaces an earlier set, and asserts that each left the old set
//! or the new one, whole, byte for byte: no mixed and no partial set. Its ignored test
//! `hundred_kills` is the target measurement: `reach run` on the cluttered world, greedy's
//! set (99 frames) replaced by greedy-recover's, killed 100 times at seeded points uniform
//! over 1.2 times the run's length, then 100 times aimed at the commit (within 20 ms after
//! the last output, the GIF, is staged in the new set folder): `KILLS=100
//! REACH_BIN=$PWD/target/release/reach cargo test --test all -- --ignored faults::hundred_kills
//! --nocapture`. With this protocol (release build, load 8 to 11): uniform kills left the
//! old set 82 times and the new 18, aimed kills 87 and 13, and **0 of the 200 a mixed or
//! partial set**. The journaled moves alone (the protocol before, as the fallback is now)
//! left 2 of 100 uniform kills partial, and 8 of 100 kills aimed the same way (main's binary,
//! aimed by a script: every output moved aside, none in yet). The cost, against that protocol, on a fresh `--out` (12
//! paired whole-process runs, alternating order, load 10.3 to 11.0): wall time ratio median
//! 0.88 (0.73 to 1.18), CPU time ratio median 0.94 (0.83 to 1.06); 1,103 system calls
//! against 1,391, 110 fsyncs against 111; GIF, plan and frames byte-identical.
//!
//! # The lock
//!
//! Each output has a lock file beside it (`.NAME.lock`), locked (`flock`, advisory) from
//! [`OutputSet::begin`] until the set is committed or dropped, holding the pid and command
//! line of its holder, and removed (still locked) when the set is done. A second writer of
//! any output of a held set is refused at once with [`OutputError::Busy`], which names the holder: of two runs writing one set at
//! once, one writes its whole set and the other nothing. The lock is released by the kernel
//! when its holder dies, so a killed run never blocks the next. A set holds one open file per
//! output: when the soft limit on open files is too low for that, it is raised up to the hard
//! limit, and a set larger than even that is refused ([`OutputError::TooMany`]) before
//! anything is written (`tests/all/faults.rs`).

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
    /// The set has more outputs than the process may hold lock files open for.
    #[error(
        "{path}: this command writes {count} outputs at once and holds a lock on each until \
         all are in place, but this process may open only {limit} files (`ulimit -n`, the hard \
         limit); nothing was written: raise the limit, or write fewer outputs at once (e.g. \
         `reach gen --count` into several folders)"
    )]
    TooMany {
        /// The first output.
        path: String,
        /// How many outputs the set has.
        count: usize,
        /// The hard limit on open files.
        limit: u64,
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
    /// With a set folder: the link its final name holds (relative to `dir`).
    link: PathBuf,
}

/// The set folder of a set of several outputs (Unix): see the [module](self).
#[derive(Debug)]
struct Linked {
    /// The folder of the first output, absolute: it holds `.KEY.set` and the set folders.
    root: PathBuf,
    /// `.KEY.set`, the one name a commit swaps.
    current: PathBuf,
    /// This run's set folder, `.KEY.set-RANDOM` (removed on drop until committed).
    dir: Option<tempfile::TempDir>,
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
    /// The set folder, for several outputs on Unix (then `stages` is empty).
    linked: Option<Linked>,
    /// The prefix of the set's staging and set folders: `.KEY`.
    key: String,
    /// The lock files and their paths.
    locks: Locks,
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
        self.linked = None;
        self.locks.release();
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

/// FNV-1a of a set's output paths, 8 hex digits: tells apart the staging of two sets whose
/// first outputs share a file name.
fn short_hash(p: &str) -> String {
    let mut h: u32 = 0x811c_9dc5;
    for b in p.bytes() {
        h ^= u32::from(b);
        h = h.wrapping_mul(0x0100_0193);
    }
    format!("{h:08x}")
}

/// The lock files of a set, removed (still locked) when released or dropped, so that a set
/// refused or failed part-way through locking leaves none behind.
#[derive(Debug, Default)]
struct Locks(Vec<(PathBuf, fs::File)>);

impl Locks {
    fn release(&mut self) {
        for (path, _) in self.0.drain(..) {
            let _ = fs::remove_file(path);
        }
    }
}

impl Drop for Locks {
    fn drop(&mut self) {
        self.release();
    }
}

/// Folders made for a set that is not yet begun: removed again (when empty) if it is refused.
#[derive(Debug, Default)]
struct Created(Vec<PathBuf>);

impl Drop for Created {
    fn drop(&mut self) {
        for d in self.0.iter().rev() {
            let _ = fs::remove_dir(d);
        }
    }
}

/// Open files a set needs beside its lock files: the files being written, staging, and
/// what the process has open already.
const SPARE_FILES: u64 = 64;

/// Makes room for a set of `count` outputs, each holding a lock file open: raises the soft
/// limit on open files up to the hard one when it is too low (as Go's runtime does for
/// every program), or refuses the set before anything is written.
fn room_for_locks(count: usize, first: &Path) -> Result<(), OutputError> {
    #[cfg(unix)]
    {
        use rustix::process::{getrlimit, setrlimit, Resource, Rlimit};
        let need = count as u64 + SPARE_FILES;
        let now = getrlimit(Resource::Nofile);
        if now.current.is_none_or(|soft| soft >= need) {
            return Ok(());
        }
        let refused = |limit: u64| OutputError::TooMany {
            path: first.display().to_string(),
            count,
            limit,
        };
        if let Some(hard) = now.maximum.filter(|&h| h < need) {
            return Err(refused(hard));
        }
        let raised = Rlimit {
            current: Some(need),
            maximum: now.maximum,
        };
        setrlimit(Resource::Nofile, raised).map_err(|_| refused(now.current.unwrap_or(0)))?;
    }
    #[cfg(not(unix))]
    let _ = (count, first);
    Ok(())
}

/// Opens and locks `path` for the output `shown`, recording the holder in it. The lock file
/// is removed when the set is done ([`OutputSet`]'s `Drop`), so a lock taken on a file
/// just removed is retried on the new one: the lock held is always the one at `path`.
fn lock(path: &Path, shown: &Path) -> Result<fs::File, OutputError> {
    let mut remade = 0;
    loop {
        let opened = fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path);
        let mut f = match opened {
            // Another run made the folder, found a lock held and was refused, and removed
            // the folder again (empty: this set's lock was not in it yet): make it again.
            Err(e) if e.kind() == io::ErrorKind::NotFound && remade < 8 => {
                remade += 1;
                if let Some(dir) = path.parent() {
                    fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, e))?;
                }
                continue;
            }
            r => r.map_err(|e| OutputError::io(path, e))?,
        };
        #[cfg(unix)]
        {
            use rustix::fs::{flock, FlockOperation};
            use std::os::unix::fs::MetadataExt;
            match flock(&f, FlockOperation::NonBlockingLockExclusive) {
                Ok(()) => {}
                Err(e) if e == rustix::io::Errno::WOULDBLOCK => {
                    // The holder writes its line in one call, ending in a newline; a line
                    // without one is caught half-written (seen once in CI: "pid").
                    let holder = fs::read_to_string(path).unwrap_or_default();
                    let said = holder.ends_with('\n');
                    let holder = holder.trim();
                    return Err(OutputError::Busy {
                        path: shown.display().to_string(),
                        holder: if !said || holder.is_empty() {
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
        let line = format!("pid {}: {}\n", std::process::id(), command.join(" "));
        f.set_len(0)
            .and_then(|()| f.write_all(line.as_bytes()))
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
        // Removes the folders made here if the set is refused before it exists.
        let mut created = Created::default();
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
            created.0.extend(missing.into_iter().rev());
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
                link: PathBuf::new(),
            });
        }
        let Some(first) = entries.first() else {
            return Ok(Self {
                entries,
                journal: PathBuf::new(),
                stages: Vec::new(),
                linked: None,
                key: String::new(),
                locks: Locks::default(),
                created: std::mem::take(&mut created.0),
                committed: false,
            });
        };
        let journal = beside(&first.dir, &first.name, "commit");
        // A set is its list of outputs: a command writing fewer or other outputs than an
        // earlier one is another set, whose links leave the earlier set's alone. The list is
        // relative to the first output's folder, so a copied or moved folder is the same set.
        let canon = |d: &Path| fs::canonicalize(d).map_err(|e| OutputError::io(d, e));
        let root_canon = canon(&first.dir)?;
        let mut rel = Vec::new();
        for e in &entries {
            rel.push(relative(&canon(&e.dir)?, &root_canon).join(&e.name));
        }
        let all: Vec<String> = rel.iter().map(|p| p.display().to_string()).collect();
        let key = format!(
            ".{}.{}",
            first.name.to_string_lossy(),
            short_hash(&all.join("\n"))
        );
        let stage_prefix = format!("{key}.stage-");
        let set_prefix = format!("{key}.set-");
        let root = first.dir.clone();
        // Try-locks never wait, so the order of locking cannot deadlock.
        room_for_locks(entries.len(), &first.given)?;
        let mut locks = Locks::default();
        for e in &entries {
            let path = beside(&e.dir, &e.name, "lock");
            let file = lock(&path, &e.given)?;
            locks.0.push((path, file));
        }
        for e in &entries {
            let j = beside(&e.dir, &e.name, "commit");
            if exists(&j) {
                roll_forward(&j)?;
            }
        }
        let dirs: Vec<PathBuf> = entries
            .iter()
            .map(|e| e.dir.clone())
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        let current = root.join(format!("{key}.set"));
        // Stale staging and set folders of any set one of these outputs belongs to (its lock
        // is held here, so no run of that set is under way); a set folder a set's link
        // names stays.
        for d in &dirs {
            let listing = fs::read_dir(d).map_err(|e| OutputError::io(d, e))?;
            for stale in listing.flatten() {
                let name = stale.file_name();
                let name = name.to_string_lossy();
                let is_stale = entries.iter().filter(|e| e.dir == *d).any(|e| {
                    let Some(rest) = name.strip_prefix(&format!(".{}.", e.name.to_string_lossy()))
                    else {
                        return false;
                    };
                    let (hash, kind) = rest.split_at(rest.len().min(8));
                    if kind.starts_with(".stage-") {
                        return true;
                    }
                    let link = d.join(format!(".{}.{hash}.set", e.name.to_string_lossy()));
                    kind.starts_with(".set-")
                        && fs::read_link(link).ok().as_deref() != Some(Path::new(name.as_ref()))
                });
                if is_stale {
                    let p = stale.path();
                    remove_any(&p).map_err(|e| OutputError::io(&p, e))?;
                }
            }
        }
        let mut stages = Vec::new();
        let mut linked = None;
        if cfg!(unix) && entries.len() > 1 {
            // The links are relative to the folders as the kernel resolves them.
            let dir = tempfile::Builder::new()
                .prefix(&set_prefix)
                .tempdir_in(&root)
                .map_err(|e| OutputError::io(&root, e))?;
            let mut names = String::new();
            for e in &entries {
                let down = relative(&root_canon, &canon(&e.dir)?).join(&e.name);
                names.push_str(utf8(&down, &e.given)?);
                names.push('\n');
            }
            let manifest = dir.path().join(MANIFEST);
            write_atomic(&manifest, names.as_bytes()).map_err(|e| OutputError::io(&manifest, e))?;
            let set_name = Path::new(current.file_name().unwrap_or_default()).to_path_buf();
            for (i, d) in dirs.iter().enumerate() {
                let sub = dir.path().join(format!("d{i}"));
                fs::create_dir(&sub).map_err(|e| OutputError::io(&sub, e))?;
                let up = relative(&canon(d)?, &root_canon)
                    .join(&set_name)
                    .join(format!("d{i}"));
                for e in entries.iter_mut().filter(|e| e.dir == *d) {
                    e.staged = sub.join(&e.name);
                    e.link = up.join(&e.name);
                }
            }
            linked = Some(Linked {
                root,
                current,
                dir: Some(dir),
            });
        } else {
            for d in dirs {
                let stage = tempfile::Builder::new()
                    .prefix(&stage_prefix)
                    .tempdir_in(&d)
                    .map_err(|e| OutputError::io(&d, e))?;
                for sub in ["new", "old"] {
                    let p = stage.path().join(sub);
                    fs::create_dir(&p).map_err(|e| OutputError::io(&p, e))?;
                }
                for e in entries.iter_mut().filter(|e| e.dir == d) {
                    e.staged = stage.path().join("new").join(&e.name);
                }
                stages.push((d, stage));
            }
        }
        {
            let mut staged = STAGED
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            // Folders first, so that an output's own path is replaced before its folder's
            // (a writer's temporary file in the staging maps to the final folder).
            for e in &entries {
                if let (Some(from), Some(to)) = (e.staged.parent(), e.given.parent()) {
                    let to = if to.as_os_str().is_empty() {
                        Path::new(".")
                    } else {
                        to
                    };
                    staged.push((from.display().to_string(), to.display().to_string()));
                }
            }
            for e in &entries {
                let (from, to) = (
                    e.staged.display().to_string(),
                    e.given.display().to_string(),
                );
                staged.push((from, to));
            }
        }
        Ok(Self {
            entries,
            journal,
            stages,
            linked,
            key,
            locks,
            created: std::mem::take(&mut created.0),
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
    ///
    /// How often a kill leaves what: the module's "Measured".
    pub fn commit(mut self) -> Result<(), OutputError> {
        // Once a commit starts, the folders may hold the set or its journal: they stay.
        self.committed = true;
        if self.entries.is_empty() {
            return Ok(());
        }
        // Other sets whose names this one takes over: removed after the commit if it took
        // their last name (their writers would need the locks held here).
        let ours = self.linked.as_ref().and_then(|l| owner(&l.current));
        let owners: BTreeSet<PathBuf> = self
            .entries
            .iter()
            .filter_map(|e| owner_of_output(&e.dir.join(&e.name)))
            .filter(|o| Some(o) != ours.as_ref())
            .collect();
        #[cfg(unix)]
        if self.linked.is_some() {
            self.commit_linked()?;
            owners.iter().for_each(|o| remove_if_orphaned(o));
            return Ok(());
        }
        if !(self.entries.len() == 1 && self.commit_one()?) {
            self.commit_journaled()?;
        }
        owners.iter().for_each(|o| remove_if_orphaned(o));
        Ok(())
    }

    /// The commit of one output by one rename (or exchange); `false` when it needs the
    /// journaled moves (a folder over a folder without `RENAME_EXCHANGE`).
    fn commit_one(&self) -> Result<bool, OutputError> {
        let e = &self.entries[0];
        let fin = e.dir.join(&e.name);
        let present = exists(&e.staged);
        let new = e.staged.parent().unwrap_or(&e.dir);
        if present {
            sync_tree(&e.staged).map_err(|err| OutputError::io(&e.staged, err))?;
            sync_dir(new).map_err(|err| OutputError::io(new, err))?;
        }
        let old = fs::symlink_metadata(&fin).ok();
        let moved = match (present, old) {
            (false, None) => return Ok(true),
            (true, None) => fs::rename(&e.staged, &fin),
            // Out of the way in one rename; removed with the staging.
            (false, Some(_)) => {
                let aside = new.parent().unwrap_or(new).join("old").join(&e.name);
                fs::rename(&fin, aside)
            }
            (true, Some(m)) => {
                // The old version lands in the staging, removed with it.
                if exchange(&e.staged, &fin).map_err(|err| OutputError::io(&fin, err))? {
                    Ok(())
                } else if m.is_dir() || e.staged.is_dir() {
                    return Ok(false);
                } else {
                    fs::rename(&e.staged, &fin)
                }
            }
        };
        moved.map_err(|err| OutputError::io(&fin, err))?;
        sync_dir(&e.dir).map_err(|err| OutputError::io(&e.dir, err))?;
        Ok(true)
    }

    /// The journaled moves of every output (see the module).
    fn commit_journaled(&self) -> Result<(), OutputError> {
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
        let news: Vec<PathBuf> = self
            .stages
            .iter()
            .map(|(_, s)| s.path().join("new"))
            .collect();
        journal_and_move(&self.journal, entries, &news)
    }

    /// The commit of a set folder: one rename of `.KEY.set` (see the module).
    #[cfg(unix)]
    fn commit_linked(&mut self) -> Result<(), OutputError> {
        use std::os::unix::fs::symlink;
        let Some(l) = self.linked.as_mut() else {
            return Ok(());
        };
        let Some(dir) = l.dir.as_ref().map(|d| d.path().to_path_buf()) else {
            return Ok(());
        };
        sync_tree(&dir).map_err(|e| OutputError::io(&dir, e))?;
        let before = fs::read_link(&l.current).ok();
        // Links to fix after the swap, and final names that are not links of this set.
        let (mut after, mut foreign) = (Vec::new(), Vec::new());
        for e in &self.entries {
            let fin = e.dir.join(&e.name);
            let present = exists(&e.staged);
            match fs::read_link(&fin) {
                Ok(t) if t == e.link => {
                    if !present {
                        after.push(e);
                    }
                }
                _ if !exists(&fin) => {
                    // Through the old `.KEY.set`: whether the old set has this output.
                    if present && exists(&e.dir.join(&e.link)) {
                        after.push(e);
                    } else if present {
                        symlink(&e.link, &fin).map_err(|err| OutputError::io(&fin, err))?;
                    }
                }
                _ => foreign.push(e),
            }
        }
        let dirs: BTreeSet<&Path> = self.entries.iter().map(|e| e.dir.as_path()).collect();
        for d in &dirs {
            sync_dir(d).map_err(|e| OutputError::io(d, e))?;
        }
        // The one step a reader sees: the old set, then the new.
        let name = dir.file_name().unwrap_or_default().to_os_string();
        let mut tmp = name.clone();
        tmp.push(".link");
        let tmp = l.root.join(tmp);
        let _ = fs::remove_file(&tmp);
        symlink(&name, &tmp).map_err(|e| OutputError::io(&tmp, e))?;
        fs::rename(&tmp, &l.current).map_err(|e| OutputError::io(&l.current, e))?;
        sync_dir(&l.root).map_err(|e| OutputError::io(&l.root, e))?;
        if let Some(d) = l.dir.take() {
            let _ = d.keep();
        }
        // Links that dangle now (outputs the new set lacks), links the old set did not need.
        for e in after {
            let fin = e.dir.join(&e.name);
            let done = if exists(&e.staged) {
                symlink(&e.link, &fin)
            } else {
                fs::remove_file(&fin)
            };
            done.map_err(|err| OutputError::io(&fin, err))?;
        }
        if !foreign.is_empty() {
            let mut stages: Vec<(&Path, tempfile::TempDir)> = Vec::new();
            let mut entries = Vec::new();
            let prefix = format!("{}.stage-", self.key);
            for e in foreign {
                if !stages.iter().any(|(d, _)| *d == e.dir) {
                    let stage = tempfile::Builder::new()
                        .prefix(&prefix)
                        .tempdir_in(&e.dir)
                        .map_err(|err| OutputError::io(&e.dir, err))?;
                    for sub in ["new", "old"] {
                        let p = stage.path().join(sub);
                        fs::create_dir(&p).map_err(|err| OutputError::io(&p, err))?;
                    }
                    stages.push((&e.dir, stage));
                }
                let (_, stage) = stages.iter().find(|(d, _)| *d == e.dir).expect("made");
                let present = exists(&e.staged);
                if present {
                    let p = stage.path().join("new").join(&e.name);
                    symlink(&e.link, &p).map_err(|err| OutputError::io(&p, err))?;
                }
                entries.push(JournalEntry {
                    dir: utf8(&e.dir, &e.given)?.to_string(),
                    stage: stage
                        .path()
                        .file_name()
                        .unwrap_or_default()
                        .to_string_lossy()
                        .into(),
                    name: e.name.to_string_lossy().into_owned(),
                    present,
                });
            }
            let news: Vec<PathBuf> = stages.iter().map(|(_, s)| s.path().join("new")).collect();
            journal_and_move(&self.journal, entries, &news)?;
        }
        if let Some(b) = before.filter(|b| b.as_os_str() != name) {
            let old = l.root.join(b);
            if old.starts_with(&l.root) {
                let _ = fs::remove_dir_all(&old);
            }
        }
        for d in &dirs {
            sync_dir(d).map_err(|e| OutputError::io(d, e))?;
        }
        Ok(())
    }
}

/// The file name of a set's manifest in its set folder: the set's outputs, one a line,
/// relative to the folder of `.KEY.set`.
const MANIFEST: &str = "names";

/// `path` with its folder made canonical (the path itself may be a link).
fn canonical_parent(path: &Path) -> Option<PathBuf> {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    Some(fs::canonicalize(parent).ok()?.join(path.file_name()?))
}

/// The `.KEY.set` link `link` itself, made canonical: how sets are compared.
fn owner(link: &Path) -> Option<PathBuf> {
    canonical_parent(link)
}

/// The `.KEY.set` link an output `fin` reaches its set through, when it is a set's link.
fn owner_of_output(fin: &Path) -> Option<PathBuf> {
    let target = fs::read_link(fin).ok()?;
    let parts: Vec<_> = target.components().collect();
    let at = parts.iter().position(|c| {
        let n = c.as_os_str().to_string_lossy();
        n.starts_with('.') && n.ends_with(".set")
    })?;
    let link: PathBuf = parts[..=at].iter().collect();
    owner(&fin.parent()?.join(link))
}

/// Removes the set whose `.KEY.set` link is `link`, and its set folder, when none of the
/// outputs its manifest lists reaches it any more. Sets written without a manifest, and
/// anything that cannot be read, are left as they are: this only frees space.
fn remove_if_orphaned(link: &Path) {
    let (Ok(folder), Some(root)) = (fs::read_link(link), link.parent()) else {
        return;
    };
    let folder = root.join(folder);
    let Ok(names) = fs::read_to_string(folder.join(MANIFEST)) else {
        return;
    };
    let owned = Some(link.to_path_buf());
    if names
        .lines()
        .any(|n| owner_of_output(&root.join(n)) == owned)
    {
        return;
    }
    if fs::remove_file(link).is_ok() && folder.starts_with(root) {
        let _ = fs::remove_dir_all(&folder);
        let _ = sync_dir(root);
    }
}

/// Exchanges two paths in one step (`renameat2(RENAME_EXCHANGE)`); `false` where that
/// cannot be done (not Linux, or a file system without it).
fn exchange(a: &Path, b: &Path) -> io::Result<bool> {
    #[cfg(any(target_os = "linux", target_os = "android"))]
    {
        use rustix::fs::{renameat_with, RenameFlags, CWD};
        use rustix::io::Errno;
        match renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE) {
            Ok(()) => Ok(true),
            Err(e) if e == Errno::INVAL || e == Errno::NOSYS || e == Errno::OPNOTSUPP => Ok(false),
            Err(e) => Err(e.into()),
        }
    }
    #[cfg(not(any(target_os = "linux", target_os = "android")))]
    {
        let _ = (a, b);
        Ok(false)
    }
}

/// Steps 1 to 5 of the journaled moves: syncs the staging folders `news`, writes the
/// journal of `entries`, and rolls it forward.
fn journal_and_move(
    journal: &Path,
    entries: Vec<JournalEntry>,
    news: &[PathBuf],
) -> Result<(), OutputError> {
    for new in news {
        sync_dir(new).map_err(|e| OutputError::io(new, e))?;
    }
    let mut text = serde_json::to_string_pretty(&Journal {
        format: JOURNAL_FORMAT.to_string(),
        entries,
    })
    .map_err(|e| OutputError::io(journal, e.into()))?;
    text.push('\n');
    write_atomic(journal, text.as_bytes()).map_err(|e| OutputError::io(journal, e))?;
    if let Some(d) = journal.parent() {
        sync_dir(d).map_err(|e| OutputError::io(d, e))?;
    }
    roll_forward(journal)
}

/// The path from folder `from` to folder `to` (both canonical): `..` up to their common
/// ancestor, then down.
fn relative(from: &Path, to: &Path) -> PathBuf {
    let (f, t): (Vec<_>, Vec<_>) = (from.components().collect(), to.components().collect());
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    let mut p = PathBuf::new();
    for _ in common..f.len() {
        p.push("..");
    }
    for c in &t[common..] {
        p.push(c);
    }
    p
}

/// Staging paths and the final paths they stand for, of every set this process began:
/// what [`final_names`] puts back into error text.
static STAGED: std::sync::Mutex<Vec<(String, String)>> = std::sync::Mutex::new(Vec::new());

/// `text` (an error message) with every staging path of this process's output sets
/// replaced by the final path it stands for: a writer writes its staged path and names it
/// in its errors, and a user should read the path they asked for.
pub fn final_names(text: &str) -> String {
    let staged = STAGED
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let mut text = text.to_string();
    for (from, to) in staged.iter().rev() {
        if text.contains(from.as_str()) {
            text = text.replace(from.as_str(), to);
        }
    }
    text
}

/// Writes one output file, all or nothing, as a set of one (locked, staged, committed in
/// one rename): `write` fills the staged path it is given. Errors name `path`, not the
/// staging path.
pub fn write_one(
    path: impl AsRef<Path>,
    write: impl FnOnce(&Path) -> io::Result<()>,
) -> Result<(), OutputError> {
    let path = path.as_ref();
    let set = OutputSet::begin([path])?;
    write(set.stage(path)).map_err(|e| OutputError::io(path, e))?;
    set.commit()
}

/// [`write_one`] of `bytes` ([`write_atomic`] into the staging).
pub fn write_file(path: impl AsRef<Path>, bytes: &[u8]) -> Result<(), OutputError> {
    write_one(path, |staged| write_atomic(staged, bytes))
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
        // No staging, journal, old version or lock file is left: only the set's one link
        // and the set folder it names.
        assert_eq!(hidden(d.path()).len(), 2, "{:?}", hidden(d.path()));
        let current = hidden(d.path())
            .into_iter()
            .find(|n| n.ends_with(".set"))
            .unwrap();
        let target = fs::read_link(d.path().join(&current)).unwrap();
        assert!(hidden(d.path()).contains(&target.to_string_lossy().into_owned()));
        assert_eq!(hidden(&d.path().join("x")), Vec::<String>::new());
        #[cfg(unix)]
        assert_eq!(
            fs::read_link(&f).unwrap(),
            Path::new("..").join(&current).join("d1/frames")
        );
    }

    fn hidden(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.'))
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_set_over_plain_files_takes_them_over_and_leaves_other_files_alone() {
        let d = tempfile::tempdir().unwrap();
        let (a, b, other) = (d.path().join("a"), d.path().join("b"), d.path().join("c"));
        for (p, t) in [(&a, "old a"), (&b, "old b"), (&other, "mine")] {
            fs::write(p, t).unwrap();
        }
        let set = OutputSet::begin([&a, &b]).unwrap();
        fs::write(set.stage(&a), "new a").unwrap();
        set.commit().unwrap();
        assert_eq!(read(&a), "new a");
        assert!(!b.exists());
        assert_eq!(read(&other), "mine");
        // A one-output set: a file by one rename, a folder by one exchange.
        let set = OutputSet::begin([&other]).unwrap();
        fs::write(set.stage(&other), "new c").unwrap();
        set.commit().unwrap();
        assert_eq!(read(&other), "new c");
        let f = d.path().join("f");
        for round in ["1", "2"] {
            let set = OutputSet::begin([&f]).unwrap();
            fs::create_dir(set.stage(&f)).unwrap();
            fs::write(set.stage(&f).join(round), round).unwrap();
            set.commit().unwrap();
        }
        let names: Vec<_> = fs::read_dir(&f)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["2"]);
        assert_eq!(
            hidden(d.path())
                .iter()
                .filter(|n| !n.starts_with(".a."))
                .count(),
            0,
            "{:?}",
            hidden(d.path())
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_set_whose_last_output_is_taken_over_is_removed_and_one_still_used_stays() {
        let d = tempfile::tempdir().unwrap();
        let (a, b, c) = (d.path().join("a"), d.path().join("b"), d.path().join("c"));
        let write = |outs: &[&PathBuf], text: &str| {
            let set = OutputSet::begin(outs.iter().copied()).unwrap();
            for o in outs {
                fs::write(set.stage(o), text).unwrap();
            }
            set.commit().unwrap();
        };
        let sets = || {
            hidden(d.path())
                .into_iter()
                .filter(|n| n.ends_with(".set"))
                .collect::<Vec<_>>()
        };
        write(&[&a, &b], "1");
        let first = sets();
        assert_eq!(first.len(), 1);
        // Another set (other outputs) takes over `a` only: the first still has `b`.
        write(&[&a, &c], "2");
        assert_eq!(sets().len(), 2);
        assert!(sets().contains(&first[0]));
        assert_eq!(
            (read(&a), read(&b), read(&c)),
            ("2".into(), "1".into(), "2".into())
        );
        // A one-output set takes over `b`, the first set's last output: it is removed, its
        // link and its folder, and the second stays whole.
        write(&[&b], "3");
        assert!(!sets().contains(&first[0]), "{:?}", hidden(d.path()));
        assert_eq!(sets().len(), 1);
        assert_eq!(hidden(d.path()).len(), 2, "{:?}", hidden(d.path()));
        assert_eq!(
            (read(&a), read(&b), read(&c)),
            ("2".into(), "3".into(), "2".into())
        );
    }

    #[test]
    fn a_moved_folder_holds_the_same_set() {
        let d = tempfile::tempdir().unwrap();
        let write = |dir: &Path, t: &str| {
            let (a, f) = (dir.join("a"), dir.join("x/frames"));
            let set = OutputSet::begin([&a, &f]).unwrap();
            fs::write(set.stage(&a), t).unwrap();
            fs::create_dir(set.stage(&f)).unwrap();
            set.commit().unwrap();
        };
        write(&d.path().join("one"), "1");
        fs::rename(d.path().join("one"), d.path().join("two")).unwrap();
        write(&d.path().join("two"), "2");
        assert_eq!(read(&d.path().join("two/a")), "2");
        // Still one link and one set folder: the second commit was the one rename.
        assert_eq!(hidden(&d.path().join("two")).len(), 2);
    }

    #[test]
    fn error_text_names_the_final_path_not_the_staged_one() {
        let d = tempfile::tempdir().unwrap();
        let (a, f) = (d.path().join("a.json"), d.path().join("x/frames"));
        let set = OutputSet::begin([&a, &f]).unwrap();
        let text = format!(
            "{}: cannot write: no space",
            set.stage(&f).join("0001.png").display()
        );
        assert_eq!(
            final_names(&text),
            format!("{}: cannot write: no space", f.join("0001.png").display())
        );
        drop(set);
        // One file through the helper: its error names the file.
        let p = d.path().join("p.json");
        let e = write_one(&p, |_| Err(io::Error::other("no space"))).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("{}: cannot write: no space", p.display())
        );
        assert!(!p.exists());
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
        // A holder caught between its truncation and its one write of a whole line (or with
        // half a line: CI once read "pid") has not said which it is.
        let lock = fs::read_dir(d.path())
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.extension().is_some_and(|x| x == "lock"))
            .unwrap();
        for partial in ["", "pid"] {
            fs::write(&lock, partial).unwrap();
            let text = OutputSet::begin([&a]).unwrap_err().to_string();
            assert!(
                text.contains("(a process that has not said which)"),
                "{partial:?}: {text}"
            );
        }
        drop(held);
        OutputSet::begin([&a]).unwrap();
    }

    #[test]
    fn a_killed_commit_is_rolled_forward_and_stale_staging_removed() {
        let d = tempfile::tempdir().unwrap();
        let dir = std::path::absolute(d.path()).unwrap();
        let (a, b) = (dir.join("a"), dir.join("b"));
        fs::write(&a, "1").unwrap();
        fs::write(&b, "1").unwrap();
        // A journaled commit killed after step 3 moved `a` aside: the journal is there, `a`
        // is not, both new versions are staged.
        let key = format!(".a.{}", short_hash("another set"));
        let stage = dir.join(format!("{key}.stage-killed"));
        for sub in ["new", "old"] {
            fs::create_dir_all(stage.join(sub)).unwrap();
        }
        fs::write(stage.join("new/a"), "2").unwrap();
        fs::write(stage.join("new/b"), "2").unwrap();
        fs::rename(&a, stage.join("old/a")).unwrap();
        let journal = Journal {
            format: JOURNAL_FORMAT.into(),
            entries: ["a", "b"]
                .iter()
                .map(|n| JournalEntry {
                    dir: dir.to_str().unwrap().into(),
                    stage: stage.file_name().unwrap().to_str().unwrap().into(),
                    name: (*n).into(),
                    present: true,
                })
                .collect(),
        };
        fs::write(
            dir.join(".a.commit"),
            serde_json::to_string(&journal).unwrap(),
        )
        .unwrap();
        // A run killed before committing left a stale set folder and staging too.
        let stale = [
            dir.join(format!("{key}.stage-other")),
            dir.join(format!("{key}.set-killed")),
        ];
        for s in &stale {
            fs::create_dir_all(s.join("new")).unwrap();
        }
        let set = OutputSet::begin([&a, &b]).unwrap();
        assert_eq!((read(&a), read(&b)), ("2".into(), "2".into()));
        assert!(!dir.join(".a.commit").exists());
        assert!(!stage.exists() && stale.iter().all(|s| !s.exists()));
        drop(set);
    }
}
