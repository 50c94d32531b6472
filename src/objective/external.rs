//! External programs as objectives: any simulator a user already has.
//!
//! ## Protocol
//! catcher runs the program once per design (and scenario), writes one JSON object to its
//! standard input and reads one JSON object from its standard output:
//!
//! ```json
//! stdin:  {"x": {"damping": 3500.0, "preload": 88.9}, "scenario": {"mu_s": 0.3}}
//! stdout: {"outputs": {"peak_force": 812.5, "air_gap": 0.21}}
//!     or: {"error": "solver diverged at t = 0.31 s"}
//! ```
//!
//! `x` maps each design variable's `key` to its value (in its own unit), `scenario` each
//! scenario key to its value (empty without scenarios). A non-zero exit status, output that
//! is not this JSON, a missing objective/constraint output, or a run longer than
//! `timeout_s` is a failed evaluation with a message (the program is killed on time-out).

use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Reply {
    #[serde(default)]
    outputs: Option<BTreeMap<String, f64>>,
    #[serde(default)]
    error: Option<String>,
}

/// Run `command` (first element the program) in `dir` with `input` on stdin.
pub fn run(
    command: &[String],
    dir: &Path,
    input: &serde_json::Value,
    timeout: Duration,
) -> Result<BTreeMap<String, f64>, String> {
    let (prog, args) = command.split_first().ok_or("external.command is empty")?;
    let prog_path = if prog.contains('/') {
        dir.join(prog).to_string_lossy().into_owned()
    } else {
        prog.clone()
    };
    let mut child = Command::new(&prog_path)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start `{prog}`: {e}"))?;
    let text = serde_json::to_string(input).map_err(|e| e.to_string())?;
    if let Some(mut stdin) = child.stdin.take() {
        // A program that ignores its input may close stdin early: not an error by itself.
        let _ = stdin.write_all(text.as_bytes());
    }
    let mut stdout = child.stdout.take().expect("piped stdout");
    let mut stderr = child.stderr.take().expect("piped stderr");
    let out_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = stdout.read_to_string(&mut s);
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = stderr.read_to_string(&mut s);
        s
    });
    let t0 = Instant::now();
    let status = loop {
        match child.try_wait().map_err(|e| e.to_string())? {
            Some(s) => break s,
            None if t0.elapsed() > timeout => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!(
                    "`{prog}` timed out after {:.1} s and was killed",
                    timeout.as_secs_f64()
                ));
            }
            None => std::thread::sleep(Duration::from_millis(2)),
        }
    };
    let out = out_reader.join().unwrap_or_default();
    let err = err_reader.join().unwrap_or_default();
    if !status.success() {
        let tail: String = err
            .lines()
            .rev()
            .take(5)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect::<Vec<_>>()
            .join(" | ");
        return Err(format!("`{prog}` exited with {status}: {tail}"));
    }
    let reply: Reply = serde_json::from_str(out.trim())
        .map_err(|e| format!("`{prog}` printed no valid reply ({e}); expected {{\"outputs\": {{...}}}} or {{\"error\": \"...\"}}"))?;
    match (reply.outputs, reply.error) {
        (_, Some(e)) => Err(format!("`{prog}` reported: {e}")),
        (Some(o), None) => {
            if let Some((k, v)) = o.iter().find(|(_, v)| !v.is_finite()) {
                return Err(format!("`{prog}` output {k} = {v} is not finite"));
            }
            Ok(o)
        }
        (None, None) => Err(format!("`{prog}` reply has neither outputs nor error")),
    }
}
