//! What a sweep's label says: the lecture's name of the field and the frame's value
//! ("Blinn-Phong exponent 32").

/// The lecture's names of the fields its sliders set; any other field is named by its path.
const NAMES: &[(&str, &str)] = &[
    ("specular.phong_exponent", "Phong exponent"),
    ("specular.blinn_exponent", "Blinn-Phong exponent"),
    ("specular.strength", "specular strength"),
    ("ambient", "ambient"),
    ("rim.power", "rim power"),
    ("rim.strength", "rim strength"),
    ("cel.bands", "cel bands"),
    ("output.gamma", "γ"),
    ("texture.gamma", "texture γ"),
    ("attenuation.kc", "attenuation kc"),
    ("attenuation.kl", "attenuation kl"),
    ("attenuation.kq", "attenuation kq"),
    ("camera.distance", "camera distance"),
    ("camera.yaw", "camera yaw"),
    ("camera.pitch", "camera pitch"),
    ("camera.fov_y", "field of view"),
];

/// The human name of a dotted field (`B.` names view B: "B: Phong exponent").
pub fn field_name(field: &str) -> String {
    let (view, path) = match field.split_once('.') {
        Some((head, rest)) if head.len() == 1 && head.chars().all(|c| c.is_ascii_uppercase()) => (Some(head), rest),
        _ => (None, field),
    };
    let name = NAMES.iter().find(|(f, _)| *f == path).map_or(path, |(_, n)| n);
    match view {
        Some(v) => format!("{v}: {name}"),
        None => name.to_owned(),
    }
}

/// A frame's value as the label writes it: integers without decimals, others with at most
/// two (the file embeds the exact value).
pub fn value_text(v: f64) -> String {
    if v.fract() == 0.0 {
        return crate::error::compact(v);
    }
    let text = format!("{v:.2}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "0" || text == "-0" { crate::error::compact(v) } else { text.to_owned() }
}

/// "Blinn-Phong exponent 32".
pub fn label(field: &str, v: f64) -> String {
    format!("{} {}", field_name(field), value_text(v))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_name_the_lecture_sliders() {
        assert_eq!(label("specular.blinn_exponent", 32.0), "Blinn-Phong exponent 32");
        assert_eq!(label("cel.bands", 5.0), "cel bands 5");
        assert_eq!(label("output.gamma", 2.2), "γ 2.2");
        assert_eq!(label("B.specular.phong_exponent", 9.64), "B: Phong exponent 9.64");
        assert_eq!(label("lights.0.specular", 0.126), "lights.0.specular 0.13");
        assert_eq!(value_text(0.0001), "0.0001");
    }
}
