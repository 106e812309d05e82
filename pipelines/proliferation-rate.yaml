# The authors' proliferation-rate study (SI, "qualitatively similar patterns" at other rates),
# as their scripts ran it: github dbhaskar92/Coculture-ABM-Model, `Parameter Sweeps/
# Proliferation Rate/parameter_sweep_proliferate.py` (the 8 adhesion points, the rates, N and
# the ratio) and `coculture_model.m` in the same folder (box, contact inhibition). One run per
# condition, as theirs (48 simulations); raise `replicates` to grow it without recomputing.
name: proliferation-rate
seed: 20240604
sweep:
  # sim_subset = [1, 5, 36, 171, 197, 374, 500, 512] (script L35) through idx2param/sim2idx
  # (L9-L31: sim = 1 + i + 8j + 64k, i = J_BB, j = J_BO, k = J_OO), as [[J_BB, J_BO], [J_BO, J_OO]].
  adhesion:
    - [[0.00, 0.00], [0.00, 0.00]]   # 1
    - [[0.13, 0.00], [0.00, 0.00]]   # 5
    - [[0.09, 0.13], [0.13, 0.00]]   # 36
    - [[0.05, 0.17], [0.17, 0.05]]   # 171
    - [[0.13, 0.00], [0.00, 0.09]]   # 197
    - [[0.17, 0.21], [0.21, 0.17]]   # 374
    - [[0.09, 0.21], [0.21, 0.25]]   # 500
    - [[0.25, 0.25], [0.25, 0.25]]   # 512
  # prolif_rates = [0.008, 0.012, 0.016, 0.032, 0.064, 0] x totT = 5,000,000 (L39-L40); 0 is
  # "off" (coculture_model.m L40-L46); 0.016 T = 80,000 is the paper's default.
  proliferation: [false, true]
  cycle_steps: [40000, 60000, 80000, 160000, 320000]
  replicates: 1
simulate:
  n_cells: 100            # num_particles = 100 (L43)
  fractions: [0.6, 0.4]   # pop_ratio = 0.4 is the orange ("red", RR = OO_adh) share (L42, L59)
  half_width: 10          # boxsize = 10 (coculture_model.m L34)
  edge_margin: 1.6
  steps: 5000000
  snapshot_every: 50000
  proliferation:
    max_neighbours: 4     # contact_inhibition_threshold = 4 (coculture_model.m L56)
labels:
  source: phases          # the paper's claims do not cover these runs: the annotator names them
  population: proliferating
images:
  normalise_max: true     # the paper's fix for proliferating runs (Results L257)
analysis:
  svm: null               # 48 runs, one per condition: too few per phase for 5 folds
