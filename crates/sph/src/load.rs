//! Reading a scene file: TOML syntax, unknown keys and wrong types from the parser, ranges
//! and consistency from [`crate::validate`], each error with the key and its line and
//! column; `--set key=value` overrides applied on top.

use crate::spec::SceneFile;
use crate::validate::{Invalid, PathSeg, validate};
use std::path::{Path, PathBuf};

/// A scene that cannot be used, with where in the file the problem is.
///
/// [docs: scene-files.md §5](sph-docs:scene-files.html#5-errors).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// What failed.
        message: String,
    },
    /// The text is not a valid scene: a syntax error, an unknown key, a missing field, a
    /// wrong type, a value out of range.
    #[error("{file}:{line}:{column}: {key}{message}")]
    Invalid {
        /// The file.
        file: String,
        /// 1-based line (0 when the problem is not at one place of the file).
        line: usize,
        /// 1-based column.
        column: usize,
        /// The key's dotted path and a colon, or empty.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A `--set` override that is not `key=value` with a TOML value.
    #[error("--set {text}: {message}")]
    Override {
        /// The override as given.
        text: String,
        /// What is wrong.
        message: String,
    },
}

/// A scene read from a file (or a string), validated, with the directory its relative
/// paths (a CSV of particles, a motion table) are read from.
///
/// [docs: scene-files.md §5](sph-docs:scene-files.html#5-errors).
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The scene.
    pub file: SceneFile,
    /// The scene file's directory.
    pub dir: PathBuf,
    /// The text it was read from (with the overrides applied, as TOML), for the output
    /// folder's copy (what `sph resume` reads).
    pub text: String,
    /// The file's own text and name, where later errors about a key are located.
    pub source: (String, String),
}

impl Scene {
    /// A problem found after loading (building the particles or walls) at the key path of
    /// `invalid`, located in the scene file.
    pub fn error(&self, invalid: Invalid) -> SceneError {
        let key = dotted(&invalid.path);
        let (line, column) = locate(&self.source.0, &invalid.path).unwrap_or((0, 0));
        let key = if key.is_empty() { key } else { format!("`{key}`: ") };
        SceneError::Invalid { file: self.source.1.clone(), line, column, key, message: invalid.message }
    }
}

/// Reads, parses and validates the scene file at `path` with the overrides `sets`
/// (`key.path=value`).
///
/// [docs: scene-files.md §5](sph-docs:scene-files.html#5-errors).
pub fn load_file(path: &Path, sets: &[String]) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::Io { file: path.display().to_string(), message: e.to_string() })?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    load_str(&text, &path.display().to_string(), &dir, sets)
}

/// [`load_file`] on a text; `name` is what the errors call the file.
///
/// [docs: scene-files.md §5](sph-docs:scene-files.html#5-errors).
pub fn load_str(text: &str, name: &str, dir: &Path, sets: &[String]) -> Result<Scene, SceneError> {
    // The file as written first: its syntax, keys and types, with their places.
    let parsed: SceneFile = toml::from_str(text).map_err(|e| toml_error(text, name, &e))?;
    let mut file = parsed;
    let mut set_paths = Vec::new();
    let mut merged = text.to_string();
    if !sets.is_empty() {
        let mut table: toml::Table = toml::from_str(text).map_err(|e| toml_error(text, name, &e))?;
        for s in sets {
            set_paths.push(apply_set(&mut table, s)?);
        }
        merged = toml::to_string(&table)
            .map_err(|e| SceneError::Override { text: sets.join(" "), message: e.to_string() })?;
        file = toml::from_str(&merged)
            .map_err(|e| SceneError::Override { text: sets.join(" "), message: e.message().to_string() })?;
    }
    if let Err(Invalid { path, message }) = validate(&file, dir) {
        let key = dotted(&path);
        // A value from `--set` is named as the override it came from, not a place in the file.
        if let Some(k) = set_paths.iter().position(|p| key.starts_with(p.as_str())) {
            return Err(SceneError::Override { text: sets[k].clone(), message: format!("`{key}`: {message}") });
        }
        let (line, column) = locate(text, &path).unwrap_or((0, 0));
        return Err(SceneError::Invalid { file: name.into(), line, column, key: format!("`{key}`: "), message });
    }
    Ok(Scene { file, dir: dir.to_path_buf(), text: merged, source: (text.to_string(), name.to_string()) })
}

/// A parser error with its line and column.
fn toml_error(text: &str, name: &str, e: &toml::de::Error) -> SceneError {
    let (line, column) = e.span().map(|s| line_column(text, s.start)).unwrap_or((0, 0));
    SceneError::Invalid { file: name.into(), line, column, key: String::new(), message: e.message().trim().to_string() }
}

/// 1-based line and column of byte `at` of `text`.
///
/// [docs: scene-files.md §5](sph-docs:scene-files.html#5-errors).
pub fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// `a.b[2].c`.
fn dotted(path: &[PathSeg]) -> String {
    let mut s = String::new();
    for p in path {
        match p {
            PathSeg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            PathSeg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Where `path` is in `text`: the deepest key or element of it the file has.
fn locate(text: &str, path: &[PathSeg]) -> Option<(usize, usize)> {
    let root = toml::de::DeTable::parse(text).ok()?;
    let mut span = root.span();
    let mut table = Some(root.get_ref());
    let mut value: Option<&toml::Spanned<toml::de::DeValue<'_>>> = None;
    for seg in path {
        let next = match (seg, table, value) {
            (PathSeg::Key(k), Some(t), _) => {
                t.iter().find(|(key, _)| key.get_ref().as_ref() == k.as_str()).map(|(key, v)| {
                    span = key.span();
                    v
                })
            }
            (PathSeg::Key(k), None, Some(v)) => v.get_ref().get(k.as_str()).inspect(|v| span = v.span()),
            (PathSeg::Index(i), _, Some(v)) => v.get_ref().get(*i).inspect(|v| span = v.span()),
            _ => None,
        };
        let Some(v) = next else { break };
        value = Some(v);
        table = None;
    }
    Some(line_column(text, span.start))
}

/// Applies `key.path=value` to `table`; returns the key path.
fn apply_set(table: &mut toml::Table, set: &str) -> Result<String, SceneError> {
    let bad = |m: &str| SceneError::Override { text: set.to_string(), message: m.to_string() };
    let (key, value) = set.split_once('=').ok_or_else(|| bad("expected key=value"))?;
    let key = key.trim();
    // The value as TOML (a number, a string in quotes, an array, a boolean); a bare word is a string.
    let value: toml::Value = match toml::from_str::<toml::Table>(&format!("v = {}", value.trim())) {
        Ok(mut t) => t.remove("v").ok_or_else(|| bad("no value"))?,
        Err(_) => toml::Value::String(value.trim().to_string()),
    };
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(bad("empty key segment"));
    }
    let mut t = table;
    for p in &parts[..parts.len() - 1] {
        let entry = t.entry(p.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry.as_table_mut().ok_or_else(|| bad(&format!("`{p}` is not a table")))?;
    }
    t.insert(parts[parts.len() - 1].to_string(), value);
    Ok(key.to_string())
}
