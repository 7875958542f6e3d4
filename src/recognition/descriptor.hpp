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
  int threads = 0;  ///< OpenMP threads for SHOT, 0 = all cores
  /// Local reference frame x axis: towards the support's weighted centroid (in the tangent
  /// plane) when it lies at least min_centroid_offset * support_radius from the keypoint, else
  /// SHOT's own (see recognition/detail/shot.hpp).
  bool centroid_axis = true;
  double min_centroid_offset = 0.05;
  /// Second descriptor scale for small models: a model whose catalogue diameter is at most
  /// small_model_diameter (m; 0 = one scale for all) is described with SHOT at
  /// small_support_radius (m) instead, and every scene keypoint gets a descriptor at that radius
  /// too (when the library holds such a model), matched against those models only. A 30 mm
  /// support around a keypoint on a 65 mm part reaches across most of it, so what occludes or
  /// holds the part (a peg's collar in a separator's hole, the surface it stands on) fills the
  /// histogram; a smaller support
  /// describes the part's own visible surface. 0.1 m lies between the catalogue's small parts
  /// (62-74 mm) and its plates (183-249 mm); the radius, 25 mm, was chosen on the validation
  /// split from 15, 20 and 25 mm (20 mm found one instance more and lost precision;
  /// docs/tuning-study.md).
  double small_model_diameter = 0.1;
  double small_support_radius = 0.025;

  template <class V>
  void visit(V& v) {
    v.field("support_radius", support_radius, "m", "SHOT support radius (its histogram's)", 0.002, 0.5);
    v.field("frame_radius", frame_radius, "m", "radius of SHOT's local reference frame (0 = support_radius)",
            0.0, 0.5);
    v.field("threads", threads, "", "OpenMP threads for SHOT, 0 = all cores", 0, 256);
    v.field("centroid_axis", centroid_axis, "",
            "reference frame x axis towards the support's centroid where it is off-centre");
    v.field("min_centroid_offset", min_centroid_offset, "",
            "centroid offset (fraction of the support radius) that makes the x axis", 0.0, 1.0);
    v.field("small_model_diameter", small_model_diameter, "m",
            "models with a catalogue diameter up to this are described at small_support_radius, "
            "and scene keypoints at both radii when the library holds such a model (0 = one scale)",
            0.0, 10.0);
    v.field("small_support_radius", small_support_radius, "m",
            "SHOT support radius of the small models (see small_model_diameter)", 0.002, 0.5);
  }
  /// The local reference frame's radius in use.
  double frame() const { return frame_radius > 0 ? frame_radius : support_radius; }
  /// Whether scene keypoints get descriptors at small_support_radius too.
  bool two_scales() const { return small_model_diameter > 0.0 && small_support_radius != support_radius; }
  /// The support radius a model of catalogue diameter `diameter` (m; 0 = unknown) is described at.
  double radius_for(double diameter) const {
    return two_scales() && diameter > 0.0 && diameter <= small_model_diameter ? small_support_radius
                                                                              : support_radius;
  }
  /// This config with one scale, `radius` (the local reference frame at frame_radius if set).
  DescriptorConfig at_radius(double radius) const {
    DescriptorConfig c = *this;
    c.support_radius = radius;
    c.small_model_diameter = 0.0;
    return c;
  }
  /// Descriptors computed with equal configs are comparable (threads do not change them).
  bool compatible(const DescriptorConfig& o) const {
    return support_radius == o.support_radius && frame() == o.frame() && centroid_axis == o.centroid_axis &&
           min_centroid_offset == o.min_centroid_offset && two_scales() == o.two_scales() &&
           (!two_scales() || (small_model_diameter == o.small_model_diameter &&
                              small_support_radius == o.small_support_radius));
  }
};

/// SHOT352's length.
constexpr int kDescriptorLength = 352;

}  // namespace modelseg
