# Written by kfusion-synth. Read by kfusion-bench as its defaults for this folder.
sequence: lr-kt0
frames: 2
rate_hz: 30
width: 16
height: 16
fx: 12.030000
fy: 16.000000
cx: 7.500000
cy: 7.500000
# fy > 0: image rows go down with the camera's y axis; fy < 0 (--negative-fy, as real ICL-NUIM): rows are stored bottom-up.
depth_scale: 5000      # depth PNG units per metre, 0 = missing
depth_kind: z          # z-depth, not range along the ray
raw_depth_scale: 1000  # .raw depth is in millimetres
convention: camera x right, y down, z forward; world = KinectFusion volume frame (frame 0 has the identity rotation); poses camera-to-world
noise: kinect
seed: 1
scene: /work/main/target-kfusion/data/living-room.json
kfusion:
  volume_size: 5.000
  initial_pose_factor: [0.500000, 0.460000, 0.340000]
