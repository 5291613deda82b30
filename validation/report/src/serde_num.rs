//! Serde helpers that keep non-finite numbers in JSON.
//!
//! `serde_json` writes `NaN` and `±inf` as `null`, which would lose exactly
//! the numbers a failure report most needs. With these helpers (used as
//! `#[serde(with = "…")]` on the report model's `f64` fields) finite numbers
//! are JSON numbers and non-finite ones the strings `"NaN"`, `"inf"`,
//! `"-inf"`; reading accepts both forms (and `null` as `NaN`).

use serde::de::{self, Deserializer, Visitor};
use serde::ser::{SerializeSeq, Serializer};
use serde::{Deserialize, Serialize};

/// One `f64`.
pub mod f64_or_str {
    use super::*;

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        Num(*x).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Num::deserialize(d).map(|n| n.0)
    }
}

/// A `Vec<f64>`.
pub mod vec_f64 {
    use super::*;

    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(v.len()))?;
        for x in v {
            seq.serialize_element(&Num(*x))?;
        }
        seq.end()
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Vec::<Num>::deserialize(d).map(|v| v.into_iter().map(|n| n.0).collect())
    }
}

/// An `Option<[f64; 2]>` (axis and colour ranges).
pub mod opt_pair {
    use super::*;

    pub fn serialize<S: Serializer>(v: &Option<[f64; 2]>, s: S) -> Result<S::Ok, S::Error> {
        v.map(|[a, b]| [Num(a), Num(b)]).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
        Option::<[Num; 2]>::deserialize(d).map(|o| o.map(|[a, b]| [a.0, b.0]))
    }
}

/// A `Vec<[f64; 2]>` (2D points).
pub mod vec_pair {
    use super::*;

    pub fn serialize<S: Serializer>(v: &[[f64; 2]], s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(v.len()))?;
        for [a, b] in v {
            seq.serialize_element(&[Num(*a), Num(*b)])?;
        }
        seq.end()
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
        Vec::<[Num; 2]>::deserialize(d).map(|v| v.into_iter().map(|[a, b]| [a.0, b.0]).collect())
    }
}

/// A `Vec<[f64; 3]>` (3D points).
pub mod vec_triple {
    use super::*;

    pub fn serialize<S: Serializer>(v: &[[f64; 3]], s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(v.len()))?;
        for [a, b, c] in v {
            seq.serialize_element(&[Num(*a), Num(*b), Num(*c)])?;
        }
        seq.end()
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 3]>, D::Error> {
        Vec::<[Num; 3]>::deserialize(d)
            .map(|v| v.into_iter().map(|[a, b, c]| [a.0, b.0, c.0]).collect())
    }
}

/// An `f64` that serialises non-finite values as strings.
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let x = self.0;
        if x.is_finite() {
            s.serialize_f64(x)
        } else if x.is_nan() {
            s.serialize_str("NaN")
        } else if x > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Num;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or one of \"NaN\", \"inf\", \"-inf\"")
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<Num, E> {
                Ok(Num(x))
            }
            fn visit_i64<E: de::Error>(self, x: i64) -> Result<Num, E> {
                Ok(Num(x as f64))
            }
            fn visit_u64<E: de::Error>(self, x: u64) -> Result<Num, E> {
                Ok(Num(x as f64))
            }
            fn visit_unit<E: de::Error>(self) -> Result<Num, E> {
                Ok(Num(f64::NAN))
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<Num, E> {
                match s {
                    "NaN" | "nan" => Ok(Num(f64::NAN)),
                    "inf" | "+inf" | "Infinity" => Ok(Num(f64::INFINITY)),
                    "-inf" | "-Infinity" => Ok(Num(f64::NEG_INFINITY)),
                    _ => Err(E::invalid_value(de::Unexpected::Str(s), &self)),
                }
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize, Deserialize)]
    struct T {
        #[serde(with = "f64_or_str")]
        a: f64,
        #[serde(with = "vec_f64")]
        v: Vec<f64>,
    }

    #[test]
    fn non_finite_numbers_survive_json() {
        let t = T {
            a: f64::NAN,
            v: vec![1.5, f64::INFINITY, f64::NEG_INFINITY],
        };
        let s = serde_json::to_string(&t).unwrap();
        assert_eq!(s, r#"{"a":"NaN","v":[1.5,"inf","-inf"]}"#);
        let back: T = serde_json::from_str(&s).unwrap();
        assert!(back.a.is_nan());
        assert_eq!(back.v[0], 1.5);
        assert_eq!(back.v[1], f64::INFINITY);
        assert_eq!(back.v[2], f64::NEG_INFINITY);
        let err = serde_json::from_str::<T>(r#"{"a":"x","v":[]}"#);
        assert!(err.is_err());
    }
}
