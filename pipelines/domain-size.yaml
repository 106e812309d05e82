# The paper's domain-size check ("classification accuracy remains consistently high across
# different domain sizes", Results; its SI figure "Classification accuracy of persistence images
# at various domain sizes", panel A: constant population). The paper names neither the sizes nor
# the conditions, and the authors' repository has no script for it, so this preset takes the
# four J_BO slices whose phases the paper's Results text pins down (as box-L10.yaml) at N = 200
# in three boxes: the authors' [-10, 10]^2, the paper's stated [-20, 20]^2 and one between.
# Each box is embedded, clustered (cut at its own number of phases) and scored on its own
# (`analysis.group_by: half_width`); the report plots accuracy against the box per family.
# Seed and edge margin are box-L10.yaml's, so its 256 simulations are this preset's L = 10 box.
name: domain-size
seed: 20240603
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.00, 0.05, 0.13, 0.25]
  half_width: [10, 15, 20]
  replicates: 1
simulate:
  n_cells: 200
  fractions: [0.6, 0.4]
  edge_margin: 1.6
  steps: 5000000
  snapshot_every: 50000
analysis:
  reductions:
    - method: none
    - method: pca
  group_by: half_width
