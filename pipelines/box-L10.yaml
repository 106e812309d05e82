# The box experiment (docs/results.md, "Which box"): the four J_BO slices whose phases the
# paper's Results text pins down (J_BO = 0, 0.05, 0.13, 0.25), one replicate, in the box of the
# authors' code, [-10, 10]^2 (coculture_model.m: boxsize = 10; initial positions 1.6 from the
# edges). Its simulations are replicate 0 of paper-reference-box.yaml's.
name: box-L10
seed: 20240603
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.00, 0.05, 0.13, 0.25]
  replicates: 1
simulate:
  n_cells: 200
  fractions: [0.6, 0.4]
  half_width: 10
  edge_margin: 1.6
  steps: 5000000
  snapshot_every: 50000
analysis:
  reductions:
    - method: none
    - method: pca
