# The proliferating sweep's J_BO = 0.13 and 0.25 slices together, replicate 0 (72
# simulations): the two slices the paper's text pins down most, clustered together as the
# paper clusters its whole sweep (one Ward tree, k = the phases claimed on both). A cut of
# paper-proliferation.yaml; its simulations are proliferation-jbo013.yaml's and
# proliferation-jbo025.yaml's.
name: proliferation-jbo013-025
seed: 20240602
sweep:
  j_bb: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.13, 0.25]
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
