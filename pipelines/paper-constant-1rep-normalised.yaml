# paper-constant-1rep.yaml with every feature block max-normalised per image before its
# reduction (the paper's fix for proliferating runs; here it evens out the H1 images, whose values
# are ~1e-5 next to H0's). Same simulations, so on a store that ran paper-constant-1rep only the
# analysis runs.
name: paper-constant-1rep-normalised
seed: 20240601
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  replicates: 1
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
  preprocess:
    normalise_max: true
