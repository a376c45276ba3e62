# The 12 hottest singles of the sweep of every kind from member 003: the ray step's site, retuned
# around the base's 1.2375 mu (search-sweep-edits.yaml with sweep_singles: 12).
target: ../../../configs/kfusion.yaml
method: sweep
population: 20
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
sweep_kinds: [literal, operator, delete]
sweep_singles: 12
