//! Points packed so that eight dot products or squared distances run side by side and
//! vectorise, each still summed in coordinate order (bit-identical to the plain loop). Written
//! here because the exactness the Ward and SVM reference checks need (scipy's and libsvm's
//! summation order) rules out a BLAS.

/// Number of rows whose sums run side by side.
pub(crate) const LANES: usize = 8;

/// Rows in blocks of [`LANES`], coordinate-major inside a block
/// (`values[(block * dimension + k) * LANES + lane]`), the last block padded with 0,
/// so that [`LANES`] dot products or distances run side by side and vectorise.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LanePacked {
    pub(crate) blocks: usize,
    dimension: usize,
    values: Vec<f64>,
}

impl LanePacked {
    pub(crate) fn new(rows: &[Vec<f64>]) -> Self {
        let dimension = rows[0].len();
        let blocks = rows.len().div_ceil(LANES);
        let mut values = vec![0.0; blocks * dimension * LANES];
        for (j, row) in rows.iter().enumerate() {
            let (block, lane) = (j / LANES, j % LANES);
            for (k, &value) in row.iter().enumerate() {
                values[(block * dimension + k) * LANES + lane] = value;
            }
        }
        Self { blocks, dimension, values }
    }

    /// `dot(anchor, row)` for the rows of `block`, each summed sequentially
    /// (bit-identical to [`dot`], libsvm's order).
    #[inline]
    pub(crate) fn dots(&self, anchor: &[f64], block: usize) -> [f64; LANES] {
        let start = block * self.dimension * LANES;
        let (columns, _) = self.values[start..start + self.dimension * LANES].as_chunks::<LANES>();
        let mut sums = [0.0; LANES];
        for (column, &a) in columns.iter().zip(anchor) {
            for lane in 0..LANES {
                sums[lane] += a * column[lane];
            }
        }
        sums
    }

    /// `Σₖ (anchor[k] − row[k])²` for the rows of `block`, each summed sequentially.
    #[inline]
    pub(crate) fn squared_distances(&self, anchor: &[f64], block: usize) -> [f64; LANES] {
        let start = block * self.dimension * LANES;
        let (columns, _) = self.values[start..start + self.dimension * LANES].as_chunks::<LANES>();
        let mut sums = [0.0; LANES];
        for (column, &a) in columns.iter().zip(anchor) {
            for lane in 0..LANES {
                let difference = a - column[lane];
                sums[lane] += difference * difference;
            }
        }
        sums
    }
}
