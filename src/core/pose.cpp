#include "core/pose.hpp"

#include <sstream>
#include <stdexcept>

namespace modelseg {

nlohmann::json pose_to_json(const Pose& pose) {
  nlohmann::json j = nlohmann::json::array();
  const Eigen::Matrix4d m = pose.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) j.push_back(m(r, c));
  return j;
}

Pose pose_from_json(const nlohmann::json& j) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  auto number = [](const nlohmann::json& v) {
    if (!v.is_number()) throw std::invalid_argument("pose entries must be numbers");
    return v.get<double>();
  };
  if (j.is_array() && j.size() == 16) {
    for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = number(j[i]);
    // A rigid transform's bottom row is 0 0 0 1; anything else (a projective or scaled matrix)
    // would be dropped silently below.
    if (!((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= 1e-9)) {
      std::ostringstream row;
      row << m(3, 0) << " " << m(3, 1) << " " << m(3, 2) << " " << m(3, 3);
      throw std::invalid_argument("pose's bottom row is " + row.str() +
                                  ", expected 0 0 0 1 (a rigid transform)");
    }
  } else if (j.is_object() && j.contains("R") && j.contains("t") && j["R"].size() == 9 &&
             j["t"].size() == 3) {
    for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = number(j["R"][i]);
    for (int i = 0; i < 3; ++i) m(i, 3) = number(j["t"][i]);
  } else {
    throw std::invalid_argument("a pose is 16 row-major numbers or {\"R\": [9], \"t\": [3]}");
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if (!m.allFinite() || (r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-4 ||
      r.determinant() < 0)
    throw std::invalid_argument("pose rotation is not a proper orthonormal matrix");
  Pose p = Pose::Identity();
  p.linear() = r;
  p.translation() = m.topRightCorner<3, 1>();
  return p;
}

}  // namespace modelseg
