#include <gtest/gtest.h>

#include <filesystem>

#include "core/io.hpp"
#include "core/pose.hpp"

namespace fs = std::filesystem;

TEST(Io, AtomicWriteLeavesNoTemporaryOnFailure) {
  const auto dir = fs::temp_directory_path() / "modelseg_test_io";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto target = dir / "result.json";
  modelseg::write_text_atomic(target, "old");
  EXPECT_THROW(modelseg::write_file_atomic(target,
                                           [](const fs::path& tmp) {
                                             modelseg::write_text_atomic(tmp, "half");
                                             throw std::runtime_error("boom");
                                           }),
               std::runtime_error);
  EXPECT_EQ(modelseg::read_text_file(target), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(Io, Sha256OfKnownString) {
  EXPECT_EQ(modelseg::sha256_text("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Pose, RoundTripsRowMajor) {
  modelseg::Pose p = modelseg::Pose::Identity();
  p.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.1, -0.2, 0.9);
  const auto j = modelseg::pose_to_json(p);
  ASSERT_EQ(j.size(), 16u);
  EXPECT_DOUBLE_EQ(j[3].get<double>(), 0.1);
  EXPECT_TRUE(modelseg::pose_from_json(j).isApprox(p, 1e-12));
  auto bad = j;
  bad[0] = 2.0;
  EXPECT_THROW(modelseg::pose_from_json(bad), std::invalid_argument);
}
