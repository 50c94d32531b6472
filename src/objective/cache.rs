//! The evaluation cache: an append-only JSON-lines file keyed by a hash of every input of a
//! simulation (the resolved machine, the simulated time, the simulator's version).
//!
//! Crash safety: each entry is one line written with a single `write` and flushed; a torn
//! last line (a crash mid-write) fails to parse and is ignored on the next load, so the cache
//! never holds a wrong entry. Failures are cached too: the same inputs fail the same way
//! (except failures of the environment, which the caller does not store; see
//! [`super::external`]). A line that is not a valid entry (a torn line, a damaged byte that
//! is not UTF-8, an edit) is skipped with a warning naming the file and the line, and the
//! rest of the file is still read.
//!
//! Sharing: the design commands lock their output folder (see [`crate::lockfile`]), so one
//! cache file has one writer. Two processes appending to the same cache anyway (e.g. two
//! `catcher evaluate` runs with the same `--out`) are harmless: each entry is one `O_APPEND`
//! write, lines never interleave, and a key stored twice holds the same outcome (the later
//! line wins on load).

use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

/// What one cached evaluation holds: named outputs, or the failure message.
pub type Outcome = Result<std::collections::BTreeMap<String, f64>, String>;

#[derive(Serialize, Deserialize)]
struct Line {
    key: String,
    #[serde(default)]
    outputs: Option<std::collections::BTreeMap<String, f64>>,
    #[serde(default)]
    error: Option<String>,
}

/// A persistent cache.
pub struct Cache {
    path: Option<PathBuf>,
    map: Mutex<HashMap<String, Outcome>>,
    file: Mutex<Option<File>>,
}

impl Cache {
    /// An in-memory cache (nothing written).
    pub fn memory() -> Self {
        Cache { path: None, map: Mutex::new(HashMap::new()), file: Mutex::new(None) }
    }

    /// Open (or create) the cache file at `path`, loading every complete entry.
    pub fn open(path: &Path) -> std::io::Result<Self> {
        if let Some(d) = path.parent() {
            std::fs::create_dir_all(d)?;
        }
        let mut map = HashMap::new();
        if let Ok(f) = File::open(path) {
            let mut bad = Vec::new();
            for (i, line) in BufReader::new(f).split(b'\n').enumerate() {
                let Ok(line) = line else { break };
                if line.iter().all(u8::is_ascii_whitespace) {
                    continue;
                }
                let parsed = std::str::from_utf8(&line)
                    .ok()
                    .and_then(|t| serde_json::from_str::<Line>(t).ok());
                let v = match parsed {
                    Some(Line { key, outputs: Some(o), .. }) => (key, Ok(o)),
                    Some(Line { key, outputs: None, error: Some(e) }) => (key, Err(e)),
                    _ => {
                        bad.push(i + 1);
                        continue;
                    }
                };
                map.insert(v.0, v.1);
            }
            if !bad.is_empty() {
                let shown: Vec<String> = bad.iter().take(10).map(|n| n.to_string()).collect();
                eprintln!(
                    "warning: {}: {} line(s) not a cache entry, skipped (line {}{})",
                    path.display(),
                    bad.len(),
                    shown.join(", "),
                    if bad.len() > 10 { ", ..." } else { "" }
                );
            }
        }
        let mut file = OpenOptions::new().create(true).append(true).open(path)?;
        // A torn last line would glue onto the next entry: start on a fresh line.
        if std::fs::metadata(path)?.len() > 0 {
            let text = std::fs::read(path)?;
            if text.last() != Some(&b'\n') {
                file.write_all(b"\n")?;
            }
        }
        Ok(Cache {
            path: Some(path.to_path_buf()),
            map: Mutex::new(map),
            file: Mutex::new(Some(file)),
        })
    }

    /// The file, if any.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.map.lock().expect("cache lock").len()
    }

    /// Whether empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Look up a key.
    pub fn get(&self, key: &str) -> Option<Outcome> {
        self.map.lock().expect("cache lock").get(key).cloned()
    }

    /// Store an outcome (and append it to the file).
    pub fn put(&self, key: &str, v: &Outcome) -> std::io::Result<()> {
        let line = match v {
            Ok(o) => Line { key: key.to_string(), outputs: Some(o.clone()), error: None },
            Err(e) => Line { key: key.to_string(), outputs: None, error: Some(e.clone()) },
        };
        let mut text = serde_json::to_string(&line).map_err(std::io::Error::other)?;
        text.push('\n');
        if let Some(f) = self.file.lock().expect("cache file lock").as_mut() {
            crate::lockfile::append_line(f, text.as_bytes())?;
        }
        self.map.lock().expect("cache lock").insert(key.to_string(), v.clone());
        Ok(())
    }
}

/// A [`Cache`] with the two counters every user of it reports: drops simulated (not answered
/// from the cache) and drops answered from the cache. The objective and the calibration
/// both evaluate through one of these.
pub struct CountedCache {
    cache: Cache,
    simulations: AtomicUsize,
    hits: AtomicUsize,
}

impl CountedCache {
    /// An in-memory cache (nothing written), both counters at zero.
    pub fn memory() -> Self {
        CountedCache {
            cache: Cache::memory(),
            simulations: AtomicUsize::new(0),
            hits: AtomicUsize::new(0),
        }
    }

    /// Replace the cache by the file at `path` (created or appended; see [`Cache::open`]);
    /// the counters are kept.
    pub fn open_file(&mut self, path: &Path) -> std::io::Result<()> {
        self.cache = Cache::open(path)?;
        Ok(())
    }

    /// The cached outcome of `key`, counted as a hit when there is one.
    pub fn lookup(&self, key: &str) -> Option<Outcome> {
        let v = self.cache.get(key);
        if v.is_some() {
            self.hits.fetch_add(1, Ordering::SeqCst);
        }
        v
    }

    /// Count `n` simulations the caller is about to run (cache misses).
    pub fn count_simulations(&self, n: usize) {
        self.simulations.fetch_add(n, Ordering::SeqCst);
    }

    /// Store an outcome; a cache that cannot be written is a warning, not a failed run (the
    /// outcome is still returned to the caller, only the next run must simulate it again).
    pub fn store(&self, key: &str, v: &Outcome) {
        if let Err(e) = self.cache.put(key, v) {
            eprintln!("warning: cache not written: {e}");
        }
    }

    /// Drops simulated (not answered from the cache).
    pub fn simulations(&self) -> usize {
        self.simulations.load(Ordering::SeqCst)
    }

    /// Drops answered from the cache.
    pub fn hits(&self) -> usize {
        self.hits.load(Ordering::SeqCst)
    }
}

/// The public cache accessors of a type that evaluates through a field `cache:
/// CountedCache` (the design problem, the calibration): `with_cache_file`, `simulations`
/// and `cache_hits`, written once here for both.
macro_rules! counted_cache_accessors {
    () => {
        /// Use a cache file (created or appended, e.g. `DIR/cache.jsonl`) instead of the
        /// in-memory cache.
        pub fn with_cache_file(mut self, path: &std::path::Path) -> std::io::Result<Self> {
            self.cache.open_file(path)?;
            Ok(self)
        }

        /// Simulations (drops, or runs of an external program) actually performed, not
        /// answered from the cache.
        pub fn simulations(&self) -> usize {
            self.cache.simulations()
        }

        /// Evaluations answered from the cache.
        pub fn cache_hits(&self) -> usize {
            self.cache.hits()
        }
    };
}
pub(crate) use counted_cache_accessors;

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh folder `catcher-cache-<name>-<pid>` and the cache file's path in it.
    fn fresh(name: &str) -> (PathBuf, PathBuf) {
        let dir = std::env::temp_dir().join(format!("catcher-cache-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let p = dir.join("cache.jsonl");
        (dir, p)
    }

    /// Append `bytes` to the cache file `p` as they are (what a crash or another program
    /// may leave there).
    fn append_raw(p: &Path, bytes: &[u8]) {
        let mut f = OpenOptions::new().append(true).open(p).unwrap();
        f.write_all(bytes).unwrap();
    }

    #[test]
    fn persists_and_survives_a_torn_line() {
        let (dir, p) = fresh("torn");
        {
            let c = Cache::open(&p).unwrap();
            let mut o = std::collections::BTreeMap::new();
            o.insert("a".to_string(), 1.5);
            c.put("k1", &Ok(o)).unwrap();
            c.put("k2", &Err("diverged".into())).unwrap();
        }
        // A crash mid-write leaves half a line.
        append_raw(&p, b"{\"key\":\"k3\",\"outp");
        let c = Cache::open(&p).unwrap();
        assert_eq!(c.len(), 2);
        assert_eq!(c.get("k1").unwrap().unwrap()["a"], 1.5);
        assert_eq!(c.get("k2").unwrap().unwrap_err(), "diverged");
        assert!(c.get("k3").is_none());
        c.put("k4", &Err("x".into())).unwrap();
        let c = Cache::open(&p).unwrap();
        assert_eq!(c.len(), 3);
        std::fs::remove_dir_all(&dir).ok();
    }

    /// Issue 12, defect 8: one line that is not UTF-8 used to end the load there, so every
    /// later entry was lost and re-simulated on each run.
    #[test]
    fn a_non_utf8_line_is_skipped_not_the_rest() {
        let (dir, p) = fresh("utf8");
        {
            let c = Cache::open(&p).unwrap();
            c.put("k1", &Err("a".into())).unwrap();
        }
        append_raw(&p, b"{\"key\":\"k\xff\"}\n{\"key\":\"k2\",\"error\":\"b\"}\n");
        let c = Cache::open(&p).unwrap();
        assert_eq!(c.len(), 2, "the entry after the bad line is loaded");
        assert_eq!(c.get("k2").unwrap().unwrap_err(), "b");
        // Reopening does not grow the file: nothing is re-appended.
        let before = std::fs::metadata(&p).unwrap().len();
        drop(c);
        let _c = Cache::open(&p).unwrap();
        assert_eq!(std::fs::metadata(&p).unwrap().len(), before);
        std::fs::remove_dir_all(&dir).ok();
    }
}
