//! A table built row by row: named, typed, nullable columns with a unit each.

use std::collections::HashMap;
use std::sync::Arc;

use arrow_array::{
    ArrayRef, Float64Array, Int64Array, RecordBatch, StringArray, TimestampNanosecondArray,
    UInt32Array,
};
use arrow_schema::{DataType, Field, Schema, TimeUnit};

/// The values of one column.
enum Values {
    F64(Vec<Option<f64>>),
    I64(Vec<Option<i64>>),
    U32(Vec<Option<u32>>),
    Text(Vec<Option<String>>),
    /// ns since the Unix epoch, UTC.
    Time(Vec<Option<i64>>),
}

struct Column {
    name: String,
    /// Unit as the parameter registry spells it (`-` for none).
    unit: &'static str,
    values: Values,
}

/// Columns in the order of their first value; every row gives every column.
#[derive(Default)]
pub(crate) struct Table {
    columns: Vec<Column>,
}

impl Table {
    fn column(&mut self, name: &str, unit: &'static str, empty: fn() -> Values) -> &mut Values {
        let i = match self.columns.iter().position(|c| c.name == name) {
            Some(i) => i,
            None => {
                self.columns.push(Column {
                    name: name.to_string(),
                    unit,
                    values: empty(),
                });
                self.columns.len() - 1
            }
        };
        &mut self.columns[i].values
    }

    /// A real number; NaN and ±∞ (no level, no excitation) are stored as null.
    pub fn f64(&mut self, name: &str, unit: &'static str, v: Option<f64>) {
        if let Values::F64(c) = self.column(name, unit, || Values::F64(Vec::new())) {
            c.push(v.filter(|x| x.is_finite()));
        }
    }

    pub fn i64(&mut self, name: &str, unit: &'static str, v: Option<i64>) {
        if let Values::I64(c) = self.column(name, unit, || Values::I64(Vec::new())) {
            c.push(v);
        }
    }

    pub fn u32(&mut self, name: &str, unit: &'static str, v: Option<u32>) {
        if let Values::U32(c) = self.column(name, unit, || Values::U32(Vec::new())) {
            c.push(v);
        }
    }

    pub fn text(&mut self, name: &str, v: Option<&str>) {
        if let Values::Text(c) = self.column(name, "-", || Values::Text(Vec::new())) {
            c.push(v.map(str::to_string));
        }
    }

    /// An instant, ns since the Unix epoch (a UTC timestamp column).
    pub fn time_ns(&mut self, name: &str, v: Option<i64>) {
        if let Values::Time(c) = self.column(name, "ns", || Values::Time(Vec::new())) {
            c.push(v);
        }
    }

    /// The Arrow record batch: each numeric field carries `unit` in its metadata.
    pub fn finish(self) -> Result<RecordBatch, arrow_schema::ArrowError> {
        let mut fields = Vec::new();
        let mut arrays: Vec<ArrayRef> = Vec::new();
        for c in self.columns {
            let text = matches!(c.values, Values::Text(_));
            let (ty, array): (DataType, ArrayRef) = match c.values {
                Values::F64(v) => (DataType::Float64, Arc::new(Float64Array::from(v))),
                Values::I64(v) => (DataType::Int64, Arc::new(Int64Array::from(v))),
                Values::U32(v) => (DataType::UInt32, Arc::new(UInt32Array::from(v))),
                Values::Text(v) => (DataType::Utf8, Arc::new(StringArray::from(v))),
                Values::Time(v) => (
                    DataType::Timestamp(TimeUnit::Nanosecond, Some("UTC".into())),
                    Arc::new(TimestampNanosecondArray::from(v).with_timezone("UTC")),
                ),
            };
            // Text has no unit; every number has one (`-` when dimensionless).
            let field = Field::new(c.name, ty, true);
            fields.push(if text {
                field
            } else {
                field.with_metadata(HashMap::from([("unit".to_string(), c.unit.to_string())]))
            });
            arrays.push(array);
        }
        RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays)
    }
}
