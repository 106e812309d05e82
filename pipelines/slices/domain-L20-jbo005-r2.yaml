# J_BO = 0.05 in the paper's stated box (L = 20), replicates 0 and 1 of the domain-size study's
# seed (docs/results.md, section 12: replicate 1 is held out from the annotator's calibration).
# A cut of domain-size.yaml (its L = 20 box) grown to two replicates: its replicate 0 is that
# preset's, so running either first recomputes nothing.
name: domain-L20-jbo005-r2
seed: 20240603
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.05]
  half_width: [20]
  replicates: 2
simulate:
  n_cells: 200
  fractions: [0.6, 0.4]
  edge_margin: 1.6
  steps: 5000000
  snapshot_every: 50000
analysis:
  reductions:
    - method: none
