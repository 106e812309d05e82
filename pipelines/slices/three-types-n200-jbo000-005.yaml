# N = 200, J_BO = 0 and 0.05: the three-type study's two slices with the most claims, clustered
# together as the N = 100 half was (docs/results.md, "Three cell types"), so that the two
# populations compare. A cut of three-types.yaml: its simulations are that preset's, and
# three-types-n200-jbo000.yaml's are its J_BO = 0 half, so nothing is recomputed.
name: three-types-n200-jbo000-005
seed: 20240606
cell_types: [blue, orange, green]
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.00, 0.05]
  n_cells: [200]
  replicates: 1
simulate:
  fractions: [0.5, 0.3, 0.2]
  adhesion: [[0.0, 0.0, 0.05], [0.0, 0.0, 0.05], [0.05, 0.05, 0.13]]
  half_width: 10
  edge_margin: 1.6
  steps: 5000000
  snapshot_every: 50000
labels:
  source: paper
analysis:
  families: [images]
  cell_types: [blue+orange, blue+green, orange+green]
  reductions:
    - method: none
    - method: pca
  scatter: {family: images, cell_types: blue+orange, feature: h0+h1}
