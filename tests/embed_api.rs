//! The shared API: method (de)serialisation, preprocessing, the `none` method.

use celltopo::embed::{EmbedError, Matrix, Method, PcaParams, Preprocess, UmapParams, embed, preprocess};

#[test]
fn method_serialises_with_a_tag_and_defaults() {
    let m: Method = serde_json::from_str(r#"{"method": "umap", "n_neighbors": 30}"#).unwrap();
    assert_eq!(m, Method::Umap(UmapParams { n_neighbors: 30, ..UmapParams::default() }));
    let m: Method = serde_json::from_str(r#"{"method": "pca"}"#).unwrap();
    assert_eq!(m, Method::Pca(PcaParams::default()));
    let m: Method = serde_json::from_str(r#"{"method": "none"}"#).unwrap();
    assert_eq!(m, Method::None {});
    // Serialised as before it refused stray keys, so task keys did not change.
    assert_eq!(serde_json::to_string(&Method::None {}).unwrap(), r#"{"method":"none"}"#);
    assert!(serde_json::from_str::<Method>(r#"{"method": "none", "dims": 3}"#).is_err());
    assert!(serde_json::from_str::<Method>(r#"{"method": "umap", "n_neighbours": 30}"#).is_err());
    assert!(serde_json::from_str::<Method>(r#"{"method": "tsne"}"#).is_err());
    let text = serde_json::to_string(&Method::Pca(PcaParams::default())).unwrap();
    assert_eq!(text, r#"{"method":"pca","whiten":false,"solver":"auto","n_oversamples":10,"n_iter":null}"#);
}

#[test]
fn preprocessing_by_hand() {
    let x = Matrix::new(2, 2, vec![1.0, 4.0, 0.0, 2.0]).unwrap();
    let p = preprocess(&x, &Preprocess { normalise_max: true, ..Default::default() }).unwrap();
    assert_eq!(p.data, vec![0.25, 1.0, 0.0, 1.0]);
    let p = preprocess(&x, &Preprocess { log1p: true, ..Default::default() }).unwrap();
    assert!((p.data[1] - 5.0f32.ln()).abs() < 1e-6);
    // Columns (1, 0) and (4, 2): means 0.5 and 3, population sds 0.5 and 1.
    let p = preprocess(&x, &Preprocess { standardise: true, ..Default::default() }).unwrap();
    assert_eq!(p.data, vec![1.0, 1.0, -1.0, -1.0]);
    let neg = Matrix::new(1, 2, vec![0.0, -1.0]).unwrap();
    assert!(matches!(preprocess(&neg, &Preprocess { log1p: true, ..Default::default() }), Err(EmbedError::Log1pDomain { row: 0, col: 1, .. })));
    let p: Preprocess = serde_json::from_str(r#"{"normalise_max": true}"#).unwrap();
    assert_eq!(p, Preprocess { normalise_max: true, log1p: false, standardise: false });
}

#[test]
fn none_returns_the_raw_features() {
    let x = Matrix::new(2, 3, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
    let e = embed(&x, &Method::None {}, 20, 0).unwrap();
    assert_eq!((e.rows, e.dims), (2, 3));
    assert_eq!(e.data, x.data);
}
