//! Space adjacency: the thesis's matrix (Table 3.3) as CSV, or JSON pairs.
//!
//! CSV: a header row of space labels (its first cell is a caption such as `Rooms`), then one row
//! per space beginning with its label; `1` (any non-zero number) marks adjacency. Labels may be
//! numbers (`9`) or names (`Room 1`). Separators: comma, semicolon or tab. JSON: `[[9, 14], ...]`
//! or `{"pairs": [[9, 14], ...]}`.

use crate::CloudError;
use spacewise_model::Label;
use std::collections::BTreeSet;
use std::path::Path;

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
    let text = std::fs::read_to_string(path).map_err(|e| CloudError::Open {
        path: path.to_path_buf(),
        source: e,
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
    for (k, p) in list.iter().enumerate() {
        let pair = p
            .as_array()
            .filter(|a| a.len() == 2)
            .and_then(|a| Some((label_of_json(&a[0])?, label_of_json(&a[1])?)))
            .ok_or_else(|| fmt(format!("pair {} is not [label, label]: {p}", k + 1)))?;
        adj.add(pair.0, pair.1);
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
    let mut m = vec![vec![false; n]; n];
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
        let i = cols.iter().position(|l| *l == label).ok_or_else(|| {
            err(format!(
                "row label {label:?} is not among the column labels"
            ))
        })?;
        if seen[i] {
            return Err(err(format!("space {label} has two rows")));
        }
        seen[i] = true;
        count += 1;
        for (j, v) in c[1..].iter().enumerate() {
            let x: f64 = v.parse().map_err(|_| {
                err(format!(
                    "entry {v:?} for {label} / {} is not 0 or 1",
                    cols[j]
                ))
            })?;
            m[i][j] = x != 0.0;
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
    for i in 0..n {
        for j in (i + 1)..n {
            if m[i][j] != m[j][i] {
                adj.warnings.push(format!(
                    "{}: the matrix is not symmetric at {} / {}; treating them as adjacent",
                    path.display(),
                    cols[i],
                    cols[j]
                ));
            }
            if m[i][j] || m[j][i] {
                adj.pairs.insert((i, j));
            }
        }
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

    #[test]
    fn json_pairs() {
        let a = parse_json("[[9, 14], [\"Room 2\", 9], [9, 9]]", Path::new("a.json")).unwrap();
        assert_eq!(a.pairs.len(), 2);
        let a = parse_json("{\"pairs\": [[1, 2]]}", Path::new("a.json")).unwrap();
        assert_eq!(a.label_pairs(), vec![[Label::Int(1), Label::Int(2)]]);
    }
}
