# The paper's domain-size check with proliferation ("classification accuracy remains
# consistently high across different domain sizes, both for constant population size as well as
# with proliferation", Results; SI figures "Simulations at varying domain sizes with varying
# population size" and "Classification accuracy of persistence images at various domain sizes",
# panel B). As domain-size.yaml: the paper names neither the sizes nor the conditions and the
# authors' repository has no script for it, so this preset takes the four J_BO slices whose
# proliferating phases the paper's Results text pins down (0.05, 0.09, 0.13, 0.25; lines
# 221-236) over paper-proliferation.yaml's 6 x 6 adhesion grid, replicate 0, in the same three
# boxes: the authors' [-10, 10]^2, the paper's stated [-20, 20]^2 and one between. Each box is
# embedded, clustered and scored on its own (`analysis.group_by: half_width`). Seed, edge margin
# and proliferation are paper-proliferation.yaml's, so its L = 10 box is replicate 0 of those
# four slices of that sweep (shared, not rerun). The SI notes that some of the authors' runs
# "did not run to completion" as the population grew; here a run that would pass
# `proliferation.max_cells` fails with a named error instead of being cut short.
name: domain-size-proliferation
seed: 20240602
sweep:
  j_bb: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_oo: [0.05, 0.09, 0.13, 0.17, 0.21, 0.25]
  j_bo: [0.05, 0.09, 0.13, 0.25]
  half_width: [10, 15, 20]
  replicates: 1
simulate:
  n_cells: 200
  fractions: [0.6, 0.4]
  edge_margin: 1.6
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
  group_by: half_width
