//! A table of results: named columns of typed values, as a CSV file holds them and the Python
//! package hands them out. A file is its table written, so the two cannot disagree.

/// One column of a [`Table`], aligned with the others.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Real numbers, written in exponent form with 11 significant digits.
    Numbers(Vec<f64>),
    /// Real numbers some rows lack (a value without Poincaré points, a multiplier an orbit
    /// does not have): an empty field in CSV, NaN in NumPy.
    Gaps(Vec<Option<f64>>),
    /// Counts and indices, written as integers.
    Integers(Vec<i64>),
    /// Yes or no, written `true` / `false`.
    Flags(Vec<bool>),
    /// Words (a direction, a contact regime, a special point's name; empty for none).
    Words(Vec<String>),
}

impl Column {
    /// Number of rows.
    #[must_use]
    pub fn len(&self) -> usize {
        match self {
            Self::Numbers(v) => v.len(),
            Self::Gaps(v) => v.len(),
            Self::Integers(v) => v.len(),
            Self::Flags(v) => v.len(),
            Self::Words(v) => v.len(),
        }
    }

    /// Whether the column has no rows.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Appends row `k` as a CSV field to `line`, its number written by `number`.
    fn write_field(&self, k: usize, number: Number, line: &mut String) {
        match self {
            Self::Numbers(v) => number(line, v[k]),
            Self::Gaps(v) => v[k].into_iter().for_each(|x| number(line, x)),
            Self::Integers(v) => write_display(line, v[k]),
            Self::Flags(v) => write_display(line, v[k]),
            Self::Words(v) => line.push_str(&v[k]),
        }
    }
}

/// How a file writes a number: appended to its line.
type Number = fn(&mut String, f64);

fn write_display(line: &mut String, value: impl std::fmt::Display) {
    use std::fmt::Write;
    // Writing into a String cannot fail.
    let _ = write!(line, "{value}");
}

/// A number as every CSV file of geardyn writes it: exponent form, 11 significant digits.
#[must_use]
pub fn number(v: f64) -> String {
    let mut text = String::new();
    write_number(&mut text, v);
    text
}

fn write_number(line: &mut String, v: f64) {
    write_display(line, format_args!("{v:.10e}"));
}

fn write_short_number(line: &mut String, v: f64) {
    write_display(line, crate::schema::ShortNumber(v));
}

/// Rows a thread formats at a time when [`Table::write_shortest`] writes a table.
const ROWS_A_BLOCK: usize = 4096;

/// A table: column headers with units (e.g. `tau`, `y1g [b_c]`, `F1 [N]`) and the columns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// Column headers, with the unit in brackets where the column has one.
    pub headers: Vec<String>,
    /// The columns, each aligned with the others.
    pub columns: Vec<Column>,
}

impl Table {
    /// A table of real-valued columns.
    #[must_use]
    pub fn of_numbers(headers: Vec<String>, columns: Vec<Vec<f64>>) -> Self {
        Self {
            headers,
            columns: columns.into_iter().map(Column::Numbers).collect(),
        }
    }

    /// Number of rows.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    /// The table as CSV text: a header row, then a row per row, numbers with 11 significant
    /// digits ([`number`]).
    #[must_use]
    pub fn csv(&self) -> Vec<u8> {
        csv_rows(&self.headers, self.fields(write_number))
    }

    /// The table as CSV streamed to `out`, numbers in their shortest round-trip form (which
    /// reads back to the same value: the maps' files, which a resumed study reads back).
    /// Fields are written as they are, without quoting: words and headers have no commas.
    ///
    /// # Errors
    /// The writer's.
    pub fn write_shortest(&self, out: &mut dyn std::io::Write) -> std::io::Result<()> {
        use rayon::prelude::*;
        writeln!(out, "{}", self.headers.join(","))?;
        // The rows formatted a block at a time on every core (a 400 x 400 basin picture's
        // 160 000 rows took 50 ms on one, the other idle), written in order.
        let rows = self.rows();
        let blocks: Vec<String> = (0..rows.div_ceil(ROWS_A_BLOCK))
            .into_par_iter()
            .map(|b| self.shortest_rows(b * ROWS_A_BLOCK..rows.min((b + 1) * ROWS_A_BLOCK)))
            .collect();
        for block in blocks {
            out.write_all(block.as_bytes())?;
        }
        Ok(())
    }

    /// `rows` as CSV lines, numbers in their shortest round-trip form.
    fn shortest_rows(&self, rows: std::ops::Range<usize>) -> String {
        let mut text = String::new();
        for k in rows {
            for (j, column) in self.columns.iter().enumerate() {
                if j > 0 {
                    text.push(',');
                }
                column.write_field(k, write_short_number, &mut text);
            }
            text.push('\n');
        }
        text
    }

    /// The rows as fields, numbers written by `number`.
    fn fields(&self, number: Number) -> impl Iterator<Item = Vec<String>> + '_ {
        (0..self.rows()).map(move |k| {
            self.columns
                .iter()
                .map(|c| {
                    let mut field = String::new();
                    c.write_field(k, number, &mut field);
                    field
                })
                .collect()
        })
    }
}

/// A CSV table as text: a header row, then rows of fields.
#[must_use]
pub fn csv_rows(headers: &[String], rows: impl Iterator<Item = Vec<String>>) -> Vec<u8> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    // Writing into a Vec cannot fail.
    let _ = writer.write_record(headers);
    for row in rows {
        let _ = writer.write_record(row);
    }
    writer.into_inner().unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_of_column_writes_its_fields_in_both_number_forms() {
        let table = Table {
            headers: vec![
                "x [m]".into(),
                "gap".into(),
                "n".into(),
                "ok".into(),
                "w".into(),
            ],
            columns: vec![
                Column::Numbers(vec![1.5, -2e-7]),
                Column::Gaps(vec![None, Some(0.25)]),
                Column::Integers(vec![0, 12]),
                Column::Flags(vec![true, false]),
                Column::Words(vec!["up".into(), String::new()]),
            ],
        };
        assert_eq!(table.rows(), 2);
        assert_eq!(
            String::from_utf8(table.csv()).expect("utf-8"),
            "x [m],gap,n,ok,w\n\
             1.5000000000e0,,0,true,up\n\
             -2.0000000000e-7,2.5000000000e-1,12,false,\n"
        );
        let mut shortest = Vec::new();
        table.write_shortest(&mut shortest).expect("a Vec takes it");
        assert_eq!(
            String::from_utf8(shortest).expect("utf-8"),
            "x [m],gap,n,ok,w\n\
             1.5,,0,true,up\n\
             -2e-7,0.25,12,false,\n"
        );
    }

    /// Rows formatted in blocks on several threads come out whole and in order.
    #[test]
    fn a_table_of_many_blocks_writes_its_rows_in_order() {
        let rows = 2 * ROWS_A_BLOCK + 3;
        let table = Table {
            headers: vec!["k".into(), "half".into()],
            columns: vec![
                Column::Integers((0..rows as i64).collect()),
                Column::Numbers((0..rows).map(|k| k as f64 / 2.0).collect()),
            ],
        };
        let mut text = Vec::new();
        table.write_shortest(&mut text).expect("a Vec takes it");
        let text = String::from_utf8(text).expect("utf-8");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), rows + 1);
        for (k, line) in lines[1..].iter().enumerate() {
            assert_eq!(*line, format!("{k},{}", k as f64 / 2.0));
        }
    }
}
