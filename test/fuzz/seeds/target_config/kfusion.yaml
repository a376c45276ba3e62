# kfgi target description of our KinectFusion (target-kfusion/).
# Paths are relative to `root`, itself relative to this file.
target: kfusion
root: ..
index:
  # The one translation unit kfgi mutates.
  files: [target-kfusion/src/kernels.cpp]
  # Function -> kernel and pipeline (the pipelines of SLAMBench's log). Helpers carry the
  # pipeline whose kernels call them most.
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
    interpolate: {kernel: volume-helpers, pipeline: raycasting}
    gradient:    {kernel: volume-helpers, pipeline: raycasting}
    marchRay:    {kernel: volume-helpers, pipeline: raycasting}
    voxelIndex:  {kernel: volume-helpers, pipeline: integration}
    voxelValue:  {kernel: volume-helpers, pipeline: raycasting}
    grey:        {kernel: render-helpers, pipeline: rendering}
    "Volume::init":                       {kernel: volume-setup, pipeline: integration}
    "Volume::reset":                      {kernel: volume-setup, pipeline: integration}

# Evaluation of a variant: compile the mutated kernels alone (the flags of the Release build),
# link with the prebuilt rest of kfusion-bench, run each case. Placeholders: {root} {build}
# {source} {object} {binary} {input} {metrics} {args}.
build:
  compile: [g++, -std=c++20, -O3, -DNDEBUG, -Werror=return-type, "-I{root}/target-kfusion/include",
            -c, "{source}", -o, "{object}"]
  link: [g++, "{object}", "{build}/lib/libkfusion_bench_main.a", "{build}/lib/libkfusion_core.a",
         "{build}/lib/libkfusion_solve.a", "{build}/lib/libkfusion_io.a", "{build}/lib/libkfusion_ate.a",
         -lyaml-cpp, -lopencv_imgcodecs, -lopencv_imgproc, -lopencv_core, -o, "{binary}"]
  prebuilt: ["{build}/lib/libkfusion_bench_main.a", "{build}/lib/libkfusion_core.a", "{build}/lib/libkfusion_solve.a",
             "{build}/lib/libkfusion_io.a", "{build}/lib/libkfusion_ate.a"]
run: ["{binary}", -i, "{input}", -q, --metrics, "{metrics}", "{args}"]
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
# kf-report's picture of a run: the last rendered volume image (SLAMBench's renderVolume).
render: {args: [--render, "{render}"], image: "volume_*.png"}
# kfusion-bench's metrics JSON (schema kfusion-bench-metrics v1, see target-kfusion/README.md).
metrics: {accuracy: ate.rmse, pipelines: pipelines}
valid: {metric: tracked/frames, at_least: 0.6}
limits: {timeout_factor: 3, timeout_margin_s: 10, first_timeout_s: 600, address_space_mb: 4096, cpu_s: 900,
         file_size_mb: 256, output_kb: 64, processes: 16}
# The reference is timed again (once per case) every 20 evaluations and gains are taken against
# the median of its latest 3 runs, so a change in the machine's load moves both sides.
evaluation: {reference_repeats: 3, reference_every: 20}
