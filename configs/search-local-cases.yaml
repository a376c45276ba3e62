# search-local.yaml with the per-case accuracy bound: a neighbour is taken only when every
# training case's accuracy stays no worse than the base's (local_accuracy: each_case), not when
# the mean stays no worse than the incumbent's; the best improving neighbour of each generation,
# and only one that gains at least 0.5 points of counted cost over the incumbent.
target: kfusion.yaml
method: local
population: 20
generations: 200
descriptor: {lower: -45, increment: 10, bins: 18}
nearest: 0          # 0: mean distance to the whole archive
parents: 0.5        # the best half by novelty are parents
crossover: 0.5      # half the children by crossover, half by mutation
weights: {delete: 1, insert: 1, replace: 1, literal: 2, operator: 1, hot: 0.5, pipelines: {rendering: 0}}
train_cases: []     # []: every case with role train (lr-kt1, lr-kt3)
# The cost objective: SLAMBench's computation (what confirmation claims), rendering left out.
cost_pipelines: [preprocessing, tracking, integration, raycasting]
build_slots: 1      # with cost counts: build_slots + 1 variants built and run at once
local_accept: best
local_min_gain: 0.5
local_accuracy: each_case
