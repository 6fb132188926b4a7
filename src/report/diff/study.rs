//! What differs between the two resolved studies (`study/resolved.yaml` of each archive), key
//! by key: the cause of every number that moved, so the diff leads with it.
//!
//! Both studies are flattened to their leaves, written as dotted keys (`ste.compliance`,
//! `cases[D].optimizer`: a list element by its `name` where it has one, else its index). Two
//! keys whose values were exchanged (`ste.compliance` and `ste.reference_compliance` when the
//! reference model becomes the model) are reported as a swap. The labels (`name`, `title`,
//! `description`) come last: they say what a study is called, not what it computes.

use serde::Serialize;
use serde_json::Value;

/// One key of the resolved study that differs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyChange {
    /// Dotted key, e.g. `ste.compliance`.
    pub key: String,
    /// OLD's value (a string shown bare), none when the key is new.
    pub old: Option<String>,
    /// NEW's value, none when the key was removed.
    pub new: Option<String>,
    /// The key whose value this one exchanged with, if any.
    pub swapped_with: Option<String>,
}

impl StudyChange {
    /// `ste.compliance: finite_element → potential_energy (swapped with …)`.
    pub fn text(&self) -> String {
        let side = |v: &Option<String>| v.clone().unwrap_or_else(|| "(absent)".into());
        let mut s = format!("{}: {} → {}", self.key, side(&self.old), side(&self.new));
        if let Some(other) = &self.swapped_with {
            s += &format!(" (swapped with {other})");
        }
        s
    }
}

/// Top-level keys that name a study rather than define it.
pub(super) const LABELS: [&str; 3] = ["name", "title", "description"];

/// The leaves of `v`, keys sorted, list elements in order.
fn flatten(v: &Value, key: &str, out: &mut Vec<(String, Value)>) {
    let join = |k: &str| {
        if key.is_empty() {
            k.to_string()
        } else {
            format!("{key}.{k}")
        }
    };
    match v {
        Value::Object(m) if !m.is_empty() => {
            for (k, x) in m {
                flatten(x, &join(k), out);
            }
        }
        Value::Array(xs) if !xs.is_empty() => {
            for (i, x) in xs.iter().enumerate() {
                let name = x.get("name").and_then(Value::as_str);
                let label = name.map_or_else(|| i.to_string(), str::to_string);
                flatten(x, &format!("{key}[{label}]"), out);
            }
        }
        _ => out.push((key.to_string(), v.clone())),
    }
}

/// Whether `key` is `root` or lies below it.
fn within(key: &str, root: &str) -> bool {
    key.strip_prefix(root)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '[']))
}

/// The shortest prefix of `key` (cut at a `.` or `[`) under which `other` has no key, when it
/// is shorter than `key` itself: the root of a subtree that only one side has.
fn lone_root<'k>(key: &'k str, other: &[(String, Value)]) -> Option<&'k str> {
    key.match_indices(['.', '['])
        .map(|(i, _)| &key[..i])
        .find(|root| !other.iter().any(|(k, _)| within(k, root)))
}

fn show(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The keys that differ between two resolved studies: physics first, labels last.
pub fn study_changes(old: &Value, new: &Value) -> Vec<StudyChange> {
    let (mut a, mut b) = (Vec::new(), Vec::new());
    flatten(old, "", &mut a);
    flatten(new, "", &mut b);
    let get = |side: &[(String, Value)], k: &str| {
        side.iter()
            .find(|(key, _)| key == k)
            .map(|(_, v)| v.clone())
    };
    let mut keys: Vec<&String> = a.iter().map(|(k, _)| k).collect();
    keys.extend(b.iter().map(|(k, _)| k).filter(|k| get(&a, k).is_none()));
    let differing: Vec<(String, Option<Value>, Option<Value>)> = keys
        .into_iter()
        .map(|k| (k.clone(), get(&a, k), get(&b, k)))
        .filter(|(_, x, y)| x != y)
        .collect();
    let swapped_with = |k: &str, x: &Option<Value>, y: &Option<Value>| {
        differing
            .iter()
            .find(|(other, ox, oy)| other != k && x.is_some() && ox == y && oy == x)
            .map(|(other, _, _)| other.clone())
    };
    let mut out: Vec<StudyChange> = Vec::new();
    for (k, x, y) in &differing {
        // A whole subtree on one side only (a case added or removed) is one change, so that
        // a new case's many keys do not push the change that moved the numbers out of sight.
        let root = match (x, y) {
            (Some(_), None) => lone_root(k, &b),
            (None, Some(_)) => lone_root(k, &a),
            _ => None,
        };
        match root {
            Some(root) => {
                if out.iter().any(|c| c.key == root) {
                    continue;
                }
                let n = differing
                    .iter()
                    .filter(|(other, _, _)| within(other, root))
                    .count();
                let whole = Some(format!("({n} key{})", if n == 1 { "" } else { "s" }));
                let (old, new) = if x.is_some() {
                    (whole, None)
                } else {
                    (None, whole)
                };
                out.push(StudyChange {
                    key: root.to_string(),
                    old,
                    new,
                    swapped_with: None,
                });
            }
            None => out.push(StudyChange {
                key: k.clone(),
                old: x.as_ref().map(show),
                new: y.as_ref().map(show),
                swapped_with: swapped_with(k, x, y),
            }),
        }
    }
    // Stable: within physics and within labels, key order.
    out.sort_by_key(|c| LABELS.contains(&c.key.as_str()));
    out
}

/// The changes in one sentence: `ste.compliance: finite_element → potential_energy (swapped
/// with ste.reference_compliance); …`, or that the studies agree.
pub fn study_sentence(changes: &[StudyChange]) -> String {
    if changes.is_empty() {
        return "the resolved studies are the same".into();
    }
    let n = changes.len();
    format!(
        "the resolved studies differ in {n} key{}: {}",
        if n == 1 { "" } else { "s" },
        changes
            .iter()
            .map(StudyChange::text)
            .collect::<Vec<_>>()
            .join("; ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn keys_differ_one_by_one_swaps_are_named_and_labels_come_last() {
        let old = json!({
            "name": "paper", "seed": 1,
            "ste": {"compliance": "finite_element", "reference_compliance": "potential_energy"},
            "cases": [{"name": "A", "load": 1.0}, {"name": "B", "load": 2.0}]
        });
        let new = json!({
            "name": "paper-pem", "seed": 1,
            "ste": {"compliance": "potential_energy", "reference_compliance": "finite_element"},
            "cases": [
                {"name": "A", "load": 1.5},
                {"name": "B", "load": 2.0},
                {"name": "C", "load": 3.0, "optimize": {"objective": "ste_h7", "bounds": [1, 2]}}
            ]
        });
        let texts: Vec<String> = study_changes(&old, &new)
            .iter()
            .map(StudyChange::text)
            .collect();
        assert_eq!(
            texts,
            [
                "cases[A].load: 1.0 → 1.5",
                "ste.compliance: finite_element → potential_energy \
                 (swapped with ste.reference_compliance)",
                "ste.reference_compliance: potential_energy → finite_element \
                 (swapped with ste.compliance)",
                "cases[C]: (absent) → (5 keys)",
                "name: paper → paper-pem",
            ]
        );
        assert!(study_changes(&old, &old).is_empty());
        // Removed, it is one change too.
        let back: Vec<String> = study_changes(&new, &old)
            .iter()
            .map(StudyChange::text)
            .collect();
        assert!(
            back.contains(&"cases[C]: (5 keys) → (absent)".to_string()),
            "{back:?}"
        );
        assert_eq!(study_sentence(&[]), "the resolved studies are the same");
    }
}
