//! The one table every reader produces: `fields × N` numbers, stored record by record.

use nalgebra::Vector3;
use serde::Serialize;
use ts_rs::TS;

/// A `fields × records` matrix of samples, record-major: record `k` is
/// `values[k * fields .. (k + 1) * fields]`, the same layout as a column of MATLAB's
/// `px4_read_binary_file` output.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Samples {
    /// Numbers per record (3 for a magnetometer log, 6 for the accelerometer log).
    pub fields: usize,
    /// All values, record after record.
    pub values: Vec<f64>,
    /// Microseconds since boot per record, when the format carries them.
    pub timestamps_us: Option<Vec<u64>>,
}

impl Samples {
    /// An empty table with `fields` numbers per record.
    pub fn new(fields: usize) -> Self {
        Samples { fields, values: Vec::new(), timestamps_us: None }
    }

    /// A table from vectors (3 fields).
    pub fn from_vectors(vectors: &[Vector3<f64>]) -> Self {
        Samples {
            fields: 3,
            values: vectors.iter().flat_map(|v| [v.x, v.y, v.z]).collect(),
            timestamps_us: None,
        }
    }

    /// Number of records.
    pub fn len(&self) -> usize {
        self.values.len().checked_div(self.fields).unwrap_or(0)
    }

    /// True when there are no records.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Record `k`, or `None` past the end.
    pub fn record(&self, k: usize) -> Option<&[f64]> {
        self.values.get(k * self.fields..(k + 1) * self.fields)
    }

    /// Iterates over the records.
    pub fn records(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks_exact(self.fields.max(1))
    }

    /// Fields `first..first + 3` of every record as vectors; empty if the table is too narrow.
    pub fn vectors(&self, first: usize) -> Vec<Vector3<f64>> {
        if first + 3 > self.fields {
            return Vec::new();
        }
        self.records().map(|r| Vector3::new(r[first], r[first + 1], r[first + 2])).collect()
    }

    /// The sample rate from the timestamps' median step over the first 10,000 records (Hz);
    /// `None` without timestamps or with no positive step.
    pub fn rate_hz(&self) -> Option<f64> {
        let t = self.timestamps_us.as_deref()?;
        let mut steps: Vec<u64> = t.windows(2).take(10_000).map(|w| w[1].saturating_sub(w[0])).collect();
        steps.sort_unstable();
        steps.get(steps.len() / 2).filter(|&&m| m > 0).map(|&median| 1e6 / median as f64)
    }

    /// Row `field` (0-based) across all records, as MATLAB's `data(field + 1, :)`.
    pub fn row(&self, field: usize) -> Vec<f64> {
        self.records().filter_map(|r| r.get(field).copied()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn records_and_rows_follow_the_matlab_layout() {
        let s = Samples { fields: 3, values: vec![1., 2., 3., 4., 5., 6.], timestamps_us: None };
        assert_eq!(s.len(), 2);
        assert_eq!(s.record(1), Some(&[4., 5., 6.][..]));
        assert_eq!(s.row(1), vec![2., 5.]);
        assert_eq!(s.vectors(0)[1], Vector3::new(4., 5., 6.));
        assert!(s.vectors(1).is_empty());
        assert_eq!(Samples::new(0).len(), 0);
    }
}
