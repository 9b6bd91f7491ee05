//! A small reader for the numeric CSV files users supply (stiffness tables,
//! measured traces, transfer functions): a header row of column names, then
//! rows of numbers. Errors name the file, the line and the column.

use std::path::Path;

use crate::error::{Error, Result};
use crate::files::snippet;

/// A numeric CSV table: named columns of finite numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericCsv {
    /// Column names from the header row, trimmed.
    pub columns: Vec<String>,
    /// Rows of values, each as long as `columns`.
    pub rows: Vec<Vec<f64>>,
    /// 1-based line number of each row in the file.
    pub lines: Vec<usize>,
    /// 1-based line number of the header row.
    pub header_line: usize,
}

impl NumericCsv {
    /// Parse CSV text. `param` and `source` only name things in errors.
    /// Blank lines and lines starting with `#` are skipped.
    pub fn parse(text: &str, param: &str, source: &str) -> Result<Self> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (header_line, header) = lines
            .next()
            .ok_or_else(|| Error::file(param, source, "empty file (a header row is needed)"))?;
        let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
        let mut rows = Vec::new();
        let mut numbers = Vec::new();
        for (line_no, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != columns.len() {
                return Err(Error::file(
                    param,
                    source,
                    format!(
                        "line {line_no}: {} fields, expected {} ({})",
                        cells.len(),
                        columns.len(),
                        snippet(&columns.join(","))
                    ),
                ));
            }
            let row = cells
                .iter()
                .zip(&columns)
                .map(|(cell, col)| match cell.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(Error::file(
                        param,
                        source,
                        format!(
                            "line {line_no}: column `{}`: `{}` is not a finite number",
                            snippet(col),
                            snippet(cell)
                        ),
                    )),
                })
                .collect::<Result<Vec<f64>>>()?;
            rows.push(row);
            numbers.push(line_no);
        }
        if rows.is_empty() {
            return Err(Error::file(param, source, "no data rows after the header"));
        }
        Ok(NumericCsv {
            columns,
            rows,
            lines: numbers,
            header_line,
        })
    }

    /// Read and parse a CSV file.
    pub fn read(path: &Path, param: &str) -> Result<Self> {
        let shown = path.display().to_string();
        let text = crate::files::read_text(path, crate::files::MAX_TEXT_BYTES)
            .map_err(|e| Error::file(param, &shown, e))?;
        Self::parse(&text, param, &shown)
    }

    /// Index of a column by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// Index of a column that must be present.
    pub fn require(&self, name: &str, param: &str, source: &str) -> Result<usize> {
        self.column(name).ok_or_else(|| {
            Error::file(
                param,
                source,
                format!(
                    "line {}: missing column `{name}` (columns: {})",
                    self.header_line,
                    snippet(&self.columns.join(","))
                ),
            )
        })
    }
}
