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

    /// Row `k` as a CSV field, its number written by `number`.
    fn field(&self, k: usize, number: fn(f64) -> String) -> String {
        match self {
            Self::Numbers(v) => number(v[k]),
            Self::Gaps(v) => v[k].map(number).unwrap_or_default(),
            Self::Integers(v) => v[k].to_string(),
            Self::Flags(v) => v[k].to_string(),
            Self::Words(v) => v[k].clone(),
        }
    }
}

/// A number as every CSV file of geardyn writes it: exponent form, 11 significant digits.
#[must_use]
pub fn number(v: f64) -> String {
    format!("{v:.10e}")
}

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
        csv_rows(&self.headers, self.fields(number))
    }

    /// The table as CSV streamed to `out`, numbers in their shortest round-trip form (which
    /// reads back to the same value: the maps' files, which a resumed study reads back).
    /// Fields are written as they are, without quoting: words and headers have no commas.
    ///
    /// # Errors
    /// The writer's.
    pub fn write_shortest(&self, out: &mut dyn std::io::Write) -> std::io::Result<()> {
        writeln!(out, "{}", self.headers.join(","))?;
        for row in self.fields(crate::schema::short_number) {
            writeln!(out, "{}", row.join(","))?;
        }
        Ok(())
    }

    /// The rows as fields, numbers written by `number`.
    fn fields(&self, number: fn(f64) -> String) -> impl Iterator<Item = Vec<String>> + '_ {
        (0..self.rows()).map(move |k| self.columns.iter().map(|c| c.field(k, number)).collect())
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
    fn every_kind_of_column_writes_its_fields() {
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
    }
}
