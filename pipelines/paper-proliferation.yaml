# The paper's proliferating sweep (Methods L131; Tables S4-S6): 6 x 6 x 6 adhesion values
# (low adhesion excluded, as the paper), 3 replicates = 648 simulations, contact-inhibited
# proliferation with an 80,000-step cycle (L129; L219's "e.g. 50,000" is the other reading:
# set simulate.proliferation.cycle_steps to use it).
name: paper-proliferation
seed: 20240602
sweep:
  j_bb: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  replicates: 3
simulate:
  n_cells: 200
  fractions: [0.6, 0.4]
  half_width: 20
  steps: 5000000
  snapshot_every: 50000
  proliferation:
    cycle_steps: 80000
    max_neighbours: 4     # divides iff fewer than 4 neighbours within 1.5 (Methods L129)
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
