//! `kind`-tagged tables (`[controller]`, `[reference]`, `[plant.drive]`):
//! in the file, `kind = "li_han"` sits next to that kind's settings and
//! next to keys every kind shares (`period_s`, …).
//!
//! serde's internally tagged enums read such a table by buffering it, which
//! loses every position inside it (an error would point at the table's
//! header). So the tagged types deserialize through [`TaggedVisitor`], which
//! accepts two layouts:
//!
//! - the file's, `{ kind, shared keys…, kind's keys… }`, from any
//!   deserializer (overrides, `toml::Value`, another format): buffered;
//! - a restructured one, `{ "$shared" = { shared keys… }, "$kind_settings" =
//!   { <kind> = { kind's keys… } } }` (or `"$custom" = { kind, settings }`),
//!   which [`restructure`] makes from the parsed, spanned document before
//!   deserializing it: every value keeps its own position, so a typo deep
//!   in `[controller]` is reported at its line and column.

use serde::de::{self, Deserialize, DeserializeOwned, Deserializer, MapAccess, Visitor};
use std::fmt;
use std::marker::PhantomData;
use toml::de::{DeString, DeTable, DeValue};
use toml::Spanned;

/// Key of the shared part in the restructured layout.
const SHARED: &str = "$shared";
/// Key of the built-in variant in the restructured layout (it sorts before
/// [`SHARED`], so a typo among the kind's keys is reported before a shared
/// key the typo hides).
const VARIANT: &str = "$kind_settings";
/// Key of an unknown (user-registered) kind in the restructured layout.
const CUSTOM: &str = "$custom";
/// Key of the kind's name in the restructured layout.
const NAME: &str = "$kind";

/// What a `kind`-tagged table holds besides its kind.
pub(crate) trait TaggedTable: Sized {
    /// Name in messages (`controller`).
    const TABLE: &'static str;
    /// Keys every kind shares (they stay in [`TaggedTable::Shared`]).
    const SHARED_KEYS: &'static [&'static str];
    /// Whether an unknown kind is kept (for a registry) instead of rejected.
    const OPEN: bool;
    /// The kind of a table that names none (None: `kind` is required).
    const DEFAULT_KIND: Option<&'static str> = None;
    /// The shared keys.
    type Shared: DeserializeOwned;
    /// The built-in kinds: an externally tagged enum, one variant per kind.
    type Variant: DeserializeOwned;
    /// Puts the parts together (`name` is the `kind` as written).
    fn assemble(shared: Self::Shared, name: String, kind: Kind<Self::Variant>) -> Self;
}

/// A built-in kind with its settings, or an unknown one with its raw table.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Kind<V> {
    /// A built-in kind.
    Builtin(V),
    /// Any other kind, for the builder's registry.
    Custom {
        /// The kind's name.
        kind: String,
        /// Its settings (the table without `kind` and the shared keys).
        settings: toml::Table,
    },
}

/// Deserializes a tagged table from either layout (module docs).
pub(crate) fn deserialize<'de, T: TaggedTable, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
    d.deserialize_map(TaggedVisitor::<T>(PhantomData))
}

struct TaggedVisitor<T>(PhantomData<T>);

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct CustomPart {
    kind: String,
    settings: toml::Table,
}

impl<'de, T: TaggedTable> Visitor<'de> for TaggedVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a `[{}]` table with a `kind`", T::TABLE)
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<T, A::Error> {
        let mut shared: Option<T::Shared> = None;
        let mut variant: Option<T::Variant> = None;
        let mut custom: Option<CustomPart> = None;
        let mut name: Option<String> = None;
        let mut rest = toml::Table::new();
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                SHARED => shared = Some(map.next_value()?),
                VARIANT => variant = Some(map.next_value()?),
                CUSTOM => custom = Some(map.next_value()?),
                NAME => name = Some(map.next_value()?),
                _ => {
                    let v: toml::Value = map.next_value()?;
                    rest.insert(key, v);
                }
            }
        }
        if let (Some(shared), Some(name)) = (shared, name.clone()) {
            let kind = match (variant, custom) {
                (Some(v), None) => Kind::Builtin(v),
                (None, Some(c)) => Kind::Custom {
                    kind: c.kind,
                    settings: c.settings,
                },
                _ => return Err(de::Error::custom("malformed restructured table")),
            };
            return Ok(T::assemble(shared, name, kind));
        }
        // The file's layout, from a deserializer without positions.
        let kind = match rest.remove("kind") {
            Some(toml::Value::String(k)) => k,
            Some(other) => {
                return Err(de::Error::invalid_type(
                    de::Unexpected::Other(other.type_str()),
                    &"a string naming the kind",
                ))
            }
            None => match T::DEFAULT_KIND {
                Some(k) => k.to_string(),
                None => return Err(de::Error::missing_field("kind")),
            },
        };
        let mut shared_table = toml::Table::new();
        for k in T::SHARED_KEYS {
            if let Some(v) = rest.remove(*k) {
                shared_table.insert((*k).to_string(), v);
            }
        }
        let shared = T::Shared::deserialize(toml::Value::Table(shared_table)).map_err(de::Error::custom)?;
        let builtin = variant_names::<T::Variant>();
        let name = kind.clone();
        let kind = if builtin.contains(&kind.as_str()) {
            let mut outer = toml::Table::new();
            outer.insert(kind, toml::Value::Table(rest));
            Kind::Builtin(T::Variant::deserialize(toml::Value::Table(outer)).map_err(de::Error::custom)?)
        } else if T::OPEN {
            Kind::Custom { kind, settings: rest }
        } else {
            return Err(de::Error::unknown_variant(&kind, builtin));
        };
        Ok(T::assemble(shared, name, kind))
    }
}

/// The variant names of an externally tagged enum (what serde's derive
/// passes to `deserialize_enum`), so the list of built-in kinds is the enum
/// itself, never a second list to keep in step.
pub(crate) fn variant_names<V: DeserializeOwned>() -> &'static [&'static str] {
    struct Capture(Option<&'static [&'static str]>);
    #[derive(Debug)]
    struct Stop;
    impl fmt::Display for Stop {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("stop")
        }
    }
    impl std::error::Error for Stop {}
    impl de::Error for Stop {
        fn custom<M: fmt::Display>(_: M) -> Self {
            Stop
        }
    }
    impl<'de> Deserializer<'de> for &mut Capture {
        type Error = Stop;
        fn deserialize_any<W: Visitor<'de>>(self, _: W) -> Result<W::Value, Stop> {
            Err(Stop)
        }
        fn deserialize_enum<W: Visitor<'de>>(
            self,
            _: &'static str,
            variants: &'static [&'static str],
            _: W,
        ) -> Result<W::Value, Stop> {
            self.0 = Some(variants);
            Err(Stop)
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
            bytes byte_buf option unit unit_struct newtype_struct seq tuple
            tuple_struct map struct identifier ignored_any
        }
    }
    let mut c = Capture(None);
    let _ = V::deserialize(&mut c);
    c.0.unwrap_or(&[])
}

/// Where a tagged table sits in the document and how to split it.
pub(crate) struct TableShape {
    /// Path from the document root (`["plant", "drive"]`).
    pub path: &'static [&'static str],
    /// Its shared keys.
    pub shared: &'static [&'static str],
    /// Its built-in kinds.
    pub builtin: fn() -> &'static [&'static str],
    /// Whether unknown kinds are kept.
    pub open: bool,
    /// The kind when none is named.
    pub default_kind: Option<&'static str>,
}

impl TableShape {
    /// The shape of `T` at `path`.
    pub fn of<T: TaggedTable>(path: &'static [&'static str]) -> Self {
        TableShape {
            path,
            shared: T::SHARED_KEYS,
            builtin: variant_names::<T::Variant>,
            open: T::OPEN,
            default_kind: T::DEFAULT_KIND,
        }
    }
}

/// Rewrites each tagged table of `doc` into the restructured layout (module
/// docs), keeping every value's span. A table without a string `kind` is
/// left as it is: the buffered path then reports it at the table.
pub(crate) fn restructure<'i>(doc: &mut Spanned<DeTable<'i>>, shapes: &[TableShape]) {
    for shape in shapes {
        let Some(table) = lookup(doc.get_mut(), shape.path) else {
            continue;
        };
        let span = table.span();
        let (kind, kind_span) = match (table.get_ref().get("kind"), shape.default_kind) {
            (Some(v), _) => match v.get_ref() {
                DeValue::String(s) => (s.to_string(), v.span()),
                _ => continue,
            },
            (None, Some(k)) => (k.to_string(), span.clone()),
            (None, None) => continue,
        };
        // an unknown kind of a closed table goes under `$kind_settings` too, so
        // serde names it (and the known kinds) at the `kind` line
        let builtin = (shape.builtin)().contains(&kind.as_str()) || !shape.open;
        let name = Spanned::new(kind_span.clone(), DeValue::String(DeString::Owned(kind.clone())));
        let DeValue::Table(entries) = table.get_mut() else {
            continue;
        };
        let old = std::mem::take(entries);
        let mut shared: DeTable<'i> = DeTable::new();
        let mut own: DeTable<'i> = DeTable::new();
        for (k, v) in old {
            if k.get_ref() == "kind" {
                continue;
            }
            if shape.shared.contains(&k.get_ref().as_ref()) {
                shared.insert(k, v);
            } else {
                own.insert(k, v);
            }
        }
        let key = |name: &'static str| -> Spanned<DeString<'i>> {
            Spanned::new(kind_span.clone(), DeString::Borrowed(name))
        };
        let table_value =
            |t: DeTable<'i>| -> Spanned<DeValue<'i>> { Spanned::new(span.clone(), DeValue::Table(t)) };
        let mut part: DeTable<'i> = DeTable::new();
        if builtin {
            part.insert(
                Spanned::new(kind_span.clone(), DeString::Owned(kind)),
                table_value(own),
            );
            entries.insert(key(VARIANT), table_value(part));
        } else {
            part.insert(
                key("kind"),
                Spanned::new(kind_span.clone(), DeValue::String(DeString::Owned(kind))),
            );
            part.insert(key("settings"), table_value(own));
            entries.insert(key(CUSTOM), table_value(part));
        }
        entries.insert(key(SHARED), table_value(shared));
        entries.insert(key(NAME), name);
    }
}

/// The table at `path`, if every step is a table.
fn lookup<'a, 'i>(root: &'a mut DeTable<'i>, path: &[&str]) -> Option<&'a mut Spanned<DeValue<'i>>> {
    let (first, rest) = path.split_first()?;
    let v = root.get_mut(*first)?;
    if rest.is_empty() {
        return matches!(v.get_ref(), DeValue::Table(_)).then_some(v);
    }
    match v.get_mut() {
        DeValue::Table(t) => lookup(t, rest),
        _ => None,
    }
}
