# The second sweep with conditions, from the first one's confirmed member 002 (sweep_kinds:
# condition, new 2026-12-21): each if, loop or for condition replaced by each other condition of
# its slot that fits its scope, merged into the same order of heat; the 60 hottest singles, then
# the greedy combination.
target: ../../../configs/kfusion.yaml
method: sweep
population: 10
generations: 200
descriptor: {lower: -45, increment: 10, bins: 18}
nearest: 0
parents: 0.5
crossover: 0.5
weights: {delete: 1, insert: 1, replace: 1, literal: 2, operator: 1, hot: 0.5,
          pipelines: {rendering: 0}}
train_cases: []     # []: every case with role train (lr-kt1, lr-kt3)
cost_pipelines: [preprocessing, tracking, integration, raycasting]
build_slots: 1
sweep_kinds: [literal, operator, delete, condition]
sweep_singles: 60
