//! Highlight names are dotted params fields ("specular.phong_exponent", "lights.0.color"):
//! checked against the step's own params, so a list index must exist in that scene.

use ron::Value;

use crate::scene::Params;

/// `Ok` if `path` names a field (or list item) of `params`; else why not, with the choices.
pub(super) fn check(params: &Params, path: &str) -> Result<(), String> {
    let text = ron::to_string(params).map_err(|e| e.to_string())?;
    let mut value: Value = ron::from_str(&text).map_err(|e| e.to_string())?;
    for part in path.split('.') {
        value = match value {
            Value::Map(map) => {
                let names: Vec<String> =
                    map.keys().filter_map(|k| if let Value::String(s) = k { Some(s.clone()) } else { None }).collect();
                let found = map.into_iter().find(|(k, _)| matches!(k, Value::String(s) if s == part));
                match found {
                    Some((_, v)) => v,
                    None => return Err(format!("no field '{part}'; allowed: {}", names.join(", "))),
                }
            }
            Value::Seq(items) => {
                let count = items.len();
                match part.parse::<usize>().ok().and_then(|i| items.into_iter().nth(i)) {
                    Some(v) => v,
                    None => {
                        return Err(format!("'{part}' is not an index from 0 to {}", count.saturating_sub(1)));
                    }
                }
            }
            _ => return Err(format!("'{part}' is inside a value that has no fields")),
        };
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_lists_and_leaves() {
        let p = Params::default();
        for ok in ["specular.phong_exponent", "specular", "lights.0.color", "camera.fov_y", "ambient"] {
            assert_eq!(check(&p, ok), Ok(()), "{ok}");
        }
        let e = check(&p, "specular.phong").unwrap_err();
        assert!(e.contains("no field 'phong'") && e.contains("phong_exponent"), "{e}");
        assert!(check(&p, "lights.1.color").unwrap_err().contains("from 0 to 0"));
        assert!(check(&p, "ambient.x").unwrap_err().contains("no fields"));
        assert!(check(&p, "").is_err());
        assert!(check(&p, "rims").unwrap_err().contains("specular"));
    }
}
