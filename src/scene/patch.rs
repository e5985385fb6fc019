//! Named fields set on top of params: `{"rim.enabled": false, "specular.model": Phong}`. Compare
//! presets build their views this way, and the lecture steps reuse it.
//!
//! The patch works on RON text, not on `ron::Value`: a `Value` keeps no enum variant names
//! (`Phong` reads back as `Unit`), so a round trip through it could not set or even keep
//! `specular.model`. The params are written compactly, the dotted path is followed through the
//! text's structs (`rim.enabled`) and lists (`lights.0.position`), the value's text replaces
//! the field's, and the result is parsed and validated as any params file is.

use std::collections::BTreeMap;

use ron::value::RawValue;

use super::error::ParamsError;
use super::params::Params;

/// Dotted field paths and the RON values they are set to.
pub type Patch = BTreeMap<String, Box<RawValue>>;

/// `params` with every field of `patch` set, validated. An unknown path is an error naming it
/// and the fields allowed where it went wrong (the top-level ones for its first part).
pub fn patch(params: &Params, patch: &Patch) -> Result<Params, ParamsError> {
    let mut text = ron::to_string(params).map_err(|e| ParamsError::Parse(e.to_string()))?;
    for (path, value) in patch {
        text = set(&text, path, path, value.get_ron().trim())?;
    }
    let patched: Params = ron::from_str(&text).map_err(|e| ParamsError::Patch {
        path: patch.keys().cloned().collect::<Vec<_>>().join(", "),
        reason: e.to_string(),
    })?;
    patched.validate()?;
    Ok(patched)
}

/// The RON text of the field at dotted `path` of `params` (`"32.0"`, `"Phong"`, `"(1.0,2.0,3.0)"`),
/// found as [`patch`] finds it: an unknown path is the same error, naming the allowed fields.
pub fn field_text(params: &Params, path: &str) -> Result<String, ParamsError> {
    let text = ron::to_string(params).map_err(|e| ParamsError::Parse(e.to_string()))?;
    get(&text, path, path).map(str::to_owned)
}

fn get<'a>(text: &'a str, path: &str, rest: &str) -> Result<&'a str, ParamsError> {
    let (head, tail) = match rest.split_once('.') {
        Some((h, t)) => (h, Some(t)),
        None => (rest, None),
    };
    let (items, index) = find(text, path, head)?;
    let value = match &items {
        Items::Struct(fields) => fields[index].1,
        Items::List(values) => values[index],
    };
    match tail {
        Some(t) => get(value, path, t),
        None => Ok(value),
    }
}

/// The items of `text` and the index of `head` among them, or the error naming the choices.
fn find<'a>(text: &'a str, path: &str, head: &str) -> Result<(Items<'a>, usize), ParamsError> {
    let items = split(text).ok_or_else(|| ParamsError::Patch {
        path: path.to_owned(),
        reason: format!("'{head}' is inside a value that has no fields"),
    })?;
    let index = match &items {
        Items::Struct(fields) => fields.iter().position(|(name, _)| *name == head),
        Items::List(values) => head.parse::<usize>().ok().filter(|i| *i < values.len()),
    };
    let Some(index) = index else {
        let allowed = match &items {
            Items::Struct(fields) => fields.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", "),
            Items::List(values) => format!("an index from 0 to {}", values.len().saturating_sub(1)),
        };
        return Err(ParamsError::UnknownField { path: path.to_owned(), part: head.to_owned(), allowed });
    };
    Ok((items, index))
}

/// `text` (a struct `(a:…,b:…)` or a list `[…]`) with the field at `rest` of `path` replaced.
fn set(text: &str, path: &str, rest: &str, value: &str) -> Result<String, ParamsError> {
    let (head, tail) = match rest.split_once('.') {
        Some((h, t)) => (h, Some(t)),
        None => (rest, None),
    };
    let (items, index) = find(text, path, head)?;
    let old = match &items {
        Items::Struct(fields) => fields[index].1,
        Items::List(values) => values[index],
    };
    let new = match tail {
        Some(t) => set(old, path, t, value)?,
        None => value.to_owned(),
    };
    // `old` is a slice of `text`: splice by its offset.
    let start = old.as_ptr() as usize - text.as_ptr() as usize;
    Ok(format!("{}{new}{}", &text[..start], &text[start + old.len()..]))
}

enum Items<'a> {
    Struct(Vec<(&'a str, &'a str)>),
    List(Vec<&'a str>),
}

/// The fields of a compact struct `(a:1,b:(c:2))` or the items of a list `[1,2]`; `None` for
/// anything else (a number, a string, `Some(…)`).
fn split(text: &str) -> Option<Items<'_>> {
    let (open, close) = (text.chars().next()?, text.chars().last()?);
    let inner = match (open, close) {
        ('(', ')') | ('[', ']') => &text[1..text.len() - 1],
        _ => return None,
    };
    let parts = top_level_parts(inner);
    if open == '[' {
        return Some(Items::List(parts));
    }
    let fields: Option<Vec<_>> = parts
        .into_iter()
        .map(|p| {
            let (name, value) = p.split_once(':')?;
            let ident = !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            ident.then_some((name, value))
        })
        .collect();
    fields.map(Items::Struct)
}

/// `inner` split at the commas outside brackets and strings.
fn top_level_parts(inner: &str) -> Vec<&str> {
    let (mut parts, mut depth, mut start) = (Vec::new(), 0i32, 0);
    let (mut in_string, mut escaped) = (false, false);
    for (i, c) in inner.char_indices() {
        if in_string {
            match c {
                _ if escaped => escaped = false,
                '\\' => escaped = true,
                '"' => in_string = false,
                _ => {}
            }
            continue;
        }
        match c {
            '"' => in_string = true,
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    if start < inner.len() {
        parts.push(&inner[start..]);
    }
    parts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::SpecularModel;

    fn patch_of(entries: &[(&str, &str)]) -> Patch {
        entries.iter().map(|(k, v)| ((*k).to_owned(), RawValue::from_boxed_ron((*v).into()).unwrap())).collect()
    }

    #[test]
    fn sets_nested_fields_enums_and_list_items() {
        let p = Params::default();
        let q = patch(
            &p,
            &patch_of(&[
                ("rim.enabled", "true"),
                ("specular.model", "Phong"),
                ("lights.0.position", "(1.0, 2.0, 3.0)"),
                ("texture.source", "Some(Solid((1, 2, 3)))"),
                ("ambient", "0.25"),
            ]),
        )
        .unwrap();
        assert!(q.rim.enabled);
        assert_eq!(q.specular.model, SpecularModel::Phong);
        assert_eq!(q.lights[0].position, [1.0, 2.0, 3.0]);
        assert_eq!(q.texture.source, Some(crate::scene::TextureSource::Solid([1, 2, 3])));
        assert_eq!(q.ambient, 0.25);
        // Everything else is kept.
        let back = Params { rim: p.rim.clone(), specular: p.specular.clone(), ..q.clone() };
        assert_eq!(back.camera, p.camera);
        assert_eq!(patch(&p, &Patch::new()).unwrap(), p);
    }

    #[test]
    fn unknown_paths_name_the_allowed_fields() {
        let e = patch(&Params::default(), &patch_of(&[("rims.enabled", "true")])).unwrap_err().to_string();
        assert!(e.contains("'rims.enabled'") && e.contains("specular, ambient, diffuse, rim"), "{e}");
        let e = patch(&Params::default(), &patch_of(&[("rim.enable", "true")])).unwrap_err().to_string();
        assert!(e.contains("'rim.enable'") && e.contains("enabled, color, power, strength"), "{e}");
        let e = patch(&Params::default(), &patch_of(&[("lights.3.color", "(1.0,1.0,1.0)")])).unwrap_err().to_string();
        assert!(e.contains("an index from 0 to 0"), "{e}");
        let e = patch(&Params::default(), &patch_of(&[("ambient.x", "1.0")])).unwrap_err().to_string();
        assert!(e.contains("has no fields"), "{e}");
    }

    #[test]
    fn ron_value_would_lose_enum_variant_names() {
        // Why the patch works on text: through `ron::Value`, `Phong` and `BlinnPhong` are both `Unit`.
        let phong: ron::Value = ron::from_str("Phong").unwrap();
        let blinn: ron::Value = ron::from_str("BlinnPhong").unwrap();
        assert_eq!(phong, blinn);
    }

    #[test]
    fn bad_values_are_refused_by_type_and_by_range() {
        let e = patch(&Params::default(), &patch_of(&[("rim.enabled", "3")])).unwrap_err().to_string();
        assert!(e.contains("rim.enabled"), "{e}");
        let e = patch(&Params::default(), &patch_of(&[("cel.bands", "1000")])).unwrap_err().to_string();
        assert!(e.contains("out of range"), "{e}");
    }
}
