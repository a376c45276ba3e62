# search.yaml aimed at SLAMBench's computation time (preprocessing + tracking + integration +
# raycasting): no edit targets the rendering code, whose deletion is the easy gain (the
# visualisation, not the SLAM). Used for results/novelty-kfusion-2026-12-14.
target: kfusion.yaml
method: novelty
population: 20
generations: 200
descriptor: {lower: -45, increment: 10, bins: 18}
nearest: 0          # 0: mean distance to the whole archive
parents: 0.5        # the best half by novelty are parents
crossover: 0.5      # half the children by crossover, half by mutation
# Edit kinds: statement edits, and literal / operator edits that tune the constants and the
# comparisons the kernels and the per-frame algorithm hard-code (GI and parameter tuning in one).
weights: {delete: 1, insert: 1, replace: 1, literal: 2, operator: 1, pipelines: {rendering: 0}}
train_cases: []     # []: every case with role train (lr-kt1, lr-kt3)
# The cost objective: SLAMBench's computation (what confirmation claims), rendering left out.
cost_pipelines: [preprocessing, tracking, integration, raycasting]
build_slots: 1      # builds run ahead on this many cores while one core times the runs
