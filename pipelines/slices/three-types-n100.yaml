# N = 100: the three-type study's smaller population, all four J_BO slices clustered together,
# as three-types.yaml's `group_by: n_cells` clusters that half (docs/results.md, "Three cell
# types"). A cut of three-types.yaml: its simulations are that preset's.
name: three-types-n100
seed: 20240606
cell_types: [blue, orange, green]
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.00, 0.05, 0.13, 0.25]
  n_cells: [100]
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
