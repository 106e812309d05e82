# The proliferating sweep's J_BO = 0.05 slice, replicate 0 (36 simulations): 10 points claimed
# once (v 5, xiv 5; the text's other 2 claims fall on (0.05, 0.05), claimed v and xv). A cut of
# paper-proliferation.yaml (its simulations are that preset's), in the preset's image variant
# (per-image max normalisation).
name: proliferation-jbo005
seed: 20240602
sweep:
  j_bb: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.05]
  replicates: 1
simulate:
  n_cells: 200
  fractions: [0.6, 0.4]
  half_width: 10
  edge_margin: 1.6
  steps: 5000000
  snapshot_every: 50000
  proliferation:
    cycle_steps: 80000
    max_neighbours: 4
    division_order: sequential
labels:
  population: proliferating
images:
  normalise_max: true
analysis:
  reductions:
    - method: none
    - method: pca
    - method: umap
    - method: phate
    - method: autoencoder
