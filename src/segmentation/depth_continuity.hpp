#pragma once
// The depth-discontinuity test shared by the model-free segmentation (paper section 3.2: the
// colour segmentation "exploits depth information in order to support the segmentation") and by
// the segment adjacency of the segment-based method (section 4: surface patches are built from
// adjacent segments).
//
// A Kinect measures disparity, so its depth resolution and noise grow with z^2 (one disparity
// step is z^2 / (f b) metres). Two neighbouring pixels are on one surface when their depths
// differ by at most max_step_at_1m * z^2 (z in metres, the larger of the two depths), and at
// least by min_step: a constant gap in disparity units, with a floor for near surfaces.

#include <algorithm>
#include <cmath>

namespace modelseg {

struct DepthContinuity {
  double max_step_at_1m = 0.008;  ///< metres, at 1 m; scaled by z^2
  double min_step = 0.004;        ///< metres, the floor for near surfaces

  template <class V>
  void visit(V& v) {
    v.field("max_step_at_1m", max_step_at_1m, "m",
            "largest depth step between neighbouring pixels of one surface at 1 m range; scaled by "
            "z^2 (Kinect depth resolution)",
            0.0, 1.0);
    v.field("min_step", min_step, "m", "floor of the allowed depth step for near surfaces", 0.0, 1.0);
  }

  /// True when two finite depths (metres) can be neighbours on one surface.
  bool continuous(float z1, float z2) const {
    const double z = std::max(z1, z2);
    const double allowed = std::max(min_step, max_step_at_1m * z * z);
    return std::fabs(double(z1) - double(z2)) <= allowed;
  }
};

}  // namespace modelseg
