//! A small writer of ISO 10303-21 (STEP physical) files: numbered entities, escaped strings,
//! reals that round-trip, and IFC's 22-character GlobalIds.

use std::fmt::Write;

/// One attribute value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `$`: unset.
    Null,
    /// `*`: derived.
    Derived,
    Int(i64),
    Real(f64),
    Str(String),
    /// `.NAME.`
    Enum(&'static str),
    Bool(bool),
    Ref(usize),
    List(Vec<Value>),
    /// A typed value such as `IFCLABEL('x')`.
    Typed(&'static str, Box<Value>),
}

/// Shorthands.
pub fn s(v: &str) -> Value {
    Value::Str(v.to_string())
}
pub fn r(id: usize) -> Value {
    Value::Ref(id)
}
pub fn f(v: f64) -> Value {
    Value::Real(v)
}
pub fn e(v: &'static str) -> Value {
    Value::Enum(v)
}
pub fn refs(ids: &[usize]) -> Value {
    Value::List(ids.iter().map(|&i| Value::Ref(i)).collect())
}
pub fn reals(v: &[f64]) -> Value {
    Value::List(v.iter().map(|&x| Value::Real(x)).collect())
}

/// A real as STEP wants it: always a decimal point, an upper-case exponent, round-trip digits.
///
/// ```
/// use spacewise_export::step::real;
/// assert_eq!(real(1.0), "1.");
/// assert_eq!(real(-0.25), "-0.25");
/// assert_eq!(real(1e-5), "1.E-05");
/// assert_eq!(real(691234.5678), "691234.5678");
/// ```
pub fn real(v: f64) -> String {
    let v = if v == 0.0 { 0.0 } else { v };
    if !v.is_finite() {
        return "0.".into();
    }
    let a = v.abs();
    if a != 0.0 && !(1e-4..1e15).contains(&a) {
        let t = format!("{v:E}");
        let (m, x) = t.split_once('E').unwrap();
        let m = if m.contains('.') {
            m.to_string()
        } else {
            format!("{m}.")
        };
        let x: i32 = x.parse().unwrap();
        return format!("{m}E{}{:02}", if x < 0 { "-" } else { "" }, x.abs());
    }
    let t = format!("{v}");
    if t.contains('.') {
        if t.ends_with(".0") {
            t[..t.len() - 1].to_string()
        } else {
            t
        }
    } else {
        format!("{t}.")
    }
}

/// A string literal: `'` doubled, `\` doubled, non-ASCII as `\X2\....\X0\` (UTF-16).
///
/// ```
/// assert_eq!(spacewise_export::step::string("Room 'A' ü"), "'Room ''A'' \\X2\\00FC\\X0\\'");
/// ```
pub fn string(v: &str) -> String {
    let mut out = String::from("'");
    for ch in v.chars() {
        match ch {
            '\'' => out.push_str("''"),
            '\\' => out.push_str("\\\\"),
            c if (' '..='~').contains(&c) => out.push(c),
            c => {
                out.push_str("\\X2\\");
                let mut buf = [0u16; 2];
                for u in c.encode_utf16(&mut buf) {
                    let _ = write!(out, "{:04X}", u);
                }
                out.push_str("\\X0\\");
            }
        }
    }
    out.push('\'');
    out
}

fn encode(v: &Value, out: &mut String) {
    match v {
        Value::Null => out.push('$'),
        Value::Derived => out.push('*'),
        Value::Int(i) => {
            let _ = write!(out, "{i}");
        }
        Value::Real(x) => out.push_str(&real(*x)),
        Value::Str(t) => out.push_str(&string(t)),
        Value::Enum(n) => {
            let _ = write!(out, ".{n}.");
        }
        Value::Bool(b) => out.push_str(if *b { ".T." } else { ".F." }),
        Value::Ref(i) => {
            let _ = write!(out, "#{i}");
        }
        Value::List(items) => {
            out.push('(');
            for (k, it) in items.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                encode(it, out);
            }
            out.push(')');
        }
        Value::Typed(t, inner) => {
            out.push_str(t);
            out.push('(');
            encode(inner, out);
            out.push(')');
        }
    }
}

/// A file being written: its header, then its entities, numbered from 1 in the order they are
/// added, each encoded as it comes into one text, so that the file takes its own size in memory
/// and nothing more.
#[derive(Debug)]
pub struct StepFile {
    text: String,
    count: usize,
}

impl StepFile {
    /// A file whose header names the file, a timestamp and the schema.
    pub fn new(name: &str, timestamp: &str, schema: &str) -> StepFile {
        let mut text = String::new();
        text.push_str("ISO-10303-21;\nHEADER;\n");
        text.push_str("FILE_DESCRIPTION(('ViewDefinition [ReferenceView_V1.2]'),'2;1');\n");
        let _ = writeln!(
            text,
            "FILE_NAME({},{},(''),(''),{},{},'');",
            string(name),
            string(timestamp),
            string(concat!("spacewise ", env!("CARGO_PKG_VERSION"))),
            string("spacewise")
        );
        let _ = writeln!(text, "FILE_SCHEMA(({}));\nENDSEC;\nDATA;", string(schema));
        StepFile { text, count: 0 }
    }

    /// Adds an entity; returns its number.
    pub fn add(&mut self, kind: &str, attrs: Vec<Value>) -> usize {
        self.count += 1;
        let id = self.count;
        let _ = write!(self.text, "#{id}={kind}(");
        for (k, a) in attrs.iter().enumerate() {
            if k > 0 {
                self.text.push(',');
            }
            encode(a, &mut self.text);
        }
        self.text.push_str(");\n");
        id
    }

    /// The whole file.
    pub fn finish(mut self) -> String {
        self.text.push_str("ENDSEC;\nEND-ISO-10303-21;\n");
        self.text
    }
}

const GUID_CHARS: &[u8; 64] = b"0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";

fn fnv1a(bytes: &[u8], seed: u64) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64 ^ seed;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01B3);
    }
    // Final avalanche (SplitMix64's), so that similar keys give unrelated ids.
    h = (h ^ (h >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    h = (h ^ (h >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    h ^ (h >> 31)
}

/// A deterministic IFC GlobalId (22 characters, IFC's base-64) from a key.
///
/// ```
/// let a = spacewise_export::step::guid("model/wall/W1");
/// assert_eq!(a.len(), 22);
/// assert_eq!(a, spacewise_export::step::guid("model/wall/W1"));
/// assert_ne!(a, spacewise_export::step::guid("model/wall/W2"));
/// ```
pub fn guid(key: &str) -> String {
    let hi = fnv1a(key.as_bytes(), 0x5157_4157);
    let lo = fnv1a(key.as_bytes(), 0x1F83_D9AB_FB41_BD6B);
    let n: u128 = ((hi as u128) << 64) | lo as u128;
    let mut out = Vec::with_capacity(22);
    out.push(GUID_CHARS[(n >> 126) as usize & 0x3]);
    for k in (0..21).rev() {
        out.push(GUID_CHARS[(n >> (6 * k)) as usize & 0x3F]);
    }
    String::from_utf8(out).unwrap()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entities_are_numbered_and_encoded() {
        let mut f = StepFile::new("m.ifc", "1970-01-01T00:00:00", "IFC4");
        let a = f.add("IFCCARTESIANPOINT", vec![reals(&[0.0, 1.5, -2.0])]);
        let b = f.add(
            "IFCX",
            vec![
                Value::Null,
                r(a),
                e("AREA"),
                Value::Typed("IFCLABEL", Box::new(s("x"))),
                Value::Bool(true),
                Value::Derived,
            ],
        );
        assert_eq!((a, b), (1, 2));
        let text = f.finish();
        assert!(
            text.contains("#1=IFCCARTESIANPOINT((0.,1.5,-2.));"),
            "{text}"
        );
        assert!(text.contains("#2=IFCX($,#1,.AREA.,IFCLABEL('x'),.T.,*);"));
        assert!(text.starts_with("ISO-10303-21;") && text.ends_with("END-ISO-10303-21;\n"));
    }

    #[test]
    fn reals_round_trip() {
        for v in [
            0.1,
            1.0 / 3.0,
            691_234.123_456_789,
            5_334_000.0,
            2.5e-7,
            -1e20,
        ] {
            let t = real(v).replace("E", "e");
            assert_eq!(t.parse::<f64>().unwrap(), v, "{v}");
        }
    }

    #[test]
    fn guids_use_the_ifc_alphabet() {
        for k in 0..200 {
            let g = guid(&format!("k{k}"));
            assert!(g.bytes().all(|c| GUID_CHARS.contains(&c)));
            assert!(matches!(g.as_bytes()[0], b'0'..=b'3'));
        }
    }
}
