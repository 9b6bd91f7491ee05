//! YAML parsing for parameter values and files that keeps integers beyond 64 bits.
//!
//! `serde_norway::Value` refuses an integer outside i64/u64 ("invalid type: integer …
//! as u128"), which would hide the parameter's accepted range. Here such an integer
//! becomes the nearest float, so that the parameter's own check names it and its range.

use serde::de::{self, Deserialize, Deserializer, EnumAccess, MapAccess, SeqAccess, Visitor};
use serde_norway::value::{Tag, TaggedValue};
use serde_norway::{Mapping, Value as Yaml};

/// Parses `text` as one YAML document, refusing deep nesting before parsing
/// ([`crate::files::check_yaml_depth`]).
pub(super) fn parse(text: &str) -> Result<Yaml, String> {
    crate::files::check_yaml_depth(text)?;
    serde_norway::from_str::<Loose>(text)
        .map(|l| l.0)
        .map_err(|e| e.to_string())
}

struct Loose(Yaml);

impl<'de> Deserialize<'de> for Loose {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(LooseVisitor).map(Loose)
    }
}

struct LooseVisitor;

impl<'de> Visitor<'de> for LooseVisitor {
    type Value = Yaml;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("any YAML value")
    }
    fn visit_bool<E: de::Error>(self, b: bool) -> Result<Yaml, E> {
        Ok(Yaml::Bool(b))
    }
    fn visit_i64<E: de::Error>(self, i: i64) -> Result<Yaml, E> {
        Ok(Yaml::Number(i.into()))
    }
    fn visit_u64<E: de::Error>(self, u: u64) -> Result<Yaml, E> {
        Ok(Yaml::Number(u.into()))
    }
    fn visit_i128<E: de::Error>(self, i: i128) -> Result<Yaml, E> {
        Ok(Yaml::Number((i as f64).into()))
    }
    fn visit_u128<E: de::Error>(self, u: u128) -> Result<Yaml, E> {
        Ok(Yaml::Number((u as f64).into()))
    }
    fn visit_f64<E: de::Error>(self, f: f64) -> Result<Yaml, E> {
        Ok(Yaml::Number(f.into()))
    }
    fn visit_str<E: de::Error>(self, s: &str) -> Result<Yaml, E> {
        Ok(Yaml::String(s.to_owned()))
    }
    fn visit_string<E: de::Error>(self, s: String) -> Result<Yaml, E> {
        Ok(Yaml::String(s))
    }
    fn visit_unit<E: de::Error>(self) -> Result<Yaml, E> {
        Ok(Yaml::Null)
    }
    fn visit_none<E: de::Error>(self) -> Result<Yaml, E> {
        Ok(Yaml::Null)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Yaml, D::Error> {
        Loose::deserialize(d).map(|l| l.0)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Yaml, A::Error> {
        let mut items = Vec::new();
        while let Some(Loose(v)) = seq.next_element()? {
            items.push(v);
        }
        Ok(Yaml::Sequence(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Yaml, A::Error> {
        let mut out = Mapping::new();
        while let Some((Loose(k), Loose(v))) = map.next_entry()? {
            out.insert(k, v);
        }
        Ok(Yaml::Mapping(out))
    }
    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<Yaml, A::Error> {
        let (tag, contents) = data.variant::<String>()?;
        if tag.is_empty() {
            return Err(de::Error::custom("empty YAML tag is not allowed"));
        }
        let Loose(value) = de::VariantAccess::newtype_variant(contents)?;
        Ok(Yaml::Tagged(Box::new(TaggedValue {
            tag: Tag::new(tag),
            value,
        })))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_like_serde_norway_and_keeps_big_integers() {
        let text = "a: [1, -2, 2.5, x, true, null, {b: !t 3}]\nc: 99999999999999999999\nd: -99999999999999999999";
        let v = parse(text).unwrap();
        assert_eq!(
            v["a"],
            serde_norway::from_str::<Yaml>("[1, -2, 2.5, x, true, null, {b: !t 3}]").unwrap()
        );
        assert_eq!(v["c"].as_f64(), Some(1e20));
        assert_eq!(v["d"].as_f64(), Some(-1e20));
    }
}
