# The first two replicates of the paper's constant-population sweep (paper-constant.yaml): 8 x 8 x 8
# adhesion values x 2 replicates = 1,024 simulations of N = 200 cells, 5,000,000 steps each. Its
# simulations are exactly replicates 0 and 1 of paper-constant.yaml, and replicate 0 is
# paper-constant-1rep.yaml (seeds derive from the point and the replicate), so each preset reuses
# the simulations the smaller ones made.
name: paper-constant-2rep
seed: 20240601
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  replicates: 2
simulate:
  n_cells: 200
  fractions: [0.6, 0.4]
  half_width: 20        # the paper's box [-20, 20]^2 (its authors' code used 10: see paper-reference-box.yaml)
  steps: 5000000
  snapshot_every: 50000
analysis:
  reductions:
    - method: none
    - method: pca
    - method: umap
    - method: phate
    - method: autoencoder
