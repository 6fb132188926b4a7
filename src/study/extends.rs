//! `extends: FILE`: a study written as its differences from another study.
//!
//! Why: the same study on another stiffness model, seed or gear should not be a copy of 200
//! lines that drift apart. The extending file's mappings are merged key by key into the base
//! file's (recursively); any other value (a number, a string, a list) replaces the base's; a
//! `null` removes the key (e.g. `cases: {E: null}` drops case E). FILE is relative to the
//! extending file and may itself extend another (at most [`MAX_DEPTH`] files deep).
//!
//! Errors in the merged study name the field, without line and column (they would point into
//! neither file).

use std::path::{Path, PathBuf};

use serde_yaml::{Mapping, Value};

use super::StudyError;

/// A base file read while merging: its path (relative to the working directory, as it was
/// opened) and its text.
pub type BaseFile = (PathBuf, String);

/// Longest chain of `extends` (a cycle ends here too).
pub const MAX_DEPTH: usize = 8;

/// The merged study of `text` (read from `path`) and the base files read for it, in the order
/// of the chain, or `None` when it extends nothing or is not a YAML mapping (then the plain
/// parser reports on it, with line and column).
/// With `within`, every file of the chain must lie in that folder (an archive's study names
/// only files inside the archive).
pub fn merged(
    text: &str,
    path: &Path,
    within: Option<&Path>,
) -> Result<Option<(Value, Vec<BaseFile>)>, StudyError> {
    let mut map = match serde_yaml::from_str::<Value>(text) {
        Ok(Value::Mapping(map)) => map,
        // The plain parser would stop at `extends` as an unknown field before it reached the
        // error, so a file that extends another reports its own syntax error here.
        Err(e) if text.lines().any(|l| l.starts_with("extends:")) => {
            return Err(own_error(text, path, e));
        }
        _ => return Ok(None),
    };
    let Some(base) = map.remove("extends") else {
        return Ok(None);
    };
    let Value::String(base) = base else {
        return Err(StudyError::invalid("extends", "must be a file name"));
    };
    let mut chain = vec![path.to_path_buf()];
    let mut bases = Vec::new();
    let mut base_map = load_base(&base, path, within, &mut chain, &mut bases)?;
    merge(&mut base_map, map);
    Ok(Some((Value::Mapping(base_map), bases)))
}

/// The error of a file of an `extends` chain that is not a YAML mapping, for that file: the plain parser's
/// (it names the field, line and column) on the text with its `extends` line commented out
/// (lines and columns unchanged), unless all it finds is a field that the base gives.
fn own_error(text: &str, path: &Path, e: serde_yaml::Error) -> StudyError {
    let blanked: String = text
        .lines()
        .map(|l| match l.strip_prefix('e') {
            Some(rest) if l.starts_with("extends:") => format!("#{rest}\n"),
            _ => format!("{l}\n"),
        })
        .collect();
    let file = path.display().to_string();
    let at = match e.location() {
        Some(l) => format!(" at line {} column {}", l.line(), l.column()),
        None => String::new(),
    };
    match super::raw_study(serde_yaml::Deserializer::from_str(&blanked)) {
        Err(StudyError::Parse {
            path: field,
            message,
        }) if !message.contains("missing field") => {
            let at = if message.contains(" line ") { "" } else { &at };
            StudyError::Parse {
                path: format!("{file}: {field}"),
                message: format!("{message}{at}"),
            }
        }
        _ => StudyError::Parse {
            path: file,
            message: e.to_string(),
        },
    }
}

/// The fully merged mapping of the base file `name`, relative to `from`.
fn load_base(
    name: &str,
    from: &Path,
    within: Option<&Path>,
    chain: &mut Vec<PathBuf>,
    bases: &mut Vec<BaseFile>,
) -> Result<Mapping, StudyError> {
    if chain.len() > MAX_DEPTH {
        return Err(StudyError::invalid(
            "extends",
            format!(
                "more than {MAX_DEPTH} files deep (a cycle?): {}",
                chain
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(" → ")
            ),
        ));
    }
    let path = from.parent().unwrap_or(Path::new("")).join(name);
    if let Some(root) = within {
        let real = |p: &Path| std::fs::canonicalize(p).ok();
        if !matches!((real(&path), real(root)), (Some(p), Some(r)) if p.starts_with(&r)) {
            return Err(StudyError::invalid(
                format!("extends ({})", from.display()),
                format!(
                    "`{name}` is not a file inside {}: an archived study extends only files \
                     inside its archive",
                    root.display()
                ),
            ));
        }
    }
    let text = super::read_regular(&path, super::MAX_STUDY_BYTES)
        .and_then(|bytes| {
            String::from_utf8(bytes).map_err(|_| {
                std::io::Error::new(std::io::ErrorKind::InvalidData, "not valid UTF-8")
            })
        })
        .map_err(|e| {
            StudyError::invalid("extends", format!("cannot read {}: {e}", path.display()))
        })?;
    super::check_nesting(&text, &path)?;
    let mut map = match serde_yaml::from_str::<Value>(&text) {
        Ok(Value::Mapping(m)) => m,
        Ok(_) => {
            return Err(StudyError::invalid(
                "extends",
                format!("{} is not a YAML mapping", path.display()),
            ));
        }
        Err(e) => return Err(own_error(&text, &path, e)),
    };
    chain.push(path.clone());
    bases.push((path.clone(), text));
    match map.remove("extends") {
        None => Ok(map),
        Some(Value::String(next)) => {
            let mut base = load_base(&next, &path, within, chain, bases)?;
            merge(&mut base, map);
            Ok(base)
        }
        Some(_) => Err(StudyError::invalid(
            format!("extends ({})", path.display()),
            "must be a file name",
        )),
    }
}

/// Merges `over` into `base`: mappings key by key, `null` removes, anything else replaces.
fn merge(base: &mut Mapping, over: Mapping) {
    for (key, value) in over {
        match (base.get_mut(&key), value) {
            (_, Value::Null) => {
                base.remove(&key);
            }
            (Some(Value::Mapping(b)), Value::Mapping(o)) => merge(b, o),
            (_, v) => {
                base.insert(key, v);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn yaml(s: &str) -> Mapping {
        serde_yaml::from_str(s).unwrap()
    }

    #[test]
    fn mappings_merge_scalars_and_lists_replace_null_removes() {
        let mut base = yaml("a: {x: 1, y: [1, 2]}\nb: 2\nc: {d: 3}\n");
        merge(&mut base, yaml("a: {y: [3], z: 4}\nb: 5\nc: {d: null}\n"));
        assert_eq!(base, yaml("a: {x: 1, y: [3], z: 4}\nb: 5\nc: {}\n"));
    }

    #[test]
    fn a_cycle_is_reported_not_followed_forever() {
        let dir = std::env::temp_dir().join(format!("spurlab-extends-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("a.yaml"), "extends: b.yaml\n").unwrap();
        std::fs::write(dir.join("b.yaml"), "extends: a.yaml\n").unwrap();
        let e = merged("extends: a.yaml\n", &dir.join("c.yaml"), None).unwrap_err();
        assert!(e.to_string().contains("cycle"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
