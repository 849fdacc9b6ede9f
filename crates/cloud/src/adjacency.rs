//! Space adjacency: the thesis's matrix (Table 3.3) as CSV, or JSON pairs.
//!
//! CSV: a header row of space labels (its first cell is a caption such as `Rooms`), then one row
//! per space beginning with its label; `1` marks adjacency and `0` its absence (any other entry,
//! such as `nan`, `-1`, `0.5` or `2`, is an error naming its row and column). Labels may be
//! numbers (`9`) or names (`Room 1`). Separators: comma, semicolon or tab. JSON: `[[9, 14], ...]`
//! or `{"pairs": [[9, 14], ...]}`. Files over [`MAX_BYTES`] are refused, and the matrix is
//! kept as its pairs, so no header sizes an allocation.

use crate::CloudError;
use spacewise_model::Label;
use std::collections::{BTreeSet, HashMap};
use std::path::Path;

/// The largest adjacency file read (64 MiB: a matrix of some 5 000 spaces).
pub const MAX_BYTES: u64 = 64 << 20;

/// Adjacency between labelled spaces, symmetric, without self-pairs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Adjacency {
    pub labels: Vec<Label>,
    /// Index pairs into `labels`, `a < b`.
    pub pairs: BTreeSet<(usize, usize)>,
    /// What was odd but could be mended (asymmetric entries, ...).
    pub warnings: Vec<String>,
}

impl Adjacency {
    /// The pairs as labels.
    pub fn label_pairs(&self) -> Vec<[Label; 2]> {
        self.pairs
            .iter()
            .map(|(a, b)| [self.labels[*a].clone(), self.labels[*b].clone()])
            .collect()
    }

    fn index(&mut self, l: Label) -> usize {
        match self.labels.iter().position(|k| *k == l) {
            Some(i) => i,
            None => {
                self.labels.push(l);
                self.labels.len() - 1
            }
        }
    }

    /// Adds a pair (ignored when both ends are the same).
    pub fn add(&mut self, a: Label, b: Label) {
        let (i, j) = (self.index(a), self.index(b));
        if i != j {
            self.pairs.insert((i.min(j), i.max(j)));
        }
    }
}

/// Reads an adjacency file (CSV matrix or JSON pairs, by content).
pub fn read_path(path: &Path) -> Result<Adjacency, CloudError> {
    let len = crate::guard::file_len(path)?;
    if len > MAX_BYTES {
        return Err(CloudError::Format {
            path: path.to_path_buf(),
            message: format!(
                "the file has {len} bytes; an adjacency matrix or pair list has at most {MAX_BYTES}: is this the right file?"
            ),
        });
    }
    let bytes = std::fs::read(path).map_err(|e| CloudError::Open {
        path: path.to_path_buf(),
        source: e,
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        CloudError::Parse {
            path: path.to_path_buf(),
            line: bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1,
            message: "the line is not UTF-8 text: the file is damaged or binary".into(),
        }
    })?;
    if text.trim_start().starts_with('[') || text.trim_start().starts_with('{') {
        parse_json(&text, path)
    } else {
        parse_csv(&text, path)
    }
}

fn label_of_json(v: &serde_json::Value) -> Option<Label> {
    match v {
        serde_json::Value::Number(n) => n.as_i64().map(Label::Int),
        serde_json::Value::String(s) => Some(Label::parse(s)),
        _ => None,
    }
}

/// Parses JSON pairs.
pub fn parse_json(text: &str, path: &Path) -> Result<Adjacency, CloudError> {
    let fmt = |m: String| CloudError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    let v: serde_json::Value =
        serde_json::from_str(text).map_err(|e| fmt(format!("not valid JSON: {e}")))?;
    let list = match &v {
        serde_json::Value::Array(a) => a,
        serde_json::Value::Object(o) => o
            .get("pairs")
            .or_else(|| o.get("adjacency"))
            .and_then(|p| p.as_array())
            .ok_or_else(|| fmt("expected an array of pairs or {\"pairs\": [...]}".into()))?,
        _ => return Err(fmt("expected an array of pairs".into())),
    };
    let mut adj = Adjacency::default();
    let mut index: HashMap<Label, usize> = HashMap::new();
    for (k, p) in list.iter().enumerate() {
        let pair = p
            .as_array()
            .filter(|a| a.len() == 2)
            .and_then(|a| Some((label_of_json(&a[0])?, label_of_json(&a[1])?)))
            .ok_or_else(|| {
                let mut shown = p.to_string();
                if shown.len() > 80 {
                    let cut = (0..=80)
                        .rev()
                        .find(|&i| shown.is_char_boundary(i))
                        .unwrap_or(0);
                    shown.truncate(cut);
                    shown.push_str("...");
                }
                fmt(format!("pair {} is not [label, label]: {shown}", k + 1))
            })?;
        let mut at = |l: Label| {
            *index.entry(l.clone()).or_insert_with(|| {
                adj.labels.push(l);
                adj.labels.len() - 1
            })
        };
        let (i, j) = (at(pair.0), at(pair.1));
        if i != j {
            adj.pairs.insert((i.min(j), i.max(j)));
        }
    }
    Ok(adj)
}

/// Parses a CSV matrix.
pub fn parse_csv(text: &str, path: &Path) -> Result<Adjacency, CloudError> {
    let mut rows = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (hline, header) = rows.next().ok_or_else(|| CloudError::Format {
        path: path.to_path_buf(),
        message: "the adjacency matrix is empty".into(),
    })?;
    let delim = if header.contains('\t') {
        '\t'
    } else if header.contains(';') {
        ';'
    } else {
        ','
    };
    let cells = |l: &str| -> Vec<String> {
        l.split(delim)
            .map(|c| c.trim().trim_matches('"').to_string())
            .collect()
    };
    let head = cells(header);
    if head.len() < 2 {
        return Err(CloudError::Parse {
            path: path.to_path_buf(),
            line: hline + 1,
            message: "the header row has no space labels (separate cells with , ; or tab)".into(),
        });
    }
    let cols: Vec<Label> = head[1..].iter().map(|c| Label::parse(c)).collect();
    let n = cols.len();
    let mut index: HashMap<&Label, usize> = HashMap::new();
    for (j, l) in cols.iter().enumerate() {
        if index.insert(l, j).is_some() {
            return Err(CloudError::Parse {
                path: path.to_path_buf(),
                line: hline + 1,
                message: format!("the header row names space \"{l}\" twice"),
            });
        }
    }
    // The matrix as its set of ones, so that a long header row allocates nothing.
    let mut ones: BTreeSet<(usize, usize)> = BTreeSet::new();
    let mut seen = vec![false; n];
    let mut count = 0;
    for (ln, line) in rows {
        let c = cells(line);
        let err = |message: String| CloudError::Parse {
            path: path.to_path_buf(),
            line: ln + 1,
            message,
        };
        if c.len() != n + 1 {
            return Err(err(format!(
                "the adjacency matrix is not square: this row has {} values for {n} column labels",
                c.len().saturating_sub(1)
            )));
        }
        let label = Label::parse(&c[0]);
        let i = *index.get(&label).ok_or_else(|| {
            err(format!(
                "row label \"{label}\" is not among the column labels"
            ))
        })?;
        if seen[i] {
            return Err(err(format!("space \"{label}\" has two rows")));
        }
        seen[i] = true;
        count += 1;
        for (j, v) in c[1..].iter().enumerate() {
            match v.parse::<f64>() {
                Ok(1.0) => {
                    ones.insert((i, j));
                }
                Ok(0.0) => {}
                _ => {
                    return Err(err(format!(
                        "entry {v:?} for \"{label}\" / \"{}\" is not 0 or 1",
                        cols[j]
                    )))
                }
            }
        }
    }
    if count != n {
        return Err(CloudError::NotSquare {
            path: path.to_path_buf(),
            rows: count,
            cols: n,
        });
    }
    let mut adj = Adjacency {
        labels: cols.clone(),
        ..Default::default()
    };
    for &(i, j) in &ones {
        if i == j {
            continue;
        }
        let (a, b) = (i.min(j), i.max(j));
        if !ones.contains(&(j, i)) {
            adj.warnings.push(format!(
                "{}: the matrix is not symmetric at {} / {}; treating them as adjacent",
                path.display(),
                cols[a],
                cols[b]
            ));
        }
        adj.pairs.insert((a, b));
    }
    Ok(adj)
}

/// Writes the matrix as CSV like the thesis's Table 3.3; labels are written through `name`
/// (e.g. `|l| format!("Room {l}")`).
pub fn write_csv<W: std::io::Write>(
    mut w: W,
    adj: &Adjacency,
    name: impl Fn(&Label) -> String,
) -> std::io::Result<()> {
    let names: Vec<String> = adj.labels.iter().map(&name).collect();
    writeln!(w, "Rooms,{}", names.join(","))?;
    for i in 0..names.len() {
        let row: Vec<&str> = (0..names.len())
            .map(|j| {
                if adj.pairs.contains(&(i.min(j), i.max(j))) {
                    "1"
                } else {
                    "0"
                }
            })
            .collect();
        writeln!(w, "{},{}", names[i], row.join(","))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const T33: &str = "Rooms,Room 1,Room 2,Room 3\nRoom 1,0,1,0\nRoom 2,1,0,1\nRoom 3,0,0,0\n";

    #[test]
    fn thesis_matrix_with_names_and_asymmetry() {
        let a = parse_csv(T33, Path::new("a.csv")).unwrap();
        assert_eq!(a.labels.len(), 3);
        assert_eq!(a.pairs.len(), 2);
        assert_eq!(a.warnings.len(), 1, "2/3 is only one way");
    }

    #[test]
    fn not_square_and_bad_entries() {
        let e = parse_csv("R,1,2\n1,0,1\n", Path::new("a.csv")).unwrap_err();
        assert!(
            matches!(
                e,
                CloudError::NotSquare {
                    rows: 1,
                    cols: 2,
                    ..
                }
            ),
            "{e}"
        );
        let e = parse_csv("R,1,2\n1,0,1\n2,1\n", Path::new("a.csv")).unwrap_err();
        assert!(e.to_string().contains("a.csv:3"), "{e}");
        let e = parse_csv("R;1;2\n1;0;x\n2;1;0\n", Path::new("a.csv")).unwrap_err();
        assert!(e.to_string().contains("\"x\""), "{e}");
    }

    /// Issue 14: cells `nan`, `-1`, `0.5` and `2` all counted as adjacent.
    #[test]
    fn cells_other_than_0_and_1_are_errors() {
        for cell in ["nan", "-1", "0.5", "2", "inf", ""] {
            let t = format!("R,1,2\n1,0,{cell}\n2,1,0\n");
            let e = parse_csv(&t, Path::new("a.csv")).unwrap_err();
            assert!(e.to_string().starts_with("a.csv:2: entry"), "{cell}: {e}");
        }
        let a = parse_csv("R,1,2\n1,0,1.0\n2,1,0\n", Path::new("a.csv")).unwrap();
        assert_eq!(a.pairs.len(), 1);
    }

    /// Issue 14: `row label Text("Room 1")` leaked Rust's debug formatting.
    #[test]
    fn labels_in_messages_are_written_as_given() {
        let e = parse_csv("R,Room 1\nRoom 2,0\n", Path::new("a.csv")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.csv:2: row label \"Room 2\" is not among the column labels"
        );
    }

    /// Issue 14: an n x n matrix was allocated from the header row before any row was read.
    #[test]
    fn a_huge_header_row_allocates_nothing() {
        let head: String = (0..200_000).map(|k| format!(",{k}")).collect();
        let e = parse_csv(&format!("R{head}\n0,1\n"), Path::new("a.csv")).unwrap_err();
        assert!(e.to_string().contains("not square"), "{e}");
    }

    #[test]
    fn json_pairs() {
        let a = parse_json("[[9, 14], [\"Room 2\", 9], [9, 9]]", Path::new("a.json")).unwrap();
        assert_eq!(a.pairs.len(), 2);
        let a = parse_json("{\"pairs\": [[1, 2]]}", Path::new("a.json")).unwrap();
        assert_eq!(a.label_pairs(), vec![[Label::Int(1), Label::Int(2)]]);
    }
}
