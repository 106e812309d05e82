# The default pipeline (the README's main job): the paper's model and analysis on one slice of
# its phase diagram, J_BO = 0 (phases i-iv: dispersed, blue clusters, orange clusters, sorted),
# 8 x 8 adhesion values, one replicate. The full sweeps are in pipelines/.
#
# Every key not given takes the paper's value; `celltopo plan --explain` shows what a change reruns.
seed: 20240601
sweep:
  j_bb: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.00, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.00]
  replicates: 1
simulate:
  n_cells: 200
  fractions: [0.6, 0.4]
  half_width: 20
  steps: 5000000
  snapshot_every: 50000

# Ground truth: the paper's phase map (built in; reference/paper_phase_claims.csv), which labels
# every point of this slice (phases i-iv).
labels:
  source: paper

# The experiment grid of Tables S1-S3: feature family x cell types x feature x reduction, each
# embedded (20 dims per block), Ward-clustered at the number of phases, and scored.
analysis:
  families: [images, curves, orderparams]
  cell_types: [both, blue, orange]
  reductions:
    - method: none
    - method: pca
    - method: umap
    - method: phate
  dims: 20
