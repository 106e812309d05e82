# J_BO = 0.05 and 0.13, replicate 0, in the paper's stated box (L = 20): the annotator's two
# calibration slices with vii, x and xi claims (docs/results.md, section 13). A cut of
# box-L20.yaml (so of paper-constant-1rep.yaml): running it first recomputes nothing later.
name: L20-jbo005-jbo013
seed: 20240601
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.05, 0.13]
  replicates: 1
simulate:
  n_cells: 200
  fractions: [0.6, 0.4]
  half_width: 20
  steps: 5000000
  snapshot_every: 50000
analysis:
  reductions:
    - method: none
