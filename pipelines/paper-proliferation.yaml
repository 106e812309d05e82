# The paper's proliferating sweep (Methods L131; Tables S4-S6): 6 x 6 x 6 adhesion values
# (low adhesion excluded, as the paper), 3 replicates = 648 simulations, contact-inhibited
# proliferation with an 80,000-step cycle (L129; L219's "e.g. 50,000" is the other reading:
# set simulate.proliferation.cycle_steps to use it). In the authors' box, as the default pipeline
# and paper-reference-box.yaml (the README says why). N = 200 at the start: the paper says these
# runs were "otherwise performed consistently with the previous scenario, starting with a 60:40
# ratio" (L219), and the previous scenario is N = 200 (L176). The authors' repository has no
# script for this sweep: their Differential Adhesion model carries the division code switched
# off (`coculture_model.m`: toggle_cell_cycle = "off" L56; cell_cycle_duration = 80000 L46,
# contact_inhibition_threshold = 4 L48), and their only proliferating script, the 8-point
# proliferation-rate study, starts from num_particles = 100 (proliferation-rate.yaml).
# Measured 2026-12-22 at J_BO = 0.25 (docs/results.md): the 36 runs with sequential division
# took 275 s of wall each on average, two at a time on 2 cores (200 → 219-505 cells), so the
# 648 runs ≈ 25 h on 2 cores (synchronous division, larger populations: 346 s, ≈ 31 h); one run
# at J = 0.13 for every pair took 164 s of CPU at L = 10 (→ 230 cells), 144 s at L = 20 (→ 664).
# Measured again 2026-12-24 on an idle machine, four slices: 64-107 s of wall each by slice (mean
# 83 s), so ≈ 7.5 h for the 648.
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
