//! Scanner stations: a CSV file with a header `x,y,z` and one station (the scanner's centre,
//! in the cloud's coordinates) per line, as registration tools export scan positions.
//!
//! Separators may be commas, semicolons, tabs or spaces; the header names the columns (any
//! order, `x`, `y`, `z` in any case; other columns are ignored).

use crate::CloudError;
use std::path::Path;

/// Reads a stations file.
pub fn read_path(path: &Path) -> Result<Vec<[f64; 3]>, CloudError> {
    let text = std::fs::read_to_string(path).map_err(|e| CloudError::Open {
        path: path.to_path_buf(),
        source: e,
    })?;
    parse(&text, path)
}

fn fields(line: &str) -> Vec<&str> {
    line.split([',', ';', '\t', ' '])
        .map(str::trim)
        .filter(|f| !f.is_empty())
        .collect()
}

/// Parses the text of a stations file; `path` names it in errors.
///
/// ```
/// use std::path::Path;
/// let s = spacewise_cloud::stations::parse("x,y,z\n1.5,2,1.6\n8;2.5;1.5\n", Path::new("s.csv")).unwrap();
/// assert_eq!(s, vec![[1.5, 2.0, 1.6], [8.0, 2.5, 1.5]]);
/// let e = spacewise_cloud::stations::parse("x,y,z\n1,2\n", Path::new("s.csv")).unwrap_err();
/// assert_eq!(e.to_string(), "s.csv:2: expected 3 numbers (x, y, z), found 2 fields");
/// ```
pub fn parse(text: &str, path: &Path) -> Result<Vec<[f64; 3]>, CloudError> {
    let err = |line: usize, message: String| CloudError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((h, header)) = lines.next() else {
        return Err(CloudError::Format {
            path: path.to_path_buf(),
            message: "no stations: expected a header x,y,z and one line per station".into(),
        });
    };
    let names: Vec<String> = fields(header)
        .iter()
        .map(|f| f.trim_matches('"').to_ascii_lowercase())
        .collect();
    let col = |n: &str| names.iter().position(|k| k == n);
    let (Some(ix), Some(iy), Some(iz)) = (col("x"), col("y"), col("z")) else {
        return Err(err(
            h + 1,
            format!("the header must name the columns x, y and z, not \"{header}\""),
        ));
    };
    let mut out = Vec::new();
    for (k, line) in lines {
        let f = fields(line);
        let need = ix.max(iy).max(iz) + 1;
        if f.len() < need {
            return Err(err(
                k + 1,
                format!(
                    "expected {need} numbers (x, y, z), found {} fields",
                    f.len()
                ),
            ));
        }
        let mut p = [0.0; 3];
        for (v, (i, name)) in p.iter_mut().zip([(ix, "x"), (iy, "y"), (iz, "z")]) {
            *v = f[i]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    err(
                        k + 1,
                        format!("{name} coordinate \"{}\" is not a finite number", f[i]),
                    )
                })?;
        }
        out.push(p);
    }
    Ok(out)
}

/// Writes stations as CSV with the header `x,y,z` (coordinates to 0.1 mm).
pub fn write_csv<W: std::io::Write>(mut w: W, stations: &[[f64; 3]]) -> std::io::Result<()> {
    writeln!(w, "x,y,z")?;
    for s in stations {
        writeln!(w, "{:.4},{:.4},{:.4}", s[0], s[1], s[2])?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_bad_files() {
        let mut out = Vec::new();
        write_csv(&mut out, &[[691_000.25, 5_334_000.5, 481.6]]).unwrap();
        let text = String::from_utf8(out).unwrap();
        let p = Path::new("s.csv");
        assert_eq!(
            parse(&text, p).unwrap(),
            vec![[691_000.25, 5_334_000.5, 481.6]]
        );
        assert!(
            parse("X Y Z name\n1 2 3 scan_1\n", p).is_ok(),
            "names and other columns"
        );
        assert!(parse("", p).is_err());
        let e = parse("a,b,c\n1,2,3\n", p).unwrap_err().to_string();
        assert!(e.starts_with("s.csv:1: the header"), "{e}");
        let e = parse("x,y,z\n1,2,nan\n", p).unwrap_err().to_string();
        assert_eq!(e, "s.csv:2: z coordinate \"nan\" is not a finite number");
    }
}
