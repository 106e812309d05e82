# The three-type proliferating study's J_BO = 0.25 slice (36 simulations), the slice whose
# two-type phases the paper's text pins down most. A cut of three-types-proliferation.yaml: its
# simulations are that preset's, so running this one first and the whole preset later
# recomputes nothing.
name: three-types-proliferation-jbo025
seed: 20240606
cell_types: [blue, orange, green]
sweep:
  j_bb: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.25]
  replicates: 1
simulate:
  n_cells: 200
  fractions: [0.5, 0.3, 0.2]
  # Rows and columns blue, orange, green; the sweep sets the blue–orange block.
  adhesion: [[0.0, 0.0, 0.05], [0.0, 0.0, 0.05], [0.05, 0.05, 0.13]]
  half_width: 10
  edge_margin: 1.6
  steps: 5000000
  snapshot_every: 50000
  proliferation:
    cycle_steps: 80000
    max_neighbours: 4
    division_order: sequential
labels:
  source: paper
  population: proliferating
images:
  normalise_max: true
analysis:
  families: [images]
  cell_types: [blue+orange, blue+green, orange+green]
  reductions:
    - method: none
    - method: pca
  scatter: {family: images, cell_types: blue+orange, feature: h0+h1}
