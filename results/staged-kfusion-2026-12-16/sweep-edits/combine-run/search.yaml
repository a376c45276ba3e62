# search-hot.yaml for a sweep of single edits of every site and statement kind (kf-search --sweep):
# every literal at the sweep's scales, every operator site at each other operator of its class,
# every statement the rules let go deleted, hottest first, each alone on the base; then the good
# ones combined greedily. An exhaustive first-order neighbourhood in order of heat, not only the
# parameter tuning of search-hot.yaml's sweep.
target: ../../../../configs/kfusion.yaml
method: sweep
population: 20
generations: 200
descriptor: {lower: -45, increment: 10, bins: 18}
nearest: 0
parents: 0.5
crossover: 0.5
weights: {delete: 1, insert: 1, replace: 1, literal: 2, operator: 1, hot: 0.5, pipelines: {rendering: 0}}
train_cases: []     # []: every case with role train (lr-kt1, lr-kt3)
cost_pipelines: [preprocessing, tracking, integration, raycasting]
build_slots: 1
sweep_kinds: [literal, operator, delete]
sweep_singles: 340
