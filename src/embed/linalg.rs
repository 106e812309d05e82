//! Dense linear-algebra helpers shared by the methods, on faer in f64.
//!
//! Large inputs (1,536 × 60,600) are never copied whole into f64: Gram matrices are accumulated
//! over column chunks, which bounds the extra memory to one chunk.

use super::{EmbedError, Matrix};
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

/// Parallelism of the decompositions (eigen, SVD): sequential, because their blocked algorithms
/// may reduce in a thread-count-dependent order, which would make results depend on it.
pub(crate) const PAR: Par = Par::Seq;

/// Parallelism of plain matrix products: faer splits the output matrix among threads and keeps
/// each entry's sum in one order, so the result is bit-identical for any thread count (checked
/// by the determinism tests of every method, at 1 and 2 threads).
pub(crate) fn matmul_par() -> Par {
    Par::rayon(0)
}

/// Columns converted to f64 at a time when accumulating Gram matrices (1,536 rows × 2,048 cols
/// ≈ 25 MB per chunk).
pub(crate) const CHUNK_COLS: usize = 2048;

/// Mean of every column, accumulated in f64.
pub(crate) fn column_means(x: &Matrix) -> Vec<f64> {
    let mut means = vec![0.0f64; x.cols];
    for row in x.data.chunks(x.cols) {
        for (m, &v) in means.iter_mut().zip(row) {
            *m += v as f64;
        }
    }
    let n = x.rows as f64;
    means.iter_mut().for_each(|m| *m /= n);
    means
}

/// Columns `[start, end)` of `x - means` as an f64 matrix (rows × (end - start)).
pub(crate) fn centred_columns(x: &Matrix, means: &[f64], start: usize, end: usize) -> Mat<f64> {
    Mat::from_fn(x.rows, end - start, |i, j| x.data[i * x.cols + start + j] as f64 - means[start + j])
}

/// `Xc Xc^T` (rows × rows) for `Xc = x - means`. Only the lower triangle is computed (half the
/// work of the 1,536 × 1,536 × 60,600 product that dominates PCA on wide data), then mirrored.
pub(crate) fn row_gram(x: &Matrix, means: &[f64]) -> Mat<f64> {
    use faer::linalg::matmul::triangular::{BlockStructure, matmul as triangular_matmul};
    let mut gram = Mat::<f64>::zeros(x.rows, x.rows);
    let mut start = 0;
    while start < x.cols {
        let end = (start + CHUNK_COLS).min(x.cols);
        let chunk = centred_columns(x, means, start, end);
        triangular_matmul(
            gram.as_mut(),
            BlockStructure::TriangularLower,
            Accum::Add,
            chunk.as_ref(),
            BlockStructure::Rectangular,
            chunk.transpose(),
            BlockStructure::Rectangular,
            1.0,
            matmul_par(),
        );
        start = end;
    }
    for j in 1..x.rows {
        for i in 0..j {
            gram[(i, j)] = gram[(j, i)];
        }
    }
    gram
}

/// `Xc^T Xc` (cols × cols) for `Xc = x - means`; used when there are fewer columns than rows.
pub(crate) fn col_gram(x: &Matrix, means: &[f64]) -> Mat<f64> {
    let xc = centred_columns(x, means, 0, x.cols);
    let mut gram = Mat::<f64>::zeros(x.cols, x.cols);
    matmul(gram.as_mut(), Accum::Replace, xc.transpose(), xc.as_ref(), 1.0, matmul_par());
    gram
}

/// `a * b`.
pub(crate) fn mul(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(a.nrows(), b.ncols());
    matmul(out.as_mut(), Accum::Replace, a, b, 1.0, matmul_par());
    out
}

/// Eigen-decomposition of a symmetric matrix: eigenvalues ascending, eigenvectors as columns.
pub(crate) fn sym_eigen(a: MatRef<'_, f64>, context: &'static str) -> Result<(Vec<f64>, Mat<f64>), EmbedError> {
    use faer::linalg::evd::{self, ComputeEigenvectors};
    let n = a.nrows();
    let mut vectors = Mat::<f64>::zeros(n, n);
    let mut values = Diag::<f64>::zeros(n);
    let scratch = evd::self_adjoint_evd_scratch::<f64>(n, ComputeEigenvectors::Yes, PAR, Default::default());
    evd::self_adjoint_evd(a, values.as_mut(), Some(vectors.as_mut()), PAR, MemStack::new(&mut MemBuffer::new(scratch)), Default::default())
        .map_err(|e| EmbedError::Decomposition { context, message: format!("{e:?}") })?;
    let values = (0..n).map(|i| values[i]).collect();
    Ok((values, vectors))
}

/// Singular values of a square or rectangular matrix, descending.
pub(crate) fn singular_values(a: MatRef<'_, f64>, context: &'static str) -> Result<Vec<f64>, EmbedError> {
    use faer::linalg::svd::{self, ComputeSvdVectors};
    let size = a.nrows().min(a.ncols());
    let mut values = Diag::<f64>::zeros(size);
    let scratch = svd::svd_scratch::<f64>(a.nrows(), a.ncols(), ComputeSvdVectors::No, ComputeSvdVectors::No, PAR, Default::default());
    svd::svd(a, values.as_mut(), None, None, PAR, MemStack::new(&mut MemBuffer::new(scratch)), Default::default())
        .map_err(|e| EmbedError::Decomposition { context, message: format!("{e:?}") })?;
    Ok((0..size).map(|i| values[i]).collect())
}

/// Squared Euclidean distances between all rows of `x` (rows × rows), from the centred Gram
/// matrix (centring first keeps the cancellation in `|a|² + |b|² - 2ab` small).
pub(crate) fn pairwise_sq_dists(x: &Matrix) -> Mat<f64> {
    let gram = row_gram(x, &column_means(x));
    sq_dists_from_gram(&gram)
}

/// Squared distances between the rows of a dense f64 matrix.
pub(crate) fn pairwise_sq_dists_mat(a: MatRef<'_, f64>) -> Mat<f64> {
    let gram = mul(a, a.transpose());
    sq_dists_from_gram(&gram)
}

fn sq_dists_from_gram(gram: &Mat<f64>) -> Mat<f64> {
    let n = gram.nrows();
    Mat::from_fn(n, n, |i, j| if i == j { 0.0 } else { (gram[(i, i)] + gram[(j, j)] - 2.0 * gram[(i, j)]).max(0.0) })
}

/// The `k` nearest neighbours of every row by exact search, the row itself first (as
/// umap-learn's and sklearn's searches return it), then by distance, ties by index.
/// Returns (indices, distances), each rows × k row-major; distances are Euclidean (not squared).
pub(crate) fn knn(sq_dists: &Mat<f64>, k: usize) -> (Vec<usize>, Vec<f64>) {
    let n = sq_dists.nrows();
    let mut indices = Vec::with_capacity(n * k);
    let mut dists = Vec::with_capacity(n * k);
    let mut order: Vec<usize> = Vec::with_capacity(n);
    for i in 0..n {
        order.clear();
        order.extend((0..n).filter(|&j| j != i));
        let key = |j: &usize| sq_dists[(i, *j)];
        let take = (k - 1).min(order.len());
        if take < order.len() {
            order.select_nth_unstable_by(take, |a, b| key(a).total_cmp(&key(b)).then(a.cmp(b)));
        }
        order.truncate(take);
        order.sort_by(|a, b| key(a).total_cmp(&key(b)).then(a.cmp(b)));
        indices.push(i);
        dists.push(0.0);
        for &j in &order {
            indices.push(j);
            dists.push(key(&j).sqrt());
        }
    }
    (indices, dists)
}

/// The orthonormal factor `Q` (m × n, m ≥ n) of the thin QR decomposition of `a`, by faer's
/// blocked Householder QR, run sequentially (see [`PAR`]).
pub(crate) fn thin_q(mut a: Mat<f64>) -> Mat<f64> {
    use faer::linalg::householder;
    use faer::linalg::qr::no_pivoting::factor;
    let (m, n) = a.shape();
    debug_assert!(m >= n, "thin_q needs at least as many rows as columns");
    let block_size = factor::recommended_block_size::<f64>(m, n);
    let mut coeffs = Mat::<f64>::zeros(block_size, n);
    let scratch = factor::qr_in_place_scratch::<f64>(m, n, block_size, PAR, Default::default());
    factor::qr_in_place(a.as_mut(), coeffs.as_mut(), PAR, MemStack::new(&mut MemBuffer::new(scratch)), Default::default());
    // The Householder basis is the unit lower-trapezoidal part of the factored matrix.
    for j in 0..n {
        for i in 0..j {
            a[(i, j)] = 0.0;
        }
        a[(j, j)] = 1.0;
    }
    let mut q = Mat::<f64>::identity(m, n);
    let scratch = householder::apply_block_householder_sequence_on_the_left_in_place_scratch::<f64>(m, block_size, n);
    householder::apply_block_householder_sequence_on_the_left_in_place_with_conj(
        a.as_ref(),
        coeffs.as_ref(),
        faer::Conj::No,
        q.as_mut(),
        PAR,
        MemStack::new(&mut MemBuffer::new(scratch)),
    );
    q
}

/// A thin SVD: (U m × k, singular values descending, V n × k), k = min(m, n).
pub(crate) type ThinSvd = (Mat<f64>, Vec<f64>, Mat<f64>);

/// Thin SVD `a = U diag(s) V^T` of an m × n matrix.
pub(crate) fn thin_svd(a: MatRef<'_, f64>, context: &'static str) -> Result<ThinSvd, EmbedError> {
    use faer::linalg::svd::{self, ComputeSvdVectors};
    let (m, n) = a.shape();
    let size = m.min(n);
    let mut u = Mat::<f64>::zeros(m, size);
    let mut v = Mat::<f64>::zeros(n, size);
    let mut values = Diag::<f64>::zeros(size);
    let scratch = svd::svd_scratch::<f64>(m, n, ComputeSvdVectors::Thin, ComputeSvdVectors::Thin, PAR, Default::default());
    svd::svd(a, values.as_mut(), Some(u.as_mut()), Some(v.as_mut()), PAR, MemStack::new(&mut MemBuffer::new(scratch)), Default::default())
        .map_err(|e| EmbedError::Decomposition { context, message: format!("{e:?}") })?;
    Ok((u, (0..size).map(|i| values[i]).collect(), v))
}
