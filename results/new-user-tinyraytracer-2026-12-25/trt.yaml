# kfgi target config of trt, written by kf-init from /tmp/newuser/tinyraytracer/build/compile_commands.json
# and the link command of tinyraytracer. To check: index.functions (kernels and pipelines), run (the
# runner's options), cases (inputs and roles). docs/targets.md has the contract.
target: "trt"
root: "."
build_dir: "build"
index:
  files: ["tinyraytracer.cpp"]
  # function name -> {kernel: K, pipeline: P}; a function not listed counts as pipeline "other".
  functions:
    ray_sphere_intersect: {kernel: intersect, pipeline: trace}
    scene_intersect: {kernel: intersect, pipeline: trace}
    cast_ray: {kernel: shade, pipeline: trace}
    reflect: {kernel: shade, pipeline: trace}
    refract: {kernel: shade, pipeline: trace}
    main: {kernel: main, pipeline: io}
build:
  # The build's own command for tinyraytracer.cpp (dependency-file flags and a bare -Werror dropped).
  compile: ["/usr/bin/c++", "-fopenmp", "-O3", "-DNDEBUG", "-std=gnu++17", "-o", "{object}", "-c", "{source}"]
  link: ["/usr/bin/c++", "-fopenmp", "-O3", "-DNDEBUG", "-rdynamic", "{objects}", "-o", "{binary}"]
  prebuilt: []
run: ["{binary}"]
check: ["{root}/check.py", "{output}", "{expected}"]
# The file the program writes its result to (relative to the folder it runs in), kept
# with the reference as its standard output would be; an image's megabytes need the
# limit raised from its 1 MB default.
output: "out.ppm"
limits: {output_kb: 16384}
cases:
  - {name: "scene", role: train}
  - {name: "scene2", role: test}
# No metrics JSON: the cost is the run's CPU time (or its counts), the accuracy the check's.
metrics: none
# The search's cost: execution counts of the mutated files (gcov) weighted by each line's
# instructions, which no load on the machine can move (times can: confirmation measures
# them). 'cost: metrics' ranks by the program's own timings (or its CPU time) instead.
evaluation: {cost: counts}
