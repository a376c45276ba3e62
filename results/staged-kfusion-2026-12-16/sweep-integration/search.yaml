# The sweep of every edit kind in integration alone, from the sweep-edits stage's member 003.
# Integration is about 29 % of the base's computation time but under 8 % of its counted cost
# (results/cost-rank-kfusion-2026-12-18/), so in a sweep over all pipelines its sites come after
# the 340 hottest singles of raycasting and tracking; here they are the only ones (the ray
# marcher's helpers, pipeline "callers", are left out too).
target: ../../../configs/kfusion.yaml
method: sweep
population: 20
generations: 200
descriptor: {lower: -45, increment: 10, bins: 18}
nearest: 0
parents: 0.5
crossover: 0.5
weights: {delete: 1, insert: 1, replace: 1, literal: 2, operator: 1, hot: 0.5,
          pipelines: {preprocessing: 0, tracking: 0, raycasting: 0, rendering: 0, callers: 0}}
train_cases: []     # []: every case with role train (lr-kt1, lr-kt3)
cost_pipelines: [preprocessing, tracking, integration, raycasting]
build_slots: 1
sweep_kinds: [literal, operator, delete]
sweep_singles: 160
