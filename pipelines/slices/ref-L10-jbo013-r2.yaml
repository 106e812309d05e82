# J_BO = 0.13, replicates 0 and 1 (docs/results.md, section 13: replicate 1 is held out).
# A cut of paper-reference-box.yaml (the authors' box, L = 10): its simulations are that
# preset's, so running this one first and the whole preset later recomputes nothing.
name: ref-L10-jbo013-r2
seed: 20240603
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.13]
  replicates: 2
simulate:
  half_width: 10
  edge_margin: 1.6
  steps: 5000000
  snapshot_every: 50000
analysis:
  reductions:
    - method: none
