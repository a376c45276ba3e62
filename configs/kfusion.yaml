# kfgi target description of our KinectFusion (target-kfusion/).
# Paths are relative to `root`, itself relative to this file.
target: kfusion
root: ..
index:
  # The one translation unit kfgi mutates: the kernels and the per-frame algorithm.
  files: [target-kfusion/src/kernels.cpp]
  # Function -> kernel and pipeline (the pipelines of SLAMBench's log). The ray-marching helpers,
  # which raycasting and rendering both call, are paid for by their callers (pipeline: callers).
  functions:
    mm2metersKernel:             {kernel: mm2meters, pipeline: preprocessing}
    bilateralFilterKernel:       {kernel: bilateralFilter, pipeline: preprocessing}
    halfSampleRobustImageKernel: {kernel: halfSampleRobustImage, pipeline: tracking}
    depth2vertexKernel:          {kernel: depth2vertex, pipeline: tracking}
    vertex2normalKernel:         {kernel: vertex2normal, pipeline: tracking}
    trackKernel:                 {kernel: track, pipeline: tracking}
    reduceKernel:                {kernel: reduce, pipeline: tracking}
    updatePoseKernel:            {kernel: updatePose, pipeline: tracking}
    checkPoseKernel:             {kernel: checkPose, pipeline: tracking}
    integrateKernel:             {kernel: integrate, pipeline: integration}
    raycastKernel:               {kernel: raycast, pipeline: raycasting}
    renderDepthKernel:           {kernel: renderDepth, pipeline: rendering}
    renderTrackKernel:           {kernel: renderTrack, pipeline: rendering}
    renderVolumeKernel:          {kernel: renderVolume, pipeline: rendering}
    interpolate: {kernel: volume-helpers, pipeline: callers}
    gradient:    {kernel: volume-helpers, pipeline: callers}
    marchRay:    {kernel: volume-helpers, pipeline: callers}
    grey:        {kernel: render-helpers, pipeline: rendering}
    # The per-frame algorithm (SLAMBench's Kfusion methods), timed from pipeline.cpp.
    "KFusion::preprocessFrame": {kernel: frame-driver, pipeline: preprocessing}
    "KFusion::trackFrame":      {kernel: frame-driver, pipeline: tracking}
    "KFusion::integrateFrame":  {kernel: frame-driver, pipeline: integration}
    "KFusion::raycastFrame":    {kernel: frame-driver, pipeline: raycasting}
    "KFusion::renderFrame":     {kernel: frame-driver, pipeline: rendering}
    scaledCamera: {kernel: frame-driver, pipeline: tracking}
    "Volume::init":                       {kernel: volume-setup, pipeline: integration}
    "Volume::reset":                      {kernel: volume-setup, pipeline: integration}

# Evaluation of a variant: compile the mutated kernels alone (the flags of the Release build),
# link with the prebuilt rest of kfusion-bench, run each case. Placeholders: {root} {build}
# {source} {object} {binary} {input} {metrics} {valid_limit} {args}. --min-tracked stops a run as
# soon as it is invalid (the `valid` rule below out of reach), whatever would follow.
build:
  compile: [g++, -std=c++20, -O3, -DNDEBUG, -Werror=return-type, "-I{root}/target-kfusion/include",
            -c, "{source}", -o, "{object}"]
  link: [g++, "{object}", "{build}/lib/libkfusion_bench_main.a", "{build}/lib/libkfusion_core.a",
         "{build}/lib/libkfusion_scene.a", "{build}/lib/libkfusion_solve.a", "{build}/lib/libkfusion_io.a", "{build}/lib/libkfusion_ate.a",
         -lyaml-cpp, -lopencv_imgcodecs, -lopencv_imgproc, -lopencv_core, -o, "{binary}"]
  prebuilt: ["{build}/lib/libkfusion_bench_main.a", "{build}/lib/libkfusion_core.a", "{build}/lib/libkfusion_scene.a",
             "{build}/lib/libkfusion_solve.a", "{build}/lib/libkfusion_io.a", "{build}/lib/libkfusion_ate.a"]
run: ["{binary}", -i, "{input}", -q, --metrics, "{metrics}", --min-tracked, "{valid_limit}", "{args}"]
# The seed's split: lr-kt1 and lr-kt3 train, lr-kt0 and lr-kt2 held out; short generated
# sequences (60 frames, 640x480, Kinect noise), SLAMBench's ICL settings at -c 2; camera.yaml
# gives the intrinsics, volume size and initial pose. Timed by thread CPU time: on a shared
# machine its spread is ~0.5 % of the mean against ~5.7 % for the wall clock (bench/eval.sh).
cases:
  - {name: lr-kt1, role: train, input: "{root}/data/lr-kt1-60", args: [-c, "2", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt1, --frames, "60", --out, "{input}"]}
  - {name: lr-kt3, role: train, input: "{root}/data/lr-kt3-60", args: [-c, "2", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt3, --frames, "60", --out, "{input}"]}
  - {name: lr-kt0, role: test, input: "{root}/data/lr-kt0-60", args: [-c, "2", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt0, --frames, "60", --out, "{input}"]}
  - {name: lr-kt2, role: test, input: "{root}/data/lr-kt2-60", args: [-c, "2", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt2, --frames, "60", --out, "{input}"]}
# The whole sequences (882 to 1510 frames), held out; only when asked (kf-report --full).
  - {name: lr-kt0-full, role: full, input: "{root}/data/lr-kt0", args: [-c, "2", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt0, --out, "{input}"]}
  - {name: lr-kt1-full, role: full, input: "{root}/data/lr-kt1", args: [-c, "2", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt1, --out, "{input}"]}
  - {name: lr-kt2-full, role: full, input: "{root}/data/lr-kt2", args: [-c, "2", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt2, --out, "{input}"]}
  - {name: lr-kt3-full, role: full, input: "{root}/data/lr-kt3", args: [-c, "2", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt3, --out, "{input}"]}
# Validation cases: the program's contract beyond the benchmark's one setting, as its users run
# it: rendering every frame (-z 1, to watch the model), integrating every frame (-r 1), the full
# 640x480 compute size (-c 1), and faster motion (every second frame of a sequence). Never
# fitness; every pick, stage base and confirmed patch must be valid on each and no less accurate
# than the reference beyond validation.accuracy_tolerance. On the training sequences (lr-kt1,
# lr-kt3), so that no held-out input informs a pick.
  - {name: lr-kt1-z1, role: validation, input: "{root}/data/lr-kt1-60", args: [-c, "2", -z, "1", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt1, --frames, "60", --out, "{input}"]}
  - {name: lr-kt1-r1, role: validation, input: "{root}/data/lr-kt1-60", args: [-c, "2", -r, "1", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt1, --frames, "60", --out, "{input}"]}
  - {name: lr-kt3-c1, role: validation, input: "{root}/data/lr-kt3-60", args: [-c, "1", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt3, --frames, "60", --out, "{input}"]}
  - {name: lr-kt3-step2, role: validation, input: "{root}/data/lr-kt3-60-step2", args: [-c, "2", --timer, cpu],
     prepare: ["{build}/bin/kfusion-synth", --sequence, lr-kt3, --frames, "60", --step, "2", --out, "{input}"]}
# How much worse than the reference's a validation case's ATE may be (%): edits that keep the
# algorithm move ATE by several percent either way on these short sequences (results/
# staged-kfusion-2026-12-16: held-out ATE -1.9 % to +53 % for kept patches); a failure of the
# contract (a model never raycast, a pose lost) is hundreds of percent.
validation: {accuracy_tolerance: 10}
# kf-report's picture of a run: the last rendered volume image (SLAMBench's renderVolume).
render: {args: [--render, "{render}"], image: "volume_*.png", title: "rendered reconstruction"}
# kfusion-bench's metrics JSON (schema kfusion-bench-metrics v1, see target-kfusion/README.md); computation: the
# pipelines of SLAMBench's computation time, which confirm reports beside the total.
metrics: {pipelines: pipelines, computation: [preprocessing, tracking, integration, raycasting]}
# A run counts when it tracked at least 60 % of its frames (kfgi's rule before it knew no frames:
# 40 % untracked made a run invalid).
valid: {metric: tracked/frames, at_least: 0.6}
# The search's two objectives, named as the seed names them: EXT, the execution time (here the
# cost of the pipelines), and ATE, the trajectory's absolute error (kfusion-bench's ate.rmse).
objectives:
  - {name: EXT, metric: pipelines, better: lower}
  - {name: ATE, metric: ate.rmse, better: lower}
limits: {timeout_factor: 3, timeout_margin_s: 10, first_timeout_s: 600, address_space_mb: 4096, cpu_s: 900,
         file_size_mb: 256, output_kb: 64, processes: 16}
# The search's cost is deterministic (cost: counts): gcov's execution counts of kernels.cpp,
# each line weighted by the instructions g++ emitted for it, summed per pipeline of
# index.functions; no load and no machine can move it. Time (the cases' --timer cpu) is what
# kf-patch confirm and kf-report's A/B pairs measure. The reference is measured once per case
# (its counts do not vary); its run time only sets the timeouts.
evaluation: {cost: counts, reference_repeats: 1}
