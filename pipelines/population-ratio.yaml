# The authors' cell-type ratio study (the paper: a larger fraction acts like a stronger homotypic
# adhesion), as their scripts ran it: github dbhaskar92/Coculture-ABM-Model, `Parameter Sweeps/
# Population Ratio/parameter_sweep_ratios.py` (the 8 adhesion points, the ratios, N) and
# `coculture_model.m` in the same folder (box; proliferation off). One run per condition, as
# theirs (40 simulations); raise `replicates` to grow it without recomputing.
name: population-ratio
seed: 20240605
sweep:
  # The same 8 points as the proliferation-rate study (script L35), [[J_BB, J_BO], [J_BO, J_OO]].
  adhesion:
    - [[0.00, 0.00], [0.00, 0.00]]   # 1
    - [[0.13, 0.00], [0.00, 0.00]]   # 5
    - [[0.09, 0.13], [0.13, 0.00]]   # 36
    - [[0.05, 0.17], [0.17, 0.05]]   # 171
    - [[0.13, 0.00], [0.00, 0.09]]   # 197
    - [[0.17, 0.21], [0.21, 0.17]]   # 374
    - [[0.09, 0.21], [0.21, 0.25]]   # 500
    - [[0.25, 0.25], [0.25, 0.25]]   # 512
  # pop_ratios = [0.1, 0.25, 0.5, 0.75, 0.9] (L37) are the orange ("red", RR = OO_adh) share
  # (cell_population_prop = [p_ratio, 1 - p_ratio], red first, L54); here [blue, orange].
  fractions:
    - [0.9, 0.1]
    - [0.75, 0.25]
    - [0.5, 0.5]
    - [0.25, 0.75]
    - [0.1, 0.9]
  replicates: 1
simulate:
  n_cells: 200            # num_particles = 200 (L38)
  half_width: 10          # boxsize = 10 (coculture_model.m L34)
  edge_margin: 1.6
  steps: 5000000
  snapshot_every: 50000
labels:
  source: phases          # the paper's claims do not cover these runs: the annotator names them
analysis:
  svm: null               # 40 runs, one per condition: too few per phase for 5 folds
