//! ULog's message formats: the `FORMAT` text (`name:type field;type field;…`), the sizes of
//! formats (nested formats and arrays included, bounded by a data message's 65,535 bytes and
//! a nesting depth), and the flattened layout of a subscribed format: every scalar with its
//! byte offset, named as pyulog names it (`gyro_rad[0]`, `nested.field`).

use crate::io::ulog::error::UlogError;

/// How deep formats may nest: deeper is a cycle (`a` containing `b` containing `a`) or
/// damage; PX4's deepest is 2.
const MAX_DEPTH: usize = 16;
/// The largest a data message's payload can be (its size is a `u16`, two bytes of which are
/// the message id).
pub const MAX_DATA_SIZE: usize = u16::MAX as usize - 2;
/// The most bytes of names a flattened format may have: 65,535 scalars with long nested
/// names would otherwise take gigabytes (PX4's largest topics take a few KB).
const MAX_NAME_BYTES: usize = 1 << 22;

/// A basic ULog type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    I64,
    U64,
    F32,
    F64,
    Bool,
    Char,
}

impl Scalar {
    /// The type named in a format (`int8_t` … `double`, `bool`, `char`).
    pub fn from_name(name: &str) -> Option<Scalar> {
        Some(match name {
            "int8_t" => Scalar::I8,
            "uint8_t" => Scalar::U8,
            "int16_t" => Scalar::I16,
            "uint16_t" => Scalar::U16,
            "int32_t" => Scalar::I32,
            "uint32_t" => Scalar::U32,
            "int64_t" => Scalar::I64,
            "uint64_t" => Scalar::U64,
            "float" => Scalar::F32,
            "double" => Scalar::F64,
            "bool" => Scalar::Bool,
            "char" => Scalar::Char,
            _ => return None,
        })
    }

    /// Its size in bytes.
    pub fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 | Scalar::Bool | Scalar::Char => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::I64 | Scalar::U64 | Scalar::F64 => 8,
        }
    }

    /// The value at `offset` (little-endian) as an `f64`: exact for every type but 64-bit
    /// integers beyond 2^53 (read those with [`Scalar::read_u64`]). `None` past the end.
    pub fn read(self, bytes: &[u8], offset: usize) -> Option<f64> {
        let b = bytes.get(offset..offset.checked_add(self.size())?)?;
        Some(match self {
            Scalar::I8 => f64::from(b[0] as i8),
            Scalar::U8 | Scalar::Bool | Scalar::Char => f64::from(b[0]),
            Scalar::I16 => f64::from(i16::from_le_bytes([b[0], b[1]])),
            Scalar::U16 => f64::from(u16::from_le_bytes([b[0], b[1]])),
            Scalar::I32 => f64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Scalar::U32 => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Scalar::F32 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Scalar::I64 => i64::from_le_bytes(b.try_into().ok()?) as f64,
            Scalar::U64 => u64::from_le_bytes(b.try_into().ok()?) as f64,
            Scalar::F64 => f64::from_le_bytes(b.try_into().ok()?),
        })
    }

    /// A `uint64_t` (the timestamps) at `offset`.
    pub fn read_u64(bytes: &[u8], offset: usize) -> Option<u64> {
        Some(u64::from_le_bytes(bytes.get(offset..offset.checked_add(8)?)?.try_into().ok()?))
    }
}

/// One field of a format: `type[array] name`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldDef {
    /// A basic type's name or another format's.
    pub type_name: String,
    /// The array length, `None` for a single value.
    pub array: Option<usize>,
    pub name: String,
}

impl FieldDef {
    /// Padding: not data (PX4 may leave trailing padding out of a data message).
    pub fn is_padding(&self) -> bool {
        self.name.starts_with("_padding")
    }
}

/// A `FORMAT` message: a name and its fields in order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FormatDef {
    pub name: String,
    pub fields: Vec<FieldDef>,
}

/// Parses `name:type field;type[n] field;…` (the trailing `;` optional).
pub fn parse_format(text: &str) -> Result<FormatDef, UlogError> {
    let bad = || UlogError::BadFormat { text: crate::lang::excerpt(text, 60) };
    let (name, body) = text.split_once(':').ok_or_else(bad)?;
    if name.is_empty() || body.contains(':') {
        return Err(bad());
    }
    let mut fields = Vec::new();
    for part in body.split(';').filter(|p| !p.is_empty()) {
        let (ty, field) = part.split_once(' ').ok_or_else(bad)?;
        if field.is_empty() || field.contains(' ') || ty.is_empty() {
            return Err(bad());
        }
        let (type_name, array) = match ty.split_once('[') {
            None => (ty, None),
            Some((t, rest)) => {
                let n = rest.strip_suffix(']').and_then(|n| n.parse::<usize>().ok()).ok_or_else(bad)?;
                if t.is_empty() || n == 0 || n > MAX_DATA_SIZE {
                    return Err(bad());
                }
                (t, Some(n))
            }
        };
        fields.push(FieldDef { type_name: type_name.to_string(), array, name: field.to_string() });
    }
    Ok(FormatDef { name: name.to_string(), fields })
}

/// The formats of a log, by name, with their sizes worked out once.
#[derive(Debug, Clone, Default)]
pub struct Formats {
    /// In the order defined (a name defined again replaces its definition). A list, not a
    /// map: PX4 logs hold a few hundred formats, looked up once per subscription, and a
    /// map's code would be a third of the reader's size in the page's module.
    pub defs: Vec<FormatDef>,
    /// The size of each format, once worked out.
    sizes: Vec<Option<usize>>,
}

/// A subscribed format's sizes and where its timestamp is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sizes {
    /// Bytes of the whole format.
    pub full: usize,
    /// Bytes without the trailing top-level padding (the smallest data message accepted).
    pub min: usize,
    /// Offset of the top-level `uint64_t timestamp`.
    pub timestamp: usize,
}

/// A scalar of a flattened format.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Leaf {
    /// pyulog's name: `x`, `gyro_rad[1]`, `nested[0].field`.
    pub name: String,
    pub scalar: Scalar,
    pub offset: usize,
}

impl Formats {
    pub fn insert(&mut self, def: FormatDef) {
        self.sizes.iter_mut().for_each(|s| *s = None);
        match self.index(&def.name) {
            Some(i) => self.defs[i] = def,
            None => {
                self.defs.push(def);
                self.sizes.push(None);
            }
        }
    }

    fn index(&self, name: &str) -> Option<usize> {
        self.defs.iter().position(|d| d.name == name)
    }

    /// The format named `name`.
    pub fn get(&self, name: &str) -> Option<&FormatDef> {
        self.index(name).map(|i| &self.defs[i])
    }

    fn field_size(&mut self, field: &FieldDef, depth: usize) -> Result<usize, UlogError> {
        let one = match Scalar::from_name(&field.type_name) {
            Some(s) => s.size(),
            None => self.size(&field.type_name, depth + 1)?,
        };
        let size = one.checked_mul(field.array.unwrap_or(1)).filter(|&s| s <= MAX_DATA_SIZE);
        size.ok_or_else(|| UlogError::FormatTooLarge { name: field.type_name.clone() })
    }

    /// The size of format `name` in bytes.
    pub fn size(&mut self, name: &str, depth: usize) -> Result<usize, UlogError> {
        let i = self.index(name).ok_or_else(|| UlogError::UnknownFormat { name: name.to_string() })?;
        if let Some(s) = self.sizes[i] {
            return Ok(s);
        }
        if depth > MAX_DEPTH {
            return Err(UlogError::FormatTooLarge { name: name.to_string() });
        }
        let fields = self.defs[i].fields.clone();
        let mut total = 0usize;
        for f in &fields {
            total += self.field_size(f, depth)?;
            if total > MAX_DATA_SIZE {
                return Err(UlogError::FormatTooLarge { name: name.to_string() });
            }
        }
        self.sizes[i] = Some(total);
        Ok(total)
    }

    /// The sizes of a subscribed (top-level) format, which must start its data with a
    /// `uint64_t timestamp` somewhere at the top level.
    pub fn sizes(&mut self, name: &str) -> Result<Sizes, UlogError> {
        let full = self.size(name, 0)?;
        let fields = self.get(name).map(|d| d.fields.clone()).unwrap_or_default();
        let mut offset = 0;
        let mut timestamp = None;
        for f in &fields {
            if f.name == "timestamp" && f.type_name == "uint64_t" && f.array.is_none() {
                timestamp = Some(offset);
            }
            offset += self.field_size(f, 0)?;
        }
        let mut min = full;
        for f in fields.iter().rev().take_while(|f| f.is_padding()) {
            min -= self.field_size(f, 0)?;
        }
        let timestamp = timestamp.ok_or_else(|| UlogError::NoTimestamp { name: name.to_string() })?;
        Ok(Sizes { full, min, timestamp })
    }

    /// Every scalar of format `name`, flattened in order (nested formats and arrays
    /// expanded), without the trailing top-level padding, as pyulog lists them.
    pub fn flatten(&mut self, name: &str) -> Result<Vec<Leaf>, UlogError> {
        let sizes = self.sizes(name)?;
        let mut out = Vec::new();
        let mut budget = MAX_NAME_BYTES;
        self.flatten_into(name, "", 0, 0, &mut budget, &mut out)?;
        out.retain(|l| l.offset < sizes.min);
        Ok(out)
    }

    fn flatten_into(
        &mut self,
        name: &str,
        prefix: &str,
        base: usize,
        depth: usize,
        budget: &mut usize,
        out: &mut Vec<Leaf>,
    ) -> Result<usize, UlogError> {
        if depth > MAX_DEPTH {
            return Err(UlogError::FormatTooLarge { name: name.to_string() });
        }
        let fields = self.get(name).map(|d| d.fields.clone()).unwrap_or_default();
        let mut offset = base;
        for f in &fields {
            let count = f.array.unwrap_or(1);
            for i in 0..count {
                let label = match f.array {
                    Some(_) => format!("{prefix}{}[{i}]", f.name),
                    None => format!("{prefix}{}", f.name),
                };
                *budget = budget
                    .checked_sub(label.len())
                    .ok_or_else(|| UlogError::FormatTooLarge { name: name.to_string() })?;
                match Scalar::from_name(&f.type_name) {
                    Some(scalar) => {
                        out.push(Leaf { name: label, scalar, offset });
                        offset += scalar.size();
                    }
                    None => {
                        offset = self.flatten_into(
                            &f.type_name,
                            &format!("{label}."),
                            offset,
                            depth + 1,
                            budget,
                            out,
                        )?;
                    }
                }
            }
        }
        Ok(offset)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn formats_parse_nest_and_flatten() {
        let mut f = Formats::default();
        f.insert(parse_format("inner:float[2] v;uint8_t k;").expect("inner"));
        f.insert(
            parse_format("outer:uint64_t timestamp;inner[2] a;int16_t b;uint8_t[3] _padding0")
                .expect("outer"),
        );
        assert_eq!(f.size("inner", 0), Ok(9));
        let s = f.sizes("outer").expect("sizes");
        assert_eq!(s, Sizes { full: 8 + 18 + 2 + 3, min: 28, timestamp: 0 });
        let leaves = f.flatten("outer").expect("flatten");
        let names: Vec<&str> = leaves.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(
            names,
            ["timestamp", "a[0].v[0]", "a[0].v[1]", "a[0].k", "a[1].v[0]", "a[1].v[1]", "a[1].k", "b"]
        );
        assert_eq!(leaves[7].offset, 26);
        for bad in
            ["nocolon", ":float x", "a:float", "a:float[0] x", "a:float[x] y", "a:b:float x", "a:float  x"]
        {
            assert!(matches!(parse_format(bad), Err(UlogError::BadFormat { .. })), "{bad}");
        }
    }

    #[test]
    fn cycles_and_huge_formats_are_errors() {
        let mut f = Formats::default();
        f.insert(parse_format("a:uint64_t timestamp;b x").expect("a"));
        f.insert(parse_format("b:a y").expect("b"));
        assert!(matches!(f.sizes("a"), Err(UlogError::FormatTooLarge { .. })));
        f.insert(parse_format("big:uint8_t[60000] x").expect("big"));
        f.insert(parse_format("c:uint64_t timestamp;big[2] x").expect("c"));
        assert!(matches!(f.sizes("c"), Err(UlogError::FormatTooLarge { .. })));
        let long = "n".repeat(200);
        f.insert(parse_format(&format!("w:uint8_t[200] {long}")).expect("w"));
        f.insert(parse_format(&format!("wide:uint64_t timestamp;w[300] {long}")).expect("wide"));
        assert!(matches!(f.flatten("wide"), Err(UlogError::FormatTooLarge { .. })));
        f.insert(parse_format("d:uint64_t timestamp;missing m").expect("d"));
        assert_eq!(f.sizes("d"), Err(UlogError::UnknownFormat { name: "missing".into() }));
        f.insert(parse_format("e:uint32_t timestamp").expect("e"));
        assert_eq!(f.sizes("e"), Err(UlogError::NoTimestamp { name: "e".into() }));
        assert_eq!(Scalar::I16.read(&[0xff, 0xff], 0), Some(-1.0));
        assert_eq!(Scalar::F64.read(&[0; 7], 0), None);
    }
}
