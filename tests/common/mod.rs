//! Helpers the integration tests share (`mod common;` in each test file; each uses part of
//! it): a fresh temporary folder per test, a path in the repository, writing a file, a
//! short-drop objective file.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// A fresh, empty folder `catcher-<suite>-<name>-<pid>` in the system's temporary folder
/// (whatever an earlier run left there is removed first).
pub fn tmp(suite: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("catcher-{suite}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `p` (relative to the repository's root) as a path.
pub fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// Write `text` to `dir/name`; its path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The start of an objective file of short drops (10 ms) of the reference machine: `name`,
/// the machine, `t_end`, and the support damping (500 .. 1e5 N s/m, log scale) as the first
/// design variable; the caller appends its other tables.
pub fn damping_objective(name: &str) -> String {
    let machine = repo("studies/reference-machine.toml").display().to_string();
    format!(
        "name = \"{name}\"\nmachine = {machine:?}\nt_end = 0.01\n[[variables]]\n\
         key = \"support.radial_damping_n_s_per_m\"\nlower = 500.0\nupper = 100000.0\n\
         scale = \"log\"\n"
    )
}

/// Write the objective file `dir/file`: [`damping_objective`]`(name)` followed by `tables`
/// (the caller's other variables, scenarios, objectives and constraints); its path.
pub fn write_damping_objective(dir: &Path, file: &str, name: &str, tables: &str) -> PathBuf {
    write(dir, file, &format!("{}{tables}", damping_objective(name)))
}
