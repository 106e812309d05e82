# The constant-population sweep in the box of the authors' reference code: L = 10 (density
# 0.5 cells per unit area instead of the paper's 0.125) and initial positions kept 1.6 from
# the edges.
name: paper-reference-box
seed: 20240603
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  replicates: 3
simulate:
  half_width: 10
  edge_margin: 1.6
  steps: 5000000
  snapshot_every: 50000
analysis:
  reductions:
    - method: none
    - method: pca
    - method: umap
    - method: phate
    - method: autoencoder
