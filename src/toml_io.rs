//! Input files: one error type for every problem with a file ([`FileError`]) and one generic
//! TOML reader for machine, objective, study, optimisation, Pareto and calibration files.
//!
//! * [`read_table`] / [`parse_table`]: a file's text as a [`toml::Table`]; a read failure
//!   names the file and the OS error, a syntax error the file and the parser's line and
//!   column.
//! * [`deserialize`]: a table into a `serde` struct (whose `deny_unknown_fields` refuses
//!   unknown keys); a wrong, unknown or missing key is a [`FileError::Field`] naming the file,
//!   the dotted key path and the value as written (`(missing)` for a missing key), e.g.
//!   `studies/x.toml: executor.nodes = 3: unknown field `nodes`, expected one of ...`.
//! * [`read`]: both in one call.
//!
//! Domain error types keep their own non-file variants (a study's output folder) and wrap
//! [`FileError`] for file problems; the machine and objective errors are file errors only
//! ([`crate::machine::MachineError`], [`crate::objective::ObjectiveError`]).

use std::path::{Path, PathBuf};

/// A problem with an input file: it cannot be read, it is not valid TOML, or a key's value is
/// wrong, unknown or missing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FileError {
    /// The file could not be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The OS error.
        message: String,
    },
    /// TOML syntax.
    #[error("{file}: invalid TOML: {message}")]
    Syntax {
        /// The file.
        file: PathBuf,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A key's value is wrong, unknown or missing.
    #[error("{file}: {key} = {value}: {message}")]
    Field {
        /// The file (for merged machine files, the case file; its bases are listed in
        /// `message`).
        file: PathBuf,
        /// Dotted key path (or a CSV file's `line N: column`).
        key: String,
        /// The offending value as written (or `(missing)`).
        value: String,
        /// What is wrong.
        message: String,
    },
    /// Any other problem with the file's content, in a message that names the key and the
    /// value itself (e.g. a settings table's own validation, a CSV record that does not
    /// parse).
    #[error("{file}: {message}")]
    Content {
        /// The file.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
}

impl FileError {
    /// A [`FileError::Field`].
    pub fn field(
        file: &Path,
        key: &str,
        value: impl ToString,
        message: impl Into<String>,
    ) -> FileError {
        FileError::Field {
            file: file.to_path_buf(),
            key: key.to_string(),
            value: value.to_string(),
            message: message.into(),
        }
    }

    /// A [`FileError::Io`] from any error (`std::io::Error`, a CSV reader's).
    pub fn io(file: &Path, e: impl ToString) -> FileError {
        FileError::Io { file: file.to_path_buf(), message: e.to_string() }
    }

    /// A [`FileError::Content`].
    pub fn content(file: &Path, message: impl ToString) -> FileError {
        FileError::Content { file: file.to_path_buf(), message: message.to_string() }
    }

    /// The file the error is about.
    pub fn file(&self) -> &Path {
        match self {
            FileError::Io { file, .. }
            | FileError::Syntax { file, .. }
            | FileError::Field { file, .. }
            | FileError::Content { file, .. } => file,
        }
    }
}

/// The command line and the design layer report errors as text.
impl From<FileError> for String {
    fn from(e: FileError) -> String {
        e.to_string()
    }
}

/// Read a TOML file into a table.
pub fn read_table(path: &Path) -> Result<toml::Table, FileError> {
    let text = std::fs::read_to_string(path).map_err(|e| FileError::io(path, e))?;
    parse_table(&text, path)
}

/// Parse TOML text read from `path` (named in the error) into a table.
pub fn parse_table(text: &str, path: &Path) -> Result<toml::Table, FileError> {
    text.parse::<toml::Table>()
        .map_err(|e| FileError::Syntax { file: path.to_path_buf(), message: e.to_string() })
}

/// Deserialise a table read from `file` into `T`, naming the key path and the value of any
/// error: for an unknown key the key itself (serde names its parent table), for a missing key
/// the key with the value `(missing)`.
pub fn deserialize<T: serde::de::DeserializeOwned>(
    table: &toml::Table,
    file: &Path,
) -> Result<T, FileError> {
    let value = toml::Value::Table(table.clone());
    serde_path_to_error::deserialize::<_, T>(value).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner().to_string();
        let at = |f: &str| {
            if path == "." || path.is_empty() {
                f.to_string()
            } else if path == f || path.ends_with(&format!(".{f}")) {
                path.clone()
            } else {
                format!("{path}.{f}")
            }
        };
        let shown = |k: &str| lookup(table, k).map(|v| v.to_string()).unwrap_or_default();
        let (key, value) = if let Some(f) = quoted_after(&inner, "unknown field `") {
            let k = at(&f);
            let v = shown(&k);
            (k, v)
        } else if let Some(f) = quoted_after(&inner, "missing field `") {
            let k = if path == "." || path.is_empty() { f } else { format!("{path}.{f}") };
            (k, "(missing)".to_string())
        } else {
            let v = shown(&path);
            (path, v)
        };
        FileError::field(file, &key, value, inner)
    })
}

/// Read a TOML file and deserialise it into `T` ([`read_table`], then [`deserialize`]).
pub fn read<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, FileError> {
    deserialize(&read_table(path)?, path)
}

/// The name in serde's message `PREFIX name` ... (`unknown field `x``, `missing field `x``).
fn quoted_after(msg: &str, prefix: &str) -> Option<String> {
    let rest = msg.strip_prefix(prefix)?;
    Some(rest.split('`').next()?.to_string())
}

/// Look up a dotted key path in a TOML table; a part may index an array (`case[0].name`).
pub fn lookup<'a>(t: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut v: Option<&toml::Value> = None;
    for part in key.split('.') {
        let (name, idx) = match part.split_once('[') {
            Some((n, rest)) => (n, Some(rest.trim_end_matches(']').parse::<usize>().ok()?)),
            None => (part, None),
        };
        let table = match v {
            None => t,
            Some(toml::Value::Table(tt)) => tt,
            _ => return None,
        };
        let mut x = table.get(name)?;
        if let Some(i) = idx {
            x = x.as_array()?.get(i)?;
        }
        v = Some(x);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Outer {
        name: String,
        inner: Inner,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        count: usize,
        #[serde(default)]
        factor: f64,
    }

    fn err(text: &str) -> FileError {
        let f = Path::new("dir/s.toml");
        let t = parse_table(text, f).unwrap();
        deserialize::<Outer>(&t, f).unwrap_err()
    }

    #[test]
    fn unknown_missing_and_wrong_keys_name_file_key_and_value() {
        let e = err("name = \"a\"\n[inner]\ncount = 1\ncuont = 2\n");
        let s = e.to_string();
        assert!(s.starts_with("dir/s.toml: inner.cuont = 2: unknown field `cuont`"), "{s}");
        assert_eq!(e.file(), Path::new("dir/s.toml"));
        let s = err("name = \"a\"\n[inner]\nfactor = 1.5\n").to_string();
        assert!(s.starts_with("dir/s.toml: inner.count = (missing): missing field `count`"), "{s}");
        let s = err("name = \"a\"\n[inner]\ncount = -3\n").to_string();
        assert!(s.starts_with("dir/s.toml: inner.count = -3: invalid value"), "{s}");
        let s = err("[inner]\ncount = 3\n").to_string();
        assert!(s.starts_with("dir/s.toml: name = (missing): missing field `name`"), "{s}");
        let t = parse_table("a = [{ b = 1 }, { b = 2 }]\n", Path::new("x.toml")).unwrap();
        assert_eq!(lookup(&t, "a[1].b").and_then(|v| v.as_integer()), Some(2));
        assert!(lookup(&t, "a[2].b").is_none() && lookup(&t, "a.b").is_none());
        let s = err("name = \"a\"\nextra = true\n[inner]\ncount = 3\n").to_string();
        assert!(s.starts_with("dir/s.toml: extra = true: unknown field `extra`"), "{s}");
    }

    #[test]
    fn syntax_errors_name_file_and_line_and_io_errors_the_file() {
        let e = parse_table("a = 1\nb = = 2\n", Path::new("x.toml")).unwrap_err();
        assert!(matches!(e, FileError::Syntax { .. }));
        let s = e.to_string();
        assert!(s.starts_with("x.toml: invalid TOML: ") && s.contains("line 2"), "{s}");
        let e = read_table(Path::new("/nonexistent/catcher/y.toml")).unwrap_err();
        assert!(matches!(e, FileError::Io { .. }));
        assert!(e.to_string().starts_with("/nonexistent/catcher/y.toml: cannot read: "), "{e}");
        let e: String = FileError::content(Path::new("m.csv"), "line 3: bad record").into();
        assert_eq!(e, "m.csv: line 3: bad record");
    }

    #[test]
    fn read_gives_the_struct() {
        let d = std::env::temp_dir().join(format!("catcher-toml-io-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let f = d.join("ok.toml");
        std::fs::write(&f, "name = \"a\"\n[inner]\ncount = 4\n").unwrap();
        let o: Outer = read(&f).unwrap();
        assert_eq!((o.name.as_str(), o.inner.count, o.inner.factor), ("a", 4, 0.0));
        let _ = std::fs::remove_dir_all(&d);
    }
}
