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
metrics: {accuracy: ate.rmse, pipelines: pipelines}
valid: {metric: tracked/frames, at_least: 0.6}
limits: {first_timeout_s: 10, timeout_factor: 3, timeout_margin_s: 3, address_space_mb: 1024, file_size_mb: 16, processes: 32}
evaluation: {reference_repeats: 3}
