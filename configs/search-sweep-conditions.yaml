# search-sweep-edits.yaml with the conditions too (kf-search --sweep): every literal at the
# sweep's scales, every operator site at each other operator of its class, every statement the
# rules let go deleted, and every condition (an if's or loop's test, a for's condition) replaced
# by each other condition of its slot that fits its scope, hottest first, each alone on the base;
# then the good ones combined greedily. On kfusion its hottest singles hold the edit that took
# member 003 to +30.7 % held-out computation (results/staged-kfusion-2026-12-16/, the condition
# sweep): raycastFrame's gate taking renderFrame's condition. sweep_singles bounds the singles
# (the whole neighbourhood is well over a thousand).
target: kfusion.yaml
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
sweep_kinds: [literal, operator, delete, condition]
sweep_singles: 60
