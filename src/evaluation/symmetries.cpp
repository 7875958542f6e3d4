#include "evaluation/symmetries.hpp"

#include <cmath>
#include <stdexcept>

namespace modelseg {

int continuous_symmetry_steps(double max_sym_disc_step) {
  if (!(max_sym_disc_step > 0.0)) throw std::invalid_argument("max_sym_disc_step must be positive");
  return static_cast<int>(std::ceil(M_PI / max_sym_disc_step));
}

std::vector<Pose> symmetry_transformations(const ModelInfo& model, const SymmetryConfig& config) {
  // Discrete symmetries, the identity first (as BOP's trans_disc).
  std::vector<Pose> discrete{Pose::Identity()};
  for (const Pose& s : model.symmetries_discrete) discrete.push_back(s);

  // Discretised continuous symmetries: rotation about the axis through `offset`.
  std::vector<Pose> continuous;
  if (!model.symmetries_continuous.empty()) {
    const int n = continuous_symmetry_steps(config.max_sym_disc_step);
    const double step = 2.0 * M_PI / n;
    for (const ContinuousSymmetry& sym : model.symmetries_continuous) {
      const Eigen::Vector3d axis = sym.axis.normalized();
      for (int k = 0; k < n; ++k) {
        Pose c = Pose::Identity();
        c.linear() = Eigen::AngleAxisd(k * step, axis).toRotationMatrix();
        c.translation() = sym.offset - c.linear() * sym.offset;
        continuous.push_back(c);
      }
    }
  }
  if (continuous.empty()) return discrete;

  // Combined: C_k * D_l (R = R_c R_d, t = R_c t_d + t_c), ordered as BOP: discrete outer.
  std::vector<Pose> all;
  all.reserve(discrete.size() * continuous.size());
  for (const Pose& d : discrete)
    for (const Pose& c : continuous) all.push_back(c * d);
  return all;
}

}  // namespace modelseg
