# The first replicate of the paper's proliferating sweep (paper-proliferation.yaml): 6 x 6 x 6
# adhesion values, 216 simulations. Its simulations and per-simulation tasks are exactly
# replicate 0 of paper-proliferation.yaml (seeds derive from the point and the replicate), so the
# J_BO slices in pipelines/slices/ and the whole preset afterwards reuse them. The comments on
# the parameters are the whole preset's.
name: paper-proliferation-1rep
seed: 20240602
sweep:
  j_bb: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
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
    max_neighbours: 4     # divides iff fewer than 4 neighbours within 1.5 (Methods L129)
    division_order: sequential   # due cells one by one, each seeing the daughters before it: the authors' code (docs/results.md, "Division order")
labels:
  population: proliferating
images:
  normalise_max: true     # the paper's fix for proliferating runs (Results L257)
analysis:
  reductions:
    - method: none
    - method: pca
    - method: umap
    - method: phate
    - method: autoencoder
