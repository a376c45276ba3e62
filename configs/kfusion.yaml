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
