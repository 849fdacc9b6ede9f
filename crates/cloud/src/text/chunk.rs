//! One chunk of whole lines of a text cloud parsed into columns, without an allocation per line:
//! what the text reader runs on each chunk of a block in parallel ([`super::read_fed`]).
//!
//! A chunk that is ASCII (nearly every file) is cut into lines and tokens byte by byte; one that
//! holds other text takes each of its non-ASCII lines through `str`'s own trimming and
//! splitting, so that a Unicode space separates and trims as it did when every line was a
//! `String`. Either way the tokens are slices of the chunk, coordinates are parsed by
//! `fast_float2` (correctly rounded, as `str::parse` is: the same `f64`; what it refuses is
//! parsed again by `str::parse` before it is called an error), and a chunk stops at its first
//! bad line, which the reader reports if no chunk before it failed.

use super::{is_comment, split, Delim, Layout};
use crate::guard::MAX_LINE;
use crate::{Class, ClassMap};

/// A space column's token: a name is where it lies in the chunk ([`Span`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum SpaceTok {
    None,
    Int(i64),
    Text(Span),
}

/// Where a token lies in its chunk: its first byte and its length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Span(u32, u32);

impl Span {
    fn of(chunk: &[u8], t: &str) -> Span {
        Span(
            (t.as_ptr() as usize - chunk.as_ptr() as usize) as u32,
            t.len() as u32,
        )
    }

    /// The token in its chunk's text (which was checked as UTF-8 to read it).
    pub(super) fn get(self, chunk: &[u8]) -> &str {
        let (a, n) = (self.0 as usize, self.1 as usize);
        std::str::from_utf8(&chunk[a..a + n]).unwrap_or("")
    }
}

/// The points of a chunk, in line order; its columns are used again for the next block's.
#[derive(Debug, Default)]
pub(super) struct Chunk {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    pub class: Vec<Class>,
    /// One per point when the layout has a space column; empty otherwise.
    pub space: Vec<SpaceTok>,
    /// Points (indices into the columns) whose class code the class map does not know, with
    /// their token.
    pub unknown: Vec<(usize, Span)>,
    /// Lines of the chunk read (all of them, unless `err`).
    pub lines: usize,
    /// The first bad line (counted from 1 in the chunk) and what is wrong with it.
    pub err: Option<(usize, String)>,
}

/// Where a line ends: its end (before the `\n`), where the next begins, and whether it has a
/// `\n`.
pub(super) fn line_at(text: &[u8], pos: usize) -> (usize, usize, bool) {
    match memchr::memchr(b'\n', &text[pos..]) {
        Some(i) => (pos + i, pos + i + 1, true),
        None => (text.len(), text.len(), false),
    }
}

/// What the line guard says of a line of `len` bytes (without its `\n`): too long, or not
/// UTF-8 (`utf8` false: checked here).
pub(super) fn check_line(raw: &[u8], nl: bool) -> Result<&str, String> {
    if raw.len() + nl as usize > MAX_LINE {
        return Err(format!(
            "the line is longer than {MAX_LINE} bytes: the file is damaged or not a text cloud"
        ));
    }
    std::str::from_utf8(raw).map_err(|e| {
        format!(
            "byte {} of the line is not UTF-8 text: the file is damaged or binary",
            e.valid_up_to() + 1
        )
    })
}

/// Whether `line` is a PTS point count (a lone unsigned integer).
pub(super) fn is_count(line: &str) -> bool {
    let t = line.trim();
    !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit())
}

/// Whitespace as `char::is_whitespace` has it, in ASCII.
#[inline]
fn is_ws(b: u8) -> bool {
    b == b' ' || (b'\t'..=b'\r').contains(&b)
}

/// `s` without ASCII whitespace at its ends (an ASCII line's `str::trim`).
#[inline]
fn trim_ascii(s: &str) -> &str {
    let b = s.as_bytes();
    let (mut i, mut j) = (0, b.len());
    while i < j && is_ws(b[i]) {
        i += 1;
    }
    while j > i && is_ws(b[j - 1]) {
        j -= 1;
    }
    &s[i..j]
}

/// The tokens of an ASCII line, as `split` makes them of a line trimmed at its end.
struct AsciiTokens<'a> {
    s: &'a str,
    pos: usize,
    delim: Delim,
    done: bool,
}

impl<'a> Iterator for AsciiTokens<'a> {
    type Item = &'a str;
    #[inline]
    fn next(&mut self) -> Option<&'a str> {
        let b = self.s.as_bytes();
        match self.delim {
            Delim::Whitespace => {
                let mut i = self.pos;
                while i < b.len() && is_ws(b[i]) {
                    i += 1;
                }
                if i == b.len() {
                    self.pos = i;
                    return None;
                }
                let start = i;
                while i < b.len() && !is_ws(b[i]) {
                    i += 1;
                }
                self.pos = i;
                Some(&self.s[start..i])
            }
            Delim::Comma | Delim::Semicolon => {
                if self.done {
                    return None;
                }
                let d = if self.delim == Delim::Comma {
                    b','
                } else {
                    b';'
                };
                let start = self.pos;
                let end = match memchr::memchr(d, &b[start..]) {
                    Some(k) => {
                        self.pos = start + k + 1;
                        start + k
                    }
                    None => {
                        self.done = true;
                        b.len()
                    }
                };
                Some(trim_ascii(&self.s[start..end]))
            }
        }
    }
}

/// A coordinate: what `str::parse::<f64>` makes of `t`.
#[inline]
fn number(t: &str) -> Option<f64> {
    match fast_float2::parse::<f64, _>(t.as_bytes()) {
        Ok(v) => Some(v),
        Err(_) => t.parse().ok(),
    }
}

/// An integer as `str::parse::<i64>` reads it, for short plain tokens (`None`: ask it).
#[inline]
fn small_int(t: &str) -> Option<i64> {
    let b = t.as_bytes();
    let (neg, digits) = match b.first() {
        Some(b'-') => (true, &b[1..]),
        Some(b'+') => (false, &b[1..]),
        _ => (false, b),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut v: i64 = 0;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        v = v * 10 + (d - b'0') as i64;
    }
    Some(if neg { -v } else { v })
}

/// A class code's class and whether the map knows it, for codes `0..CODES` (looked up once per
/// layout).
pub(super) const CODES: usize = 256;

pub(super) fn code_table(classes: &ClassMap) -> Vec<(Class, bool)> {
    (0..CODES as i64)
        .map(|c| (classes.class_of_code(c), classes.knows(c)))
        .collect()
}

/// The layout's slots of a line's tokens: which token is x, y, z, the class and the space.
const X: u8 = 0;
const CLASS: u8 = 3;
const SPACE: u8 = 4;
const NONE: u8 = u8::MAX;

pub(super) fn slots(l: &Layout) -> Vec<u8> {
    let mut s = vec![NONE; l.width];
    for (k, &i) in l.ix.iter().enumerate() {
        s[i] = X + k as u8;
    }
    if let Some(i) = l.class {
        s[i] = CLASS;
    }
    if let Some(i) = l.space {
        s[i] = SPACE;
    }
    s
}

/// Parses a chunk of whole lines (the last one's `\n` may be missing at the file's end).
pub(super) fn parse(text: &[u8], l: &Layout, classes: &ClassMap, out: &mut Chunk) {
    out.x.clear();
    out.y.clear();
    out.z.clear();
    out.class.clear();
    out.space.clear();
    out.unknown.clear();
    out.err = None;
    // A chunk of valid UTF-8 (ASCII, nearly always) is checked once; otherwise each line is.
    let whole = std::str::from_utf8(text).ok();
    let ascii = whole.is_some_and(str::is_ascii);
    let mut pos = 0;
    let mut line = 0;
    while pos < text.len() {
        let (end, next, nl) = line_at(text, pos);
        line += 1;
        let r = match whole {
            Some(s) if raw_fits(end - pos, nl) => Ok(&s[pos..end]),
            _ => check_line(&text[pos..end], nl),
        };
        pos = next;
        let r = r.and_then(|s| point_line(text, s, ascii || s.is_ascii(), l, classes, out));
        if let Err(m) = r {
            out.err = Some((line, m));
            break;
        }
    }
    out.lines = line;
}

fn raw_fits(len: usize, nl: bool) -> bool {
    len + nl as usize <= MAX_LINE
}

/// A line of the chunk: skipped if a comment (or a PTS count), else a point. An ASCII line is
/// cut byte by byte; another takes `str`'s Unicode trimming and splitting, as before.
#[inline]
fn point_line(
    chunk: &[u8],
    s: &str,
    ascii: bool,
    l: &Layout,
    classes: &ClassMap,
    out: &mut Chunk,
) -> Result<(), String> {
    if !ascii {
        if is_comment(s) || (l.counts && is_count(s)) {
            return Ok(());
        }
        return row(
            chunk,
            split(s.trim_end(), l.delim).into_iter(),
            l,
            classes,
            out,
        );
    }
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() && is_ws(b[i]) {
        i += 1;
    }
    match b.get(i) {
        None | Some(b'#') | Some(b'%') => return Ok(()),
        Some(b'/') if b.get(i + 1) == Some(&b'/') => return Ok(()),
        _ => {}
    }
    if l.counts && is_count(s) {
        return Ok(());
    }
    let mut j = b.len();
    while j > i && is_ws(b[j - 1]) {
        j -= 1;
    }
    // `split` of the line trimmed at its end: for whitespace the start does not matter.
    let toks = AsciiTokens {
        s: &s[..j],
        pos: 0,
        delim: l.delim,
        done: false,
    };
    row(chunk, toks, l, classes, out)
}

/// One point from its line's tokens; the checks in the order they always were: the number of
/// columns, x, y, z, the class, the space.
#[inline]
fn row<'a>(
    chunk: &[u8],
    toks: impl Iterator<Item = &'a str>,
    l: &Layout,
    classes: &ClassMap,
    out: &mut Chunk,
) -> Result<(), String> {
    let mut got: [&'a str; 5] = [""; 5];
    let mut n = 0;
    for t in toks {
        if let Some(&s) = l.slots.get(n) {
            if s != NONE {
                got[s as usize] = t;
            }
        }
        n += 1;
    }
    if n < l.width || l.exact.is_some_and(|e| e != n) {
        return Err(l.count_error(n));
    }
    let mut p = [0.0; 3];
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        let t = got[k];
        let v = number(t).ok_or_else(|| format!("{name} coordinate {t:?} is not a number"))?;
        if !v.is_finite() {
            return Err(format!("{name} coordinate {t:?} is not finite"));
        }
        p[k] = v;
    }
    let class = match l.class {
        None => Class::Other,
        Some(_) => {
            let t = got[CLASS as usize];
            let (c, known) = match small_int(t) {
                Some(v) if (0..CODES as i64).contains(&v) => l.codes[v as usize],
                _ => {
                    let c = classes.class_of_token(t).ok_or_else(|| {
                        format!("class {t:?} is neither an integer code nor a class name")
                    })?;
                    let unknown = c == Class::Other
                        && t.parse::<f64>()
                            .map(|v| !classes.knows(v as i64))
                            .unwrap_or(false);
                    (c, !unknown)
                }
            };
            if !known {
                out.unknown.push((out.x.len(), Span::of(chunk, t)));
            }
            c
        }
    };
    if l.space.is_some() {
        out.space.push(match space_token(got[SPACE as usize]) {
            Ok(v) => SpaceTok::Int(v),
            Err(Some(t)) => SpaceTok::Text(Span::of(chunk, t)),
            Err(None) => SpaceTok::None,
        });
    }
    out.x.push(p[0]);
    out.y.push(p[1]);
    out.z.push(p[2]);
    out.class.push(class);
    Ok(())
}

/// A space token as `Label::parse` reads it: an integer, or a name (`Err(Some)`), or no space
/// (`Err(None)`: empty, `nan`, `none` and negative integers), without making a `String` of a
/// name.
fn space_token(t: &str) -> Result<i64, Option<&str>> {
    let t = t.trim();
    if t.is_empty() || t.eq_ignore_ascii_case("nan") || t.eq_ignore_ascii_case("none") {
        return Err(None);
    }
    let int = small_int(t).or_else(|| match t.parse::<i64>() {
        Ok(v) => Some(v),
        Err(_) => match t.parse::<f64>() {
            Ok(v) if v.fract() == 0.0 && v.abs() < 9e15 => Some(v as i64),
            _ => None,
        },
    });
    match int {
        Some(v) if v < 0 => Err(None),
        Some(v) => Ok(v),
        None => Err(Some(t)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_model::Label;

    /// The fast parsers accept and refuse what `str::parse` does, with the same values.
    #[test]
    fn numbers_and_labels_read_as_str_parse_reads_them() {
        let odd = [
            "0",
            "-0",
            "+0",
            "1",
            "1.",
            ".5",
            "-.5",
            "+.5",
            "1e5",
            "1E5",
            "1e+5",
            "1e-5",
            "1e",
            "1e+",
            "e5",
            ".",
            "+",
            "-",
            "",
            " 1",
            "1 ",
            "inf",
            "-inf",
            "+inf",
            "Infinity",
            "-INFINITY",
            "infinit",
            "nan",
            "NaN",
            "-nan",
            "+nan",
            "1e400",
            "-1e400",
            "1e-400",
            "0x10",
            "1_0",
            "1,5",
            "12.3456",
            "-12.34567890123456789",
            "123456789012345678901",
            "9007199254740993",
            "4.9406564584124654e-324",
            "2.2250738585072011e-308",
            "1.5.5",
            "--1",
            "+-1",
            "1e5.5",
            "١",
            "٣.٥",
            "00012",
            "1d5",
            "0.000000000000000000001",
        ];
        for t in odd {
            let std: Option<f64> = t.parse().ok();
            let fast = number(t);
            assert_eq!(
                std.map(f64::to_bits),
                fast.map(f64::to_bits),
                "{t:?}: {std:?} {fast:?}"
            );
            assert_eq!(
                fast_float2::parse::<f64, _>(t).ok().map(f64::to_bits),
                std.map(f64::to_bits),
                "fast_float2 alone on {t:?}"
            );
            if let Some(v) = small_int(t) {
                assert_eq!(t.parse::<i64>().ok(), Some(v), "{t:?}");
            }
            let want = if t.trim().is_empty()
                || t.trim().eq_ignore_ascii_case("nan")
                || t.trim().eq_ignore_ascii_case("none")
            {
                Err(None)
            } else {
                match Label::parse(t) {
                    Label::Int(v) if v < 0 => Err(None),
                    Label::Int(v) => Ok(v),
                    Label::Text(_) => Err(Some(t.trim())),
                }
            };
            assert_eq!(space_token(t), want, "{t:?}");
        }
        // Random coordinates as writers print them.
        let mut s = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..20_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let v = f64::from_bits(s) % 1e6;
            for t in [
                format!("{v}"),
                format!("{v:.4}"),
                format!("{v:e}"),
                format!("{:.3}", v / 7.0),
            ] {
                assert_eq!(
                    number(&t).map(f64::to_bits),
                    t.parse::<f64>().ok().map(f64::to_bits),
                    "{t}"
                );
            }
        }
    }

    #[test]
    fn ascii_tokens_split_as_str_does() {
        for line in [
            "1 2 3",
            "  1\t2 \x0b3\x0c",
            "1,2, 3 ,",
            ",",
            "1;;2",
            " , 1 ,",
            "a\rb c",
        ] {
            for d in [Delim::Whitespace, Delim::Comma, Delim::Semicolon] {
                let t = line.trim_end();
                let fast: Vec<&str> = AsciiTokens {
                    s: t,
                    pos: 0,
                    delim: d,
                    done: false,
                }
                .collect();
                assert_eq!(fast, split(t, d), "{line:?} {d:?}");
            }
            assert_eq!(trim_ascii(line), line.trim(), "{line:?}");
        }
    }
}
