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
pub fn merged(text: &str, path: &Path) -> Result<Option<(Value, Vec<BaseFile>)>, StudyError> {
    let Ok(Value::Mapping(mut map)) = serde_yaml::from_str::<Value>(text) else {
        return Ok(None);
    };
    let Some(base) = map.remove("extends") else {
        return Ok(None);
    };
    let Value::String(base) = base else {
        return Err(StudyError::invalid("extends", "must be a file name"));
    };
    let mut chain = vec![path.to_path_buf()];
    let mut bases = Vec::new();
    let mut base_map = load_base(&base, path, &mut chain, &mut bases)?;
    merge(&mut base_map, map);
    Ok(Some((Value::Mapping(base_map), bases)))
}

/// The fully merged mapping of the base file `name`, relative to `from`.
fn load_base(
    name: &str,
    from: &Path,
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
    let text = std::fs::read_to_string(&path).map_err(|e| {
        StudyError::invalid("extends", format!("cannot read {}: {e}", path.display()))
    })?;
    let mut map = match serde_yaml::from_str::<Value>(&text) {
        Ok(Value::Mapping(m)) => m,
        Ok(_) => {
            return Err(StudyError::invalid(
                "extends",
                format!("{} is not a YAML mapping", path.display()),
            ));
        }
        Err(e) => {
            return Err(StudyError::Parse {
                path: format!("extends ({})", path.display()),
                message: e.to_string(),
            });
        }
    };
    chain.push(path.clone());
    bases.push((path.clone(), text));
    match map.remove("extends") {
        None => Ok(map),
        Some(Value::String(next)) => {
            let mut base = load_base(&next, &path, chain, bases)?;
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
        let e = merged("extends: a.yaml\n", &dir.join("c.yaml")).unwrap_err();
        assert!(e.to_string().contains("cycle"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
