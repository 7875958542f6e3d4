// The model library (paper section 3.1, offline part): descriptors from rendered views, the
// on-disk cache (hit, stale, corrupt), and models too small to describe.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include "core/error.hpp"
#include "recognition/detail/library_data.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;

class LibraryCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("modelseg-cache-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    config_.cache_dir = dir_.string();
    config_.views = 8;  // small and quick
  }
  void TearDown() override { fs::remove_all(dir_); }
  ModelLibraryPtr build() { return build_model_library(test::repo_catalog(), {"bolt sensor"}, config_); }
  fs::path cache_file() const {
    for (const auto& e : fs::directory_iterator(dir_)) return e.path();
    return {};
  }
  fs::path dir_;
  ModelLibraryConfig config_;
};

bool same_model(const detail::LibraryModel& a, const detail::LibraryModel& b) {
  if (a.keypoints.size() != b.keypoints.size() || a.cloud->size() != b.cloud->size() ||
      a.sparse->size() != b.sparse->size())
    return false;
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
    if (a.keypoints[i] != b.keypoints[i]) return false;
    for (int k = 0; k < kDescriptorLength; ++k)
      if ((*a.descriptors)[i].descriptor[k] != (*b.descriptors)[i].descriptor[k]) return false;
  }
  // Every field the methods read, bit for bit: a run that builds the models must give the same
  // results as one that reads them from the cache.
  auto same_points = [](const ModelCloud& x, const ModelCloud& y) {
    for (std::size_t i = 0; i < x.size(); ++i)
      if (std::memcmp(x[i].data, y[i].data, sizeof(x[i].data)) != 0 ||
          std::memcmp(x[i].data_n, y[i].data_n, sizeof(x[i].data_n)) != 0 || x[i].curvature != y[i].curvature)
        return false;
    return true;
  };
  if (!same_points(*a.cloud, *b.cloud) || !same_points(*a.sparse, *b.sparse)) return false;
  if (a.info.diameter != b.info.diameter) return false;
  return a.descriptor_matrix == b.descriptor_matrix && a.descriptor_norms2 == b.descriptor_norms2;
}

TEST_F(LibraryCache, SecondBuildReadsTheCache) {
  const ModelLibraryPtr first = build();
  ASSERT_EQ(first->size(), 1);
  EXPECT_FALSE(first->from_cache(0));
  EXPECT_GT(first->keypoint_count(0), 20);
  ASSERT_TRUE(fs::exists(cache_file()));
  const ModelLibraryPtr second = build();
  EXPECT_TRUE(second->from_cache(0));
  EXPECT_TRUE(same_model(first->model(0), second->model(0)));
  EXPECT_EQ(second->name(0), "bolt sensor");
  EXPECT_NEAR(second->info(0).diameter, first->info(0).diameter, 1e-9);
}

TEST_F(LibraryCache, ChangedConfigurationRebuilds) {
  build();
  config_.keypoint_spacing *= 1.5;
  const ModelLibraryPtr other = build();
  EXPECT_FALSE(other->from_cache(0));
  EXPECT_TRUE(build()->from_cache(0));  // and the new entry is cached
  config_.use_cache = false;
  EXPECT_FALSE(build()->from_cache(0));
}

TEST_F(LibraryCache, CorruptFileIsReportedAndRebuilt) {
  const ModelLibraryPtr first = build();
  const fs::path file = cache_file();
  {
    // Flip bytes in the middle of the descriptors.
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(file) / 2));
    f.write("\x7f\x7f\x7f\x7f", 4);
  }
  ::testing::internal::CaptureStderr();
  const ModelLibraryPtr rebuilt = build();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find(file.string()), std::string::npos) << err;
  EXPECT_NE(err.find("corrupt"), std::string::npos) << err;
  EXPECT_FALSE(rebuilt->from_cache(0));
  EXPECT_TRUE(same_model(first->model(0), rebuilt->model(0)));
  // Truncated too.
  fs::resize_file(file, 100);
  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(build()->from_cache(0));
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("corrupt"), std::string::npos);
  EXPECT_TRUE(build()->from_cache(0));
}

TEST(Library, ModelTooSmallForADescriptorIsAnInputError) {
  ModelCloudInput in;
  in.info.name = "speck";
  auto cloud = std::make_shared<ModelCloud>();
  for (int i = 0; i < 5; ++i) {
    ModelPoint p;
    p.x = 0.001f * i, p.y = 0.f, p.z = 1.f;
    p.normal_x = p.normal_y = 0.f, p.normal_z = -1.f;
    cloud->push_back(p);
  }
  in.cloud = cloud;
  try {
    build_model_library({in}, ModelLibraryConfig{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("speck"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("too few"), std::string::npos) << e.what();
  }
}

TEST(Library, UnknownModelNameIsAnInputError) {
  EXPECT_THROW(build_model_library(test::repo_catalog(), {"no such part"}, test::test_library_config()),
               InputError);
}

TEST(Library, ViewKeypointsLieOnTheModel) {
  const ModelLibraryPtr lib =
      build_model_library(test::repo_catalog(), {"faceplate"}, test::test_library_config());
  const auto& m = lib->model(0);
  ASSERT_GT(m.keypoints.size(), 100u);
  // Each keypoint (from a rendered view, mapped back) is within 3 mm of a dense surface sample
  // (random samples at 2 mm spacing: a point has none within 3 mm with probability e^-2.25pi).
  pcl::search::KdTree<ModelPoint> tree;
  tree.setInputCloud(m.cloud);
  int far = 0;
  for (const auto& k : m.keypoints) {
    ModelPoint q;
    q.getVector3fMap() = k;
    pcl::Indices i(1);
    std::vector<float> d(1);
    tree.nearestKSearch(q, 1, i, d);
    far += d[0] > 0.003f * 0.003f;
  }
  EXPECT_LT(far, static_cast<int>(m.keypoints.size() / 100));
  EXPECT_EQ(m.descriptors->size(), m.keypoints.size());
}

}  // namespace
}  // namespace modelseg
