#include "dataset/bop_io.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace modelseg {
namespace fs = std::filesystem;
using nlohmann::json;

json rotation_to_bop(const Pose& pose) {
  json r = json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.push_back(pose.linear()(i, j));
  return r;
}

json translation_to_bop(const Pose& pose) {
  const Eigen::Vector3d t = pose.translation() * 1000.0;
  return json{t.x(), t.y(), t.z()};
}

Pose pose_from_bop(const json& R, const json& t, const fs::path& file, const std::string& where) {
  auto numbers = [&](const json& j, std::size_t n, const char* what) {
    if (!j.is_array() || j.size() != n)
      throw InputError(file, where + ": " + what + " must be a list of " + std::to_string(n) + " numbers");
    std::vector<double> v;
    for (const auto& x : j) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw InputError(file, where + ": " + what + " must hold finite numbers");
      v.push_back(x.get<double>());
    }
    return v;
  };
  const auto r = numbers(R, 9, "R");
  const auto tv = numbers(t, 3, "t");
  Eigen::Matrix3d m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = r[std::size_t(i)];
  const double off = (m * m.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > 1e-4 || m.determinant() < 0)
    throw InputError(file, where + ": R is not a rotation matrix (|R R^T - I| = " + std::to_string(off) +
                               ", det = " + std::to_string(m.determinant()) + ")");
  // Re-orthonormalise the rounded numbers (BOP files carry 8 to 15 digits).
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Pose p = Pose::Identity();
  p.linear() = svd.matrixU() * svd.matrixV().transpose();
  p.translation() = Eigen::Vector3d(tv[0], tv[1], tv[2]) / 1000.0;
  return p;
}

void check_output_folder(const fs::path& out) {
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out)))
    throw InputError(out, "output folder exists and is not empty");
}

int write_bop_folder(const fs::path& out, const std::function<int(const fs::path&)>& write) {
  check_output_folder(out);
  fs::path tmp = out;
  tmp += ".tmp";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  int result = 0;
  try {
    result = write(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  if (fs::exists(out)) fs::remove(out);
  fs::rename(tmp, out);
  return result;
}

}  // namespace modelseg
