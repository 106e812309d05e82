# The baseline of three-types.yaml: the same points, seed and box with the green cells left
# out, blue and orange at 60 / 40 (the three-type 50 / 30 is 62.5 / 37.5 of blue and orange).
# What the third type costs is then measured at the same N and box, each population on its own
# as three-types.yaml groups them (docs/results.md, "Three cell types"). Its slices are
# pipelines/slices/two-types-*.yaml.
name: two-types
seed: 20240606
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.00, 0.05, 0.13, 0.25]
  n_cells: [100, 200]
  replicates: 1
simulate:
  fractions: [0.6, 0.4]
  half_width: 10
  edge_margin: 1.6
  steps: 5000000
  snapshot_every: 50000
labels:
  source: paper
analysis:
  families: [images]
  cell_types: [both]
  reductions:
    - method: none
    - method: pca
  group_by: n_cells
  scatter: {family: images, cell_types: both, feature: h0+h1}
