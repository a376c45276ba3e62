# machine its spread is ~0.5 % of the mean against ~5.7 % for the wall clock (bench/eval.sh).
cases:
  # The cascade's screen: the first 15 frames of a training sequence (a quarter of its run).
  - {name: lr-kt1-15, role: screen, input: "{root}/data/lr-kt1-60", args: [-c, "2", --timer, cpu, --frames, "15"],
     prepare: ["{build}/bin/kf-synth", --sequence, lr-kt1, --frames, "60", --out, "{input}"]}
  - {name: lr-kt1, role: train, input: "{root}/data/lr-kt1-60", args: [-c, "2", --timer, cpu],
