# kfgi target description of test/memory-target/memory.cpp: a plain program (no harness) whose
# costs are memory traffic (walkRows) and a library call (smooth). With `evaluation.memory` the
# counted cost sees both (test/e2e/cost_memory.sh); without it, counts alone see neither.
target: memory
root: ../..
index:
  files: [test/memory-target/memory.cpp]
  functions:
    walk:        {kernel: walk, pipeline: walk}
    walkRows:    {kernel: walk, pipeline: walk}
    walkColumns: {kernel: walk, pipeline: walk}
    smooth:      {kernel: smooth, pipeline: smooth}
    main:        {kernel: main, pipeline: io}
build:
  compile: [g++, -std=c++20, -O1, -c, "{source}", -o, "{object}"]
  link: [g++, "{object}", -o, "{binary}"]
run: ["{binary}"]
cases:
  - {name: whole, role: train}
metrics: none
limits: {first_timeout_s: 20, timeout_factor: 5, timeout_margin_s: 5, address_space_mb: 1024, processes: 32}
evaluation: {reference_repeats: 1, cost: counts, memory: {simulate: every_run}}
