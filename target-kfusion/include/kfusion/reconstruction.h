// The map measured against the true surface: where the final TSDF volume says the surface is
// (its zero crossings), moved into the scene's frame, and how far that is from the analytic
// surface kfusion-synth rendered the sequence from. Outside the mutated file: a variant changes the
// volume it leaves, never how the volume is measured.
#pragma once

#include <cstddef>
#include <vector>

#include "kfusion/kernels.h"
#include "kfusion/scene.h"

namespace kfusion {

// Zero crossings of the tsdf between neighbouring voxels along x, y and z, in metres in the
// volume's frame, placed by linear interpolation. Both voxels must have been integrated
// (weight > 0), and the step between them must be one a surface can make: at most twice what
// the truncation's slope allows over one voxel (2 * voxel / mu, tsdf in [-1, 1]); a steeper sign
// change is a seam between what different views saw, not a surface.
std::vector<Vec3> zeroCrossings(const Volume& volume, double mu);

struct ReconstructionError {
  std::size_t points = 0;                         // zero crossings measured
  double mean = 0, median = 0, rms = 0, p90 = 0;  // distance to the scene's surface, metres
};

// The crossings' distances to the scene's nearest surface, after the rigid map volume -> scene:
// rotation (row-major) then translation. No crossing: every statistic 0 and points 0.
ReconstructionError reconstructionError(const Volume& volume, double mu, const Scene& scene,
                                        const double rotation[9], const double translation[3]);

}  // namespace kfusion
