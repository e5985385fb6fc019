//! Numbers in `exercise check --json`: NaN and infinities are the point of some verdicts, and
//! JSON has no such numbers, so they are written as the strings "NaN", "inf" and "-inf".

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// An f64 that survives JSON whatever its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0 {
            v if v.is_finite() => s.serialize_f64(v),
            v if v.is_nan() => s.serialize_str("NaN"),
            v if v > 0.0 => s.serialize_str("inf"),
            _ => s.serialize_str("-inf"),
        }
    }
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Either {
            Number(f64),
            Text(String),
        }
        match Either::deserialize(d)? {
            Either::Number(v) => Ok(Num(v)),
            Either::Text(t) => match t.as_str() {
                "NaN" => Ok(Num(f64::NAN)),
                "inf" => Ok(Num(f64::INFINITY)),
                "-inf" => Ok(Num(f64::NEG_INFINITY)),
                _ => Err(serde::de::Error::custom(format!("'{t}' is not a number, NaN, inf or -inf"))),
            },
        }
    }
}

/// A scalar argument or result, or a vector's components.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Value {
    Scalar(Num),
    Vector(Vec<Num>),
}

impl Value {
    /// One component: a scalar; more: a vector.
    pub fn of(v: &[f64]) -> Self {
        match v {
            [x] => Value::Scalar(Num(*x)),
            _ => Value::Vector(v.iter().map(|&x| Num(x)).collect()),
        }
    }

    pub fn components(&self) -> Vec<f64> {
        match self {
            Value::Scalar(n) => vec![n.0],
            Value::Vector(v) => v.iter().map(|n| n.0).collect(),
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let one = |x: f64| short(x);
        match self {
            Value::Scalar(n) => write!(f, "{}", one(n.0)),
            Value::Vector(v) => write!(f, "({})", v.iter().map(|n| one(n.0)).collect::<Vec<_>>().join(", ")),
        }
    }
}

/// A number with about six significant digits: `0.731`, `2.1e-6`, `NaN`.
pub fn short(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    if (1e-3..1e6).contains(&x.abs()) {
        let t = format!("{x:.6}");
        let t = t.trim_end_matches('0');
        t.trim_end_matches('.').to_owned()
    } else {
        format!("{x:.2e}")
    }
}

/// A function's arguments by name, in the signature's order (a JSON object keeps the order
/// it is written in).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Args(pub Vec<(String, Value)>);

impl Serialize for Args {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Args {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = Args;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an object of arguments")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Args, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, Value>()? {
                    out.push((k, v));
                }
                Ok(Args(out))
            }
        }
        d.deserialize_map(Visit)
    }
}
