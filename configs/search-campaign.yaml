# The campaign's search settings (bench/campaign.sh): search-hot.yaml's, for every method; the
# method and the seed come from the grid, the budget from BUDGET (evaluations per run).
target: kfusion.yaml
method: novelty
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
