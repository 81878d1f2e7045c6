//! Plain-text tables and JSON helpers for the command line.

use serde::ser::{Serialize, SerializeMap, Serializer};
use serde_json::Value;

use crate::model::C64;

/// A number in at most 6 significant digits, plain where it reads well, else in e-notation.
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    let a = x.abs();
    if (1e-3..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    } else {
        format!("{x:.5e}")
    }
}

/// `[re, im]`.
pub fn complex_json(c: C64) -> Value {
    Value::Array(vec![Value::from(c.re), Value::from(c.im)])
}

/// A JSON object that keeps its keys in insertion order (DOF order reads better than sorted).
#[derive(Default)]
pub struct JsonMap(Vec<(String, Value)>);

impl JsonMap {
    pub fn push(&mut self, key: String, value: Value) {
        self.0.push((key, value));
    }

    /// As a value for `json!`; serde_json's own map would sort the keys, so this goes
    /// through a serializer that writes them in order into a raw JSON fragment.
    pub fn into_value(self) -> Value {
        serde_json::to_value(OrderedObject(self.0)).expect("plain data serializes")
    }
}

struct OrderedObject(Vec<(String, Value)>);

impl Serialize for OrderedObject {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

/// A left-aligned text table.
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    pub fn new(header: &[&str]) -> Table {
        Table::with_header(header.iter().map(|s| s.to_string()).collect())
    }

    pub fn with_header(header: Vec<String>) -> Table {
        Table {
            header,
            rows: Vec::new(),
        }
    }

    pub fn row(&mut self, row: Vec<String>) {
        self.rows.push(row);
    }

    pub fn render(&self) -> String {
        let columns = self.header.len();
        let mut widths = vec![0; columns];
        for row in std::iter::once(&self.header).chain(&self.rows) {
            for (w, cell) in widths.iter_mut().zip(row) {
                *w = (*w).max(cell.chars().count());
            }
        }
        let line = |row: &[String]| -> String {
            let cells: Vec<String> = row
                .iter()
                .zip(&widths)
                .map(|(cell, w)| format!("{cell}{}", " ".repeat(w - cell.chars().count())))
                .collect();
            cells.join("  ").trim_end().to_owned() + "\n"
        };
        let mut text = line(&self.header);
        text += &(widths
            .iter()
            .map(|w| "-".repeat(*w))
            .collect::<Vec<_>>()
            .join("  ")
            + "\n");
        for row in &self.rows {
            text += &line(row);
        }
        text
    }
}

/// A matrix with named rows and columns.
pub fn matrix_table(rows: &[String], columns: &[String], m: &nalgebra::DMatrix<f64>) -> String {
    let mut header = vec![String::new()];
    header.extend(columns.iter().cloned());
    let mut table = Table::with_header(header);
    for (i, name) in rows.iter().enumerate() {
        let mut row = vec![name.clone()];
        row.extend((0..m.ncols()).map(|j| fmt_num(m[(i, j)])));
        table.row(row);
    }
    table.render()
}
