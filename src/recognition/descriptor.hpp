#pragma once
// Local shape descriptor of the recognition pipeline (paper section 3.1, Figure 2):
// SHOT, Signature of Histograms of OrienTations (Tombari et al. 2010), 352 floats per keypoint,
// computed by pcl::SHOTEstimationOMP. Model and scene descriptors must use the same
// parameters; the model library remembers its own and hypothesis generation checks them.

namespace modelseg {

struct DescriptorConfig {
  /// m, SHOT support radius (chosen on the validation split, docs/tuning-study.md)
  double support_radius = 0.03;
  /// m, radius of the local reference frame's support (its covariance and, with centroid_axis,
  /// its x axis); 0 = support_radius, PCL's SHOT (which has one radius for both). The tuning
  /// study kept 0: no other frame radius scored as well (validation split, docs/tuning-study.md).
  double frame_radius = 0.0;
  int threads = 0;                ///< OpenMP threads for SHOT, 0 = all cores
  /// Local reference frame x axis: towards the support's weighted centroid (in the tangent
  /// plane) when it lies at least min_centroid_offset * support_radius from the keypoint, else
  /// SHOT's own (see recognition/detail/shot.hpp).
  bool centroid_axis = true;
  double min_centroid_offset = 0.05;

  template <class V>
  void visit(V& v) {
    v.field("support_radius", support_radius, "m", "SHOT support radius (its histogram's)", 0.002, 0.5);
    v.field("frame_radius", frame_radius, "m",
            "radius of SHOT's local reference frame (0 = support_radius)", 0.0, 0.5);
    v.field("threads", threads, "", "OpenMP threads for SHOT, 0 = all cores", 0, 256);
    v.field("centroid_axis", centroid_axis, "",
            "reference frame x axis towards the support's centroid where it is off-centre");
    v.field("min_centroid_offset", min_centroid_offset, "",
            "centroid offset (fraction of the support radius) that makes the x axis", 0.0, 1.0);
  }
  /// The local reference frame's radius in use.
  double frame() const { return frame_radius > 0 ? frame_radius : support_radius; }
  /// Descriptors computed with equal configs are comparable (threads do not change them).
  bool compatible(const DescriptorConfig& o) const {
    return support_radius == o.support_radius && frame() == o.frame() && centroid_axis == o.centroid_axis &&
           min_centroid_offset == o.min_centroid_offset;
  }
};

/// SHOT352's length.
constexpr int kDescriptorLength = 352;

}  // namespace modelseg
