//! A validated set of parameter values: defaults, overlaid by YAML files and `--set`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_norway::Value as Yaml;

use super::registry::{self, DefaultValue, Kind, ParamSpec};
use crate::error::{Error, Result};

/// The value of one parameter, already checked against its [`Kind`].
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Int(i64),
    Float(f64),
    Word(String),
    FloatList(Vec<f64>),
    WordList(Vec<String>),
    Bool(bool),
}

impl Value {
    fn from_default(spec: &ParamSpec) -> Value {
        match &spec.default {
            DefaultValue::EmptyList if matches!(spec.kind, Kind::ChoiceList(_)) => {
                Value::WordList(Vec::new())
            }
            DefaultValue::Int(i) => Value::Int(*i),
            DefaultValue::Float(f) => Value::Float(*f),
            DefaultValue::Word(w) => Value::Word((*w).to_string()),
            DefaultValue::EmptyList => Value::FloatList(Vec::new()),
            DefaultValue::Bool(b) => Value::Bool(*b),
        }
    }

    /// The value as a JSON value (for `inputs` in reports).
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Value::Int(i) => (*i).into(),
            Value::Float(f) => (*f).into(),
            Value::Word(w) => w.clone().into(),
            Value::FloatList(v) => v.clone().into(),
            Value::WordList(v) => v.clone().into(),
            Value::Bool(b) => (*b).into(),
        }
    }

    /// The value in YAML flow syntax, as written in parameter files.
    pub fn to_yaml_flow(&self) -> String {
        match self {
            Value::Int(i) => i.to_string(),
            Value::Float(f) => format_float(*f),
            Value::Word(w) if w.is_empty() => "\"\"".to_string(),
            Value::Word(w) => yaml_word(w),
            Value::FloatList(v) => format!(
                "[{}]",
                v.iter()
                    .map(|f| format_float(*f))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Value::WordList(v) => format!("[{}]", v.join(", ")),
            Value::Bool(b) => b.to_string(),
        }
    }
}

/// A word as a YAML scalar that reads back as the same string: plain when
/// that is unambiguous, quoted otherwise (e.g. paths like `123`, `a: b`, `x #y`).
fn yaml_word(w: &str) -> String {
    match serde_norway::from_str::<Yaml>(w) {
        Ok(Yaml::String(s)) if s == w => w.to_string(),
        _ => serde_norway::to_string(w)
            .map(|s| s.trim_end().to_string())
            .unwrap_or_else(|_| format!("{w:?}")),
    }
}

/// A float printed so that YAML reads it back as a float (always with a `.` or exponent).
fn format_float(f: f64) -> String {
    let s = format!("{f:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// A YAML value as the user wrote it, on one line (flow style for lists and maps).
fn yaml_text(v: &Yaml) -> String {
    match v {
        Yaml::String(s) => format!("{s:?}"),
        Yaml::Sequence(items) => format!(
            "[{}]",
            items.iter().map(yaml_text).collect::<Vec<_>>().join(", ")
        ),
        Yaml::Mapping(map) => format!(
            "{{{}}}",
            map.iter()
                .map(|(k, v)| format!("{}: {}", yaml_text(k), yaml_text(v)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Yaml::Tagged(t) => format!("{} {}", t.tag, yaml_text(&t.value)),
        other => serde_norway::to_string(other)
            .map(|s| s.trim().replace('\n', " "))
            .unwrap_or_else(|_| format!("{other:?}")),
    }
}

fn check_float(spec: &ParamSpec, f: f64, shown: &str) -> Result<f64> {
    if let Kind::Float { min, max, min_open } = spec.kind {
        let low_ok = if min_open { f > min } else { f >= min };
        if f.is_finite() && low_ok && f <= max {
            return Ok(f);
        }
    }
    Err(Error::invalid(
        spec.name,
        shown,
        registry::accepted(&spec.kind),
    ))
}

fn yaml_number(v: &Yaml) -> Option<f64> {
    match v {
        Yaml::Number(n) => n.as_f64(),
        _ => None,
    }
}

fn words_of(spec: &ParamSpec, v: &Yaml, choices: &[&str]) -> Result<Vec<String>> {
    let bad = || Error::invalid(spec.name, yaml_text(v), registry::accepted(&spec.kind));
    let Yaml::Sequence(items) = v else {
        return Err(bad());
    };
    items
        .iter()
        .map(|item| match item {
            Yaml::String(s) if choices.contains(&s.as_str()) => Ok(s.clone()),
            _ => Err(bad()),
        })
        .collect()
}

/// Convert a YAML value to a checked [`Value`] for `spec`.
/// `base_dir` resolves relative paths (the directory of the YAML file that set them).
fn convert(spec: &ParamSpec, v: &Yaml, base_dir: Option<&Path>) -> Result<Value> {
    let shown = yaml_text(v);
    let bad = || Error::invalid(spec.name, &shown, registry::accepted(&spec.kind));
    match spec.kind {
        Kind::Int { min, max } => match v {
            Yaml::Number(n) => match n.as_i64() {
                Some(i) if (min..=max).contains(&i) => Ok(Value::Int(i)),
                _ => Err(bad()),
            },
            _ => Err(bad()),
        },
        Kind::Float { .. } => {
            let f = yaml_number(v).ok_or_else(bad)?;
            check_float(spec, f, &shown).map(Value::Float)
        }
        Kind::Choice(words) => match v {
            Yaml::String(s) if words.contains(&s.as_str()) => Ok(Value::Word(s.clone())),
            _ => Err(bad()),
        },
        Kind::FloatList => {
            let Yaml::Sequence(items) = v else {
                return Err(bad());
            };
            let list = items
                .iter()
                .map(|item| yaml_number(item).filter(|f| f.is_finite()))
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(bad)?;
            Ok(Value::FloatList(list))
        }
        Kind::ChoiceList(words) => words_of(spec, v, words).map(Value::WordList),
        Kind::Path => match v {
            Yaml::String(s) if s.is_empty() => Ok(Value::Word(String::new())),
            Yaml::String(s) => {
                let path = PathBuf::from(s);
                let resolved = match base_dir {
                    Some(dir) if path.is_relative() => dir.join(path),
                    _ => path,
                };
                Ok(Value::Word(resolved.to_string_lossy().into_owned()))
            }
            _ => Err(bad()),
        },
        Kind::Bool => match v {
            Yaml::Bool(b) => Ok(Value::Bool(*b)),
            _ => Err(bad()),
        },
        Kind::Text => match v {
            Yaml::String(s) if s.chars().count() <= 256 && !s.chars().any(char::is_control) => {
                Ok(Value::Word(s.clone()))
            }
            _ => Err(bad()),
        },
    }
}

/// Edit distances up to this one give a "did you mean" hint.
const HINT_DISTANCE: usize = 4;

/// The Levenshtein distance of `a` and `b` (`b_len` its length in chars) when it is at most
/// `limit`, for "did you mean" hints; `None` beyond. The work is bounded by the names
/// registered, not by `a`: the distance is at least the difference of the lengths, so a
/// name far longer or shorter is never compared, and the rows stop once every entry
/// exceeds `limit`.
fn edit_distance_within(a: &[char], b: &str, b_len: usize, limit: usize) -> Option<usize> {
    if a.len().abs_diff(b_len) > limit {
        return None;
    }
    let mut prev: Vec<usize> = (0..=b_len).collect();
    let mut cur = vec![0; b_len + 1];
    for (i, ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.chars().enumerate() {
            let cost = usize::from(*ca != cb);
            cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        // Entries never decrease from one row to the next's minimum: past the limit, stop.
        if cur.iter().all(|&d| d > limit) {
            return None;
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    Some(prev[b_len]).filter(|&d| d <= limit)
}

/// An unknown-parameter error naming the key, the value (if any) and the nearest name.
fn unknown(name: &str, value: Option<&Yaml>) -> Error {
    // Names longer than every registered one by more than the hint distance are not
    // compared (nor turned into chars beyond that).
    let longest = registry::all()
        .map(|s| s.name.chars().count())
        .max()
        .unwrap_or(0);
    let a: Vec<char> = name.chars().take(longest + HINT_DISTANCE + 1).collect();
    let best = registry::all()
        .filter_map(|s| {
            let d = edit_distance_within(&a, s.name, s.name.chars().count(), HINT_DISTANCE)?;
            Some((d, s.name))
        })
        .min();
    let hint = match best {
        Some((_, n)) => format!(" (did you mean `{n}`?)"),
        None => " (see docs/parameters.md)".to_string(),
    };
    Error::UnknownParameter {
        name: name.to_string(),
        value: value.map_or(String::new(), |v| format!(" = {}", yaml_text(v))),
        hint,
    }
}

/// Every parameter with a value: the defaults of the `nasa-glenn` preset,
/// overlaid by whatever was set. Only registered names can be held.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSet {
    values: BTreeMap<&'static str, Value>,
}

impl std::default::Default for ParamSet {
    fn default() -> Self {
        Self::nasa_glenn()
    }
}

impl ParamSet {
    /// The built-in `nasa-glenn` preset (docs/model.md §10).
    pub fn nasa_glenn() -> Self {
        let values = registry::all()
            .map(|s| (s.name, Value::from_default(s)))
            .collect();
        ParamSet { values }
    }

    /// A built-in preset by name.
    pub fn preset(name: &str) -> Result<Self> {
        match name {
            "nasa-glenn" => Ok(Self::nasa_glenn()),
            other => Err(Error::invalid("--preset", other, "one of nasa-glenn")),
        }
    }

    /// Set one parameter from a YAML value.
    pub fn set_yaml(&mut self, name: &str, v: &Yaml, base_dir: Option<&Path>) -> Result<()> {
        let spec = registry::find(name).ok_or_else(|| unknown(name, Some(v)))?;
        let value = convert(spec, v, base_dir)?;
        self.values.insert(spec.name, value);
        Ok(())
    }

    /// Apply one `dotted.name=value` override (value in YAML flow syntax).
    pub fn apply_set(&mut self, assignment: &str) -> Result<()> {
        let (name, text) = assignment.split_once('=').ok_or_else(|| {
            Error::invalid(
                "--set",
                assignment,
                "dotted.name=value, e.g. operating.speed_rpm=3000",
            )
        })?;
        let name = name.trim();
        let yaml: Yaml = if text.trim().is_empty() {
            Yaml::String(String::new())
        } else {
            super::yaml::parse(text).map_err(|e| {
                Error::invalid(
                    name,
                    crate::files::snippet(text),
                    format!("a YAML flow value ({e})"),
                )
            })?
        };
        // A rejected number is shown as typed (an integer beyond 64 bits is held as the
        // nearest float).
        self.set_yaml(name, &yaml, None)
            .map_err(|e| match (e, &yaml) {
                (Error::InvalidParameter { name, accepted, .. }, Yaml::Number(_)) => {
                    Error::invalid(name, text.trim(), accepted)
                }
                (e, _) => e,
            })
    }

    /// Apply a ROS 2 parameter file: `<node or /**>: ros__parameters: {nested maps}`.
    pub fn apply_yaml_text(
        &mut self,
        text: &str,
        source: &str,
        base_dir: Option<&Path>,
    ) -> Result<()> {
        let doc = super::yaml::parse(text)
            .map_err(|e| Error::file("--config", source, format!("not valid YAML: {e}")))?;
        let structure = || {
            Error::file(
                "--config",
                source,
                "expected a ROS 2 parameter file: `/**:` then `ros__parameters:` then nested maps",
            )
        };
        let Yaml::Mapping(nodes) = doc else {
            return Err(structure());
        };
        for (_node, body) in nodes {
            let Yaml::Mapping(body) = body else {
                return Err(structure());
            };
            for (key, params) in body {
                if key.as_str() != Some("ros__parameters") {
                    return Err(structure());
                }
                self.apply_nested("", &params, base_dir)?;
            }
        }
        Ok(())
    }

    fn apply_nested(&mut self, prefix: &str, v: &Yaml, base_dir: Option<&Path>) -> Result<()> {
        match v {
            Yaml::Mapping(map) => {
                // An empty group must still be a group some parameter lives in,
                // so that a misspelt group name is never silently ignored.
                let group = format!("{prefix}.");
                if map.is_empty()
                    && !prefix.is_empty()
                    && !registry::all().any(|s| s.name.starts_with(&group))
                {
                    return Err(unknown(prefix, None));
                }
                for (k, child) in map {
                    let key = match k {
                        Yaml::String(s) => s.clone(),
                        other => yaml_text(other),
                    };
                    let name = if prefix.is_empty() {
                        key
                    } else {
                        format!("{prefix}.{key}")
                    };
                    if registry::find(&name).is_some() {
                        self.set_yaml(&name, child, base_dir)?;
                    } else if matches!(child, Yaml::Mapping(_)) {
                        self.apply_nested(&name, child, base_dir)?;
                    } else {
                        return Err(unknown(&name, Some(child)));
                    }
                }
                Ok(())
            }
            _ if prefix.is_empty() => Err(Error::invalid("ros__parameters", yaml_text(v), "a map")),
            _ => Err(unknown(prefix, Some(v))),
        }
    }

    /// Apply a parameter file from disk; relative paths inside resolve against its folder.
    pub fn apply_file(&mut self, path: &Path) -> Result<()> {
        let shown = path.display().to_string();
        let text = crate::files::read_text(path, crate::files::MAX_TEXT_BYTES)
            .map_err(|e| Error::file("--config", &shown, e))?;
        self.apply_yaml_text(&text, &shown, path.parent())
    }

    /// The value of a registered parameter.
    ///
    /// # Panics
    /// Only on a name that is not in the registry (a programming error).
    pub fn get(&self, name: &str) -> &Value {
        self.values
            .get(name)
            .unwrap_or_else(|| panic!("parameter `{name}` is not registered"))
    }

    /// A real-valued parameter.
    pub fn f64(&self, name: &str) -> f64 {
        match self.get(name) {
            Value::Float(f) => *f,
            Value::Int(i) => *i as f64,
            other => panic!("parameter `{name}` is not numeric: {other:?}"),
        }
    }

    /// An integer parameter.
    pub fn int(&self, name: &str) -> i64 {
        match self.get(name) {
            Value::Int(i) => *i,
            other => panic!("parameter `{name}` is not an integer: {other:?}"),
        }
    }

    /// A word, choice or path parameter.
    pub fn word(&self, name: &str) -> &str {
        match self.get(name) {
            Value::Word(w) => w,
            other => panic!("parameter `{name}` is not a word: {other:?}"),
        }
    }

    /// A list-of-numbers parameter.
    pub fn floats(&self, name: &str) -> &[f64] {
        match self.get(name) {
            Value::FloatList(v) => v,
            other => panic!("parameter `{name}` is not a list of numbers: {other:?}"),
        }
    }

    /// A list-of-words parameter (an empty default list reads as no words).
    pub fn words(&self, name: &str) -> Vec<String> {
        match self.get(name) {
            Value::WordList(v) => v.clone(),
            other => panic!("parameter `{name}` is not a list of words: {other:?}"),
        }
    }

    /// A boolean parameter.
    pub fn flag(&self, name: &str) -> bool {
        match self.get(name) {
            Value::Bool(b) => *b,
            other => panic!("parameter `{name}` is not a boolean: {other:?}"),
        }
    }

    /// Every parameter and its value, in registry order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, &Value)> {
        registry::all().map(|s| (s.name, &self.values[s.name]))
    }

    /// Every parameter as a flat JSON object keyed by dotted name.
    pub fn to_json(&self) -> serde_json::Value {
        let map = self
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_json()))
            .collect::<serde_json::Map<_, _>>();
        serde_json::Value::Object(map)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The full Levenshtein distance (the hint's definition, unbounded).
    fn full_distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut prev: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut cur = vec![i + 1; b.len() + 1];
            for (j, cb) in b.iter().enumerate() {
                let cost = usize::from(ca != *cb);
                cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
            }
            prev = cur;
        }
        prev[b.len()]
    }

    fn hint(name: &str) -> String {
        match unknown(name, None) {
            Error::UnknownParameter { hint, .. } => hint,
            other => panic!("not an unknown-parameter error: {other:?}"),
        }
    }

    #[test]
    fn the_hint_is_that_of_the_nearest_name_by_full_distance() {
        let long = "x".repeat(4000);
        let mut names = vec![
            "operating.sped_rpm",
            "operating.speed_rpmx",
            "gear.pinion.teth",
            "gaer.module_mm",
            "node.max_speed",
            "zz",
            "",
            "é.ü",
            "operating",
            "analysis.harmonic",
            long.as_str(),
        ];
        let cut: Vec<String> = registry::all()
            .flat_map(|s| {
                let n = s.name;
                [format!("{n}__"), format!("{n}_____"), n[1..].to_string()]
            })
            .collect();
        names.extend(cut.iter().map(String::as_str));
        for name in names {
            let best = registry::all()
                .map(|s| (full_distance(name, s.name), s.name))
                .min();
            let expected = match best {
                Some((d, n)) if d <= HINT_DISTANCE => format!(" (did you mean `{n}`?)"),
                _ => " (see docs/parameters.md)".to_string(),
            };
            assert_eq!(hint(name), expected, "{name:?}");
        }
        assert_eq!(
            hint("operating.sped_rpm"),
            " (did you mean `operating.speed_rpm`?)"
        );
    }
}
