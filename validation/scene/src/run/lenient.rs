//! Reads back JSON that `serde_json` wrote, into typed records.
//!
//! `serde_json` writes `NaN` and `±inf` as `null` and cannot read that
//! `null` back into an `f64`, so a run record holding one non-finite number
//! (a cross-evaluated bending energy on a collapsed triangle, say) would
//! not deserialise at all. [`from_slice`] reads through an adapter over
//! [`serde_json::Value`] that gives `null` the meaning its target type
//! allows: `NaN` where an `f64` is expected, `None` where an `Option` is
//! (so a `Some(NaN)` reads back as `None`: the JSON cannot tell them
//! apart). The strings `"NaN"`, `"inf"`, `"-inf"` (how the report and the
//! checkpoints write non-finite numbers) are read as those numbers too.
//!
//! Errors name the JSON path of the offending value (`/result/mesh/rows:
//! invalid type …`). Inside `#[serde(flatten)]` and untagged enums serde
//! buffers values without their target type; there a `null` is not an
//! `f64` (the records use neither for numbers that can be non-finite).

use std::cell::RefCell;

use serde::de::value::BorrowedStrDeserializer;
use serde::de::{self, DeserializeOwned, DeserializeSeed, Visitor};
use serde::Deserializer;
use serde_json::{Error, Value};

/// Parses `bytes` as JSON and deserialises a `T` from it (module docs).
pub fn from_slice<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, String> {
    let value: Value = serde_json::from_slice(bytes).map_err(|e| format!("not JSON: {e}"))?;
    from_value(&value)
}

/// Deserialises a `T` from a parsed JSON value (module docs).
pub fn from_value<T: DeserializeOwned>(value: &Value) -> Result<T, String> {
    let located = RefCell::new(None);
    T::deserialize(Lenient {
        value,
        path: String::new(),
        located: &located,
    })
    .map_err(|e| match located.into_inner() {
        Some(path) if !path.is_empty() => format!("{path}: {e}"),
        _ => e.to_string(),
    })
}

/// A borrowed JSON value as a deserializer (module docs).
struct Lenient<'de, 'l> {
    value: &'de Value,
    /// JSON pointer of `value`.
    path: String,
    /// The path of the innermost value that failed, set once.
    located: &'l RefCell<Option<String>>,
}

impl<'de, 'l> Lenient<'de, 'l> {
    fn child(&self, value: &'de Value, key: &str) -> Self {
        Lenient {
            value,
            path: format!("{}/{key}", self.path),
            located: self.located,
        }
    }

    /// Records this value's path as the failure's, unless an inner value
    /// already failed.
    fn locate<T>(&self, r: Result<T, Error>) -> Result<T, Error> {
        if r.is_err() {
            let mut l = self.located.borrow_mut();
            if l.is_none() {
                *l = Some(self.path.clone());
            }
        }
        r
    }

    fn non_finite(&self) -> Option<f64> {
        match self.value {
            Value::Null => Some(f64::NAN),
            Value::String(s) => match s.as_str() {
                "NaN" => Some(f64::NAN),
                "inf" => Some(f64::INFINITY),
                "-inf" => Some(f64::NEG_INFINITY),
                _ => None,
            },
            _ => None,
        }
    }
}

impl<'de, 'l> Deserializer<'de> for Lenient<'de, 'l> {
    type Error = Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        let r = match self.value {
            Value::Array(items) => visitor.visit_seq(Seq {
                items: items.iter().enumerate(),
                parent: &self,
            }),
            Value::Object(map) => visitor.visit_map(Map {
                entries: map.iter(),
                pending: None,
                parent: &self,
            }),
            other => other.deserialize_any(visitor),
        };
        self.locate(r)
    }

    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self.non_finite() {
            Some(x) => visitor.visit_f64(x),
            None => self.deserialize_any(visitor),
        }
    }

    fn deserialize_f32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self.non_finite() {
            Some(x) => visitor.visit_f32(x as f32),
            None => self.deserialize_any(visitor),
        }
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self.value {
            Value::Null => visitor.visit_none(),
            _ => visitor.visit_some(self),
        }
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, Error> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Error> {
        // (unit variants are strings; a variant with data is read by
        // serde_json itself, without the null-as-NaN rule)
        let r = self.value.deserialize_enum(name, variants, visitor);
        self.locate(r)
    }

    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_unit()
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 char str string bytes
        byte_buf unit unit_struct seq tuple tuple_struct map struct identifier
    }
}

struct Seq<'a, 'de, 'l> {
    items: std::iter::Enumerate<std::slice::Iter<'de, Value>>,
    parent: &'a Lenient<'de, 'l>,
}

impl<'de> de::SeqAccess<'de> for Seq<'_, 'de, '_> {
    type Error = Error;

    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, Error> {
        match self.items.next() {
            Some((i, v)) => seed
                .deserialize(self.parent.child(v, &i.to_string()))
                .map(Some),
            None => Ok(None),
        }
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.items.len())
    }
}

struct Map<'a, 'de, 'l> {
    entries: serde_json::map::Iter<'de>,
    pending: Option<(&'de str, &'de Value)>,
    parent: &'a Lenient<'de, 'l>,
}

impl<'de> de::MapAccess<'de> for Map<'_, 'de, '_> {
    type Error = Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, Error> {
        match self.entries.next() {
            Some((k, v)) => {
                self.pending = Some((k.as_str(), v));
                let key = BorrowedStrDeserializer::<'de, Error>::new(k.as_str());
                seed.deserialize(key).map(Some)
            }
            None => Ok(None),
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, Error> {
        let (k, v) = self
            .pending
            .take()
            .ok_or_else(|| de::Error::custom("a map value without its key"))?;
        seed.deserialize(self.parent.child(v, k))
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.entries.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::{Deserialize, Serialize};

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    struct Inner {
        x: f64,
        v: Vec<f64>,
        o: Option<f64>,
        n: usize,
    }

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    #[serde(rename_all = "kebab-case")]
    enum Kind {
        One,
        TwoWords,
    }

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    struct Outer {
        inner: Inner,
        kind: Kind,
        list: Vec<Inner>,
        #[serde(default)]
        missing: Option<String>,
    }

    /// Catches reading with plain `serde_json::from_slice`: a record
    /// holding one NaN (written as `null`) would not read back at all.
    #[test]
    fn null_reads_back_as_nan_where_an_f64_is_expected() {
        let value = Outer {
            inner: Inner {
                x: f64::NAN,
                v: vec![1.0, f64::INFINITY, -0.5],
                o: None,
                n: 3,
            },
            kind: Kind::TwoWords,
            list: vec![Inner {
                x: 2.0,
                v: vec![],
                o: Some(0.25),
                n: 0,
            }],
            missing: None,
        };
        let bytes = serde_json::to_vec(&value).unwrap();
        assert!(serde_json::from_slice::<Outer>(&bytes).is_err());
        let back: Outer = from_slice(&bytes).unwrap();
        assert!(back.inner.x.is_nan());
        assert!(back.inner.v[1].is_nan(), "inf is written as null too");
        assert_eq!((back.inner.v[0], back.inner.v[2]), (1.0, -0.5));
        assert_eq!(back.inner.o, None);
        assert_eq!(back.kind, Kind::TwoWords);
        assert_eq!(back.list, value.list);
        // the report's spelling of non-finite numbers
        let text = br#"{"inner": {"x": "-inf", "v": ["inf", "NaN"], "o": null, "n": 1}, "kind": "one", "list": []}"#;
        let back: Outer = from_slice(text).unwrap();
        assert_eq!(back.inner.x, f64::NEG_INFINITY);
        assert_eq!(back.inner.v[0], f64::INFINITY);
    }

    /// Catches an adapter that turns every `null` into a number, or
    /// accepts a `null` count: only `f64` targets take `null` as NaN.
    #[test]
    fn null_is_not_a_count_and_errors_name_the_path() {
        let text =
            br#"{"inner": {"x": 1, "v": [], "o": null, "n": null}, "kind": "one", "list": []}"#;
        let e = from_slice::<Outer>(text).unwrap_err();
        assert!(e.starts_with("/inner/n: "), "{e}");
        let text = br#"{"inner": {"x": 1, "v": [], "o": null, "n": 1}, "kind": "one", "list": [{"x": 1, "v": [true], "o": null, "n": 1}]}"#;
        let e = from_slice::<Outer>(text).unwrap_err();
        assert!(e.starts_with("/list/0/v/0: "), "{e}");
        let text =
            br#"{"inner": {"x": 1, "v": [], "o": null, "n": 1}, "kind": "three", "list": []}"#;
        let e = from_slice::<Outer>(text).unwrap_err();
        assert!(e.starts_with("/kind: ") && e.contains("three"), "{e}");
        let text = br#"{"inner": {"x": 1, "v": [], "n": 1}, "kind": "one"}"#;
        let e = from_slice::<Outer>(text).unwrap_err();
        assert!(e.contains("missing field `list`"), "{e}");
    }
}
