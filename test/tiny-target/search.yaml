# A small search on the tiny target; hazards() is never mutated (its pipeline weighs 0).
target: tiny.yaml
population: 8
generations: 4
descriptor: {lower: -45, increment: 10, bins: 18}
parents: 0.5
crossover: 0.5
weights: {delete: 1, insert: 1, replace: 1, pipelines: {none: 0}}
train_cases: [small]
build_slots: 1
