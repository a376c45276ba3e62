# A short novelty search on the nanoflann target (CI size): edits only in the code the runs
# reach (the pipelines build and search; the rest of the library weighs 0).
target: nanoflann.yaml
population: 6
generations: 3
descriptor: {lower: -45, increment: 10, bins: 18}
parents: 0.5
crossover: 0.5
weights: {delete: 1, insert: 1, replace: 1, literal: 1, operator: 1, pipelines: {"": 0}}
train_cases: [small]
build_slots: 2
