#pragma once
// The BOP 2019 pose-error functions and average recall, as bop_toolkit defines them
// (bop_toolkit_lib/pose_error.py, visibility.py, pose_matching.py, scripts/eval_bop19_pose.py;
// Hodan et al., "BOP Challenge 2020 on 6D Object Localization", ECCVW 2020). MSSD is
// evaluation/pose_error.hpp's mssd(). Lengths in metres (BOP: mm; every comparison is of a
// ratio, so the numbers are the same), pixels for MSPD.
//
// Average recall (eval_bop19_pose.py):
//   AR_VSD  = mean over tau in {0.05, 0.10, ..., 0.50} (x diameter) and theta in {0.05, ..., 0.50}
//             of the recall with "VSD_tau < theta";  delta = 15 mm;
//   AR_MSSD = mean over theta in {0.05, ..., 0.50} x diameter of the recall with "MSSD < theta";
//   AR_MSPD = mean over theta in {5, 10, ..., 50} x (image width / 640) px of "MSPD < theta";
//   AR      = (AR_VSD + AR_MSSD + AR_MSPD) / 3.
// A recall is matched ground-truth instances / ground-truth instances, pooled over the images;
// only instances with visible fraction >= 0.1 count (BOP19 targets, visib_gt_min), and per
// image and object only the N best-scored estimates, N = that object's counted instances
// (n_top = -1). Matching per threshold (pose_matching.py match_poses): estimates in order of
// decreasing score each take the unmatched counted instance with the smallest error below the
// threshold.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/mesh.hpp"
#include "core/pose.hpp"
#include "dataset/groundtruth.hpp"

namespace modelseg {

class RayCaster;

/// BOP19's constants.
struct BopThresholds {
  double vsd_delta = 0.015;          ///< m (15 mm)
  std::vector<double> vsd_taus;      ///< diameter fractions 0.05 .. 0.5
  std::vector<double> vsd_correct;   ///< 0.05 .. 0.5
  std::vector<double> mssd_correct;  ///< diameter fractions 0.05 .. 0.5
  std::vector<double> mspd_correct;  ///< px at width 640: 5 .. 50
  double visib_gt_min = 0.1;         ///< counted instances are at least this visible
  BopThresholds();
};

/// A model's mesh in its own frame, ready to be rendered at any pose (Embree, models/raycaster.hpp).
class ModelRenderer {
 public:
  explicit ModelRenderer(const Mesh& mesh);
  ~ModelRenderer();
  ModelRenderer(const ModelRenderer&) = delete;
  ModelRenderer& operator=(const ModelRenderer&) = delete;
  const Mesh& mesh() const { return mesh_; }
  const RayCaster& caster() const { return *caster_; }

 private:
  Mesh mesh_;
  std::unique_ptr<RayCaster> caster_;
};

/// A rendered distance image (distance from the camera centre along the pixel's ray, metres;
/// 0 = the model does not cover the pixel), width x height row-major, with the bounding box
/// of the covered pixels [x0, x1) x [y0, y1) (empty when x0 >= x1).
struct DistanceImage {
  int width = 0, height = 0;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::vector<float> distance;
};

/// The model rendered alone at `pose` (model to camera) with the pinhole camera: the closest
/// hit of each pixel's ray through the pixel centre (u, v) = (col, row). Only the pixels
/// inside the projected bounding box of the mesh vertices are cast.
DistanceImage render_distance(const ModelRenderer& model, const Pose& pose, const CameraIntrinsics& camera);

/// The scene's distance image from an organized cloud (metres): |p| per finite point, else 0.
std::vector<float> scene_distance(const std::vector<float>& x, const std::vector<float>& y,
                                  const std::vector<float>& z);

/// Visible Surface Discrepancy (Hodan et al. ECCVW 2016, BOP19 form, pose_error.py vsd with
/// cost "step", visibility.py "bop19"). With D_test the scene's, D_est and D_gt the rendered
/// distance images and delta the tolerance:
///   V_gt  = { p : D_gt(p) > 0  and ( D_gt(p) - D_test(p) <= delta  or  D_test(p) = 0 ) }
///   V_est = { p : D_est(p) > 0 and ( D_est(p) - D_test(p) <= delta or D_test(p) = 0 ) }
///           union { p in V_gt : D_est(p) > 0 }
///   e_tau = ( #{ p in V_gt n V_est : |D_gt(p) - D_est(p)| / diameter >= tau }
///             + #(V_gt u V_est) - #(V_gt n V_est) ) / #(V_gt u V_est),
/// 1 for every tau when the union is empty. One error per tau (taus: diameter fractions).
std::vector<double> vsd(const DistanceImage& est, const DistanceImage& gt, const std::vector<float>& test,
                        double delta, const std::vector<double>& taus, double diameter);

/// Maximum Symmetry-aware Projection Distance (BOP19, pose_error.py mspd), with proj(P, x) the
/// pinhole projection (fx X/Z + cx, fy Y/Z + cy) of the model point x placed at pose P:
///   MSPD = min_{S in syms} max_{x in X} || proj(P_est, x) - proj(P_gt S, x) ||  (px).
/// Empty syms = the identity only.
double mspd(const Pose& est, const Pose& gt, const CameraIntrinsics& camera,
            const std::vector<Eigen::Vector3d>& points, const std::vector<Pose>& syms);

/// The three errors of one estimate against one ground-truth instance of the same model.
struct BopErrors {
  std::vector<double> vsd;  ///< one per BopThresholds::vsd_taus; empty = not computed (no mesh)
  double mssd = 0.0;        ///< m
  double mspd = 0.0;        ///< px
};

/// One image (a scene) of one method: its instances and scored estimates.
struct BopImage {
  std::string category;
  int width = 640;  ///< image width (MSPD thresholds scale with width / 640)
  struct Instance {
    std::string model;
    double diameter = 0.0;  ///< m
    double visible_fraction = 1.0;
  };
  std::vector<Instance> instances;
  struct Estimate {
    std::string model;
    double score = 0.0;
    std::map<int, BopErrors> errors;  ///< instance index -> errors (same model only)
  };
  std::vector<Estimate> estimates;
};

/// Average recalls of a set of images (see the file comment); fractions in [0, 1].
struct BopRecall {
  double ar_vsd = 0.0, ar_mssd = 0.0, ar_mspd = 0.0, ar = 0.0;
  int instances = 0;          ///< counted ground-truth instances
  bool vsd_available = true;  ///< false if some counted pair has no VSD (no mesh): AR_VSD, AR omitted
};
BopRecall bop_average_recall(const std::vector<const BopImage*>& images, const BopThresholds& th = {});

/// The errors of an image's estimates against its instances: `render` gives a model's renderer
/// (nullptr: no mesh, no VSD), `points`/`syms` its points and symmetry set, `test` the scene
/// distance image. Estimates of a model are first cut to the best-scored N (see file comment).
struct BopModel {
  const ModelRenderer* renderer = nullptr;
  const std::vector<Eigen::Vector3d>* points = nullptr;
  const std::vector<Pose>* symmetries = nullptr;
  double diameter = 0.0;
};
struct BopEstimateInput {
  std::string model;
  Pose pose = Pose::Identity();
  double score = 0.0;
};
BopImage bop_image_errors(const GroundTruth& truth, const std::vector<BopEstimateInput>& estimates,
                          const std::map<std::string, BopModel>& models, const std::vector<float>& test,
                          const BopThresholds& th = {});

}  // namespace modelseg
