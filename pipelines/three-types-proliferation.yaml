# The paper's three-type study with proliferation (SI figures "Simulation snapshots showing
# self-organization in a heterogeneous population with three cell types ... with
# proliferation" and "Classification accuracy of persistence images computed from different
# pairs of cell types", panel B "at varying population size"). The paper gives neither the grid
# nor the population of these runs, and the authors' repository has no script for them, so:
# - the types, split and green's adhesions are three-types.yaml's (50 / 30 / 20 blue / orange /
#   green; J_GG = 0.13, J_BG = J_OG = 0.05; the choices and their reasons are there);
# - the proliferation, box, start (N = 200) and image variant are paper-proliferation.yaml's
#   (80,000-step cycle, contact inhibition at 4 neighbours, sequential division, per-image max
#   normalisation), on its 6 x 6 adhesion grid;
# - the blue–orange adhesions run over the four J_BO slices whose proliferating phases the
#   paper's text pins down (0.05, 0.09, 0.13, 0.25; as domain-size-proliferation.yaml), and the
#   ground truth is the paper's two-type proliferating phase of those adhesions.
# Its two-type baseline is those four slices of paper-proliferation-1rep.yaml (60:40, so the
# blue–orange share differs from this preset's 62.5:37.5; the three-type constant study has
# its own baseline, two-types.yaml). 144 simulations.
name: three-types-proliferation
seed: 20240606
cell_types: [blue, orange, green]
sweep:
  j_bb: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.05, 0.09, 0.13, 0.25]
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
