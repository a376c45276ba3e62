# kfgi target description of the tiny test target (test/tiny-target/).
target: tiny
root: ../..
index:
  files: [test/tiny-target/tiny.cpp]
  functions:
    prepare: {kernel: prepare, pipeline: prepare}
    solve:   {kernel: solve, pipeline: solve}
    hazards: {kernel: hazards, pipeline: none}
build:
  compile: [g++, -std=c++20, -O1, -Werror=return-type, -Werror=unused-variable, "-I{root}/test/tiny-target", -c, "{source}", -o, "{object}"]
  link: [g++, "{object}", "{build}/lib/libkfgi_tiny_main.a", -o, "{binary}"]
  prebuilt: ["{build}/lib/libkfgi_tiny_main.a"]
run: ["{binary}", -i, "{input}", --metrics, "{metrics}", "{args}"]
cases:
  - {name: small, role: train, input: "{root}/test/tiny-target/input.txt"}
  - {name: held-out, role: test, input: "{root}/test/tiny-target/input.txt"}
# computation: what confirm sums as "computation" beside the total (here prepare alone).
metrics: {pipelines: pipelines, computation: [prepare]}
# A run counts when at least 60 % of its "frames" are tracked (tiny-bench counts them as kfusion's
# benchmark does).
valid: {metric: tracked/frames, at_least: 0.6}
# The objectives named as kfusion's are (EXT: the cost; ATE: the runner's error).
objectives: [{name: EXT, metric: pipelines}, {name: ATE, metric: ate.rmse}]
limits: {first_timeout_s: 10, timeout_factor: 3, timeout_margin_s: 3, address_space_mb: 1024, file_size_mb: 16, processes: 32}
evaluation: {reference_repeats: 3}
