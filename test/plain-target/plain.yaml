# kfgi target description of a plain program (test/plain-target/plain.cpp): no harness, no
# metrics JSON. The engine measures the cost (the run's CPU time; or counts) and `check`
# compares each variant's output with the unmodified program's.
target: plain
root: ../..
index:
  files: [test/plain-target/plain.cpp]
  functions:
    isPrime:     {kernel: isPrime, pipeline: primes}
    countPrimes: {kernel: countPrimes, pipeline: primes}
    main:        {kernel: main, pipeline: io}
build:
  compile: [g++, -std=c++20, -O1, -c, "{source}", -o, "{object}"]
  link: [g++, "{object}", -o, "{binary}"]
run: ["{binary}", "{input}"]
check: [cmp, "{output}", "{expected}"]
cases:
  - {name: small, role: train, input: "{root}/test/plain-target/input.txt"}
metrics: none
limits: {first_timeout_s: 20, timeout_factor: 5, timeout_margin_s: 5, address_space_mb: 1024, processes: 32}
evaluation: {reference_repeats: 1}
