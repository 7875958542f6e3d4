// The on-disk cache of the point pair tables (recognition/point_pair_cache.hpp) on a catalogue
// model: a valid entry reads back the trained tables bit for bit; corrupt, truncated and
// other-version files are reported and rebuilt; any changed training key or model input misses;
// training gives the same tables on one thread as on two.
#include <gtest/gtest.h>

#include <omp.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/config.hpp"
#include "recognition/point_pair_cache.hpp"
#include "recognition/render_fixture.hpp"

namespace modelseg {
namespace {
namespace fs = std::filesystem;

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

/// Every field the voting reads, bit for bit.
void expect_same_tables(const PointPairModel& a, const PointPairModel& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_TRUE(same_bits(a.diameter, b.diameter));
  EXPECT_TRUE(same_bits(a.quantisation.distance_step, b.quantisation.distance_step));
  EXPECT_EQ(a.quantisation.angle_bins, b.quantisation.angle_bins);
  EXPECT_TRUE(same_bits(a.sampling_leaf, b.sampling_leaf));
  EXPECT_TRUE(same_bits(a.sampling_normal_angle, b.sampling_normal_angle));
  EXPECT_TRUE(same_bytes(a.points, b.points));
  EXPECT_TRUE(same_bytes(a.normals, b.normals));
  EXPECT_TRUE(same_bytes(a.table.sorted_keys(), b.table.sorted_keys()));
  EXPECT_TRUE(same_bytes(a.table.run_offsets(), b.table.run_offsets()));
  EXPECT_TRUE(same_bytes(a.table.all_entries(), b.table.all_entries()));
}

/// The pendulum's library (8 views, its own cache folder) and its training input.
class PointPairCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("modelseg-ppf-cache-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    library_config_.cache_dir = dir_.string();
    library_config_.views = 8;
    library_ = build_model_library(test::repo_catalog(), {"pendulum"}, library_config_);
    for (const auto& p : *library_->cloud(0)) {
      points_.push_back(p.getVector3fMap());
      normals_.push_back(p.getNormalVector3fMap());
    }
    diameter_ = library_->info(0).diameter;
  }
  void TearDown() override { fs::remove_all(dir_); }
  PointPairModel cached(const PointPairModelConfig& c = {}) {
    return cached_point_pair_model(dir_, "pendulum", points_, normals_, diameter_, c);
  }
  PointPairModel trained(const PointPairModelConfig& c = {}) {
    return train_point_pair_model("pendulum", points_, normals_, diameter_, c);
  }
  fs::path file(const PointPairModelConfig& c = {}) const {
    return point_pair_cache_entry(dir_, "pendulum", points_, normals_, diameter_, c).file;
  }
  fs::path dir_;
  ModelLibraryConfig library_config_;
  ModelLibraryPtr library_;
  std::vector<Eigen::Vector3f> points_, normals_;
  double diameter_ = 0;
};

TEST_F(PointPairCache, SecondTrainingReadsTheSameTables) {
  const PointPairModelsPtr first = train_point_pair_models(*library_, PointPairModelConfig{});
  ASSERT_EQ(first->models.size(), 1u);
  EXPECT_FALSE(first->models[0].from_cache);
  ASSERT_TRUE(fs::exists(file()));
  EXPECT_EQ(file().parent_path(), dir_);  // beside the library's descriptors
  EXPECT_EQ(file().filename().string().rfind("ppf-pendulum-", 0), 0u) << file();
  const PointPairModelsPtr second = train_point_pair_models(*library_, PointPairModelConfig{});
  EXPECT_TRUE(second->models[0].from_cache);
  const PointPairModel& m = second->models[0];
  EXPECT_GT(m.points.size(), 100u);
  EXPECT_GT(m.table.distinct_keys(), 1000);
  EXPECT_GT(m.table.entries(), 10 * m.points.size());
  expect_same_tables(first->models[0], m);
  // A run without the library's cache neither reads nor writes one.
  library_config_.use_cache = false;
  fs::remove(file());
  const ModelLibraryPtr uncached = build_model_library(test::repo_catalog(), {"pendulum"}, library_config_);
  EXPECT_FALSE(train_point_pair_models(*uncached, PointPairModelConfig{})->models[0].from_cache);
  EXPECT_FALSE(fs::exists(file()));
}

TEST_F(PointPairCache, CorruptTruncatedAndOtherVersionFilesAreReportedAndRebuilt) {
  const PointPairModel reference = trained();
  cached();
  const fs::path f = file();
  const auto size = fs::file_size(f);
  auto expect_rebuilt = [&](const std::string& says) {
    ::testing::internal::CaptureStderr();
    const PointPairModel m = cached();
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find(f.string()), std::string::npos) << err;
    EXPECT_NE(err.find(says), std::string::npos) << err;
    EXPECT_NE(err.find("rebuilding"), std::string::npos) << err;
    EXPECT_FALSE(m.from_cache);
    expect_same_tables(reference, m);
    EXPECT_EQ(fs::file_size(f), size);  // written again, whole
    EXPECT_TRUE(cached().from_cache);
  };
  {
    // Bytes in the middle of the table entries.
    std::fstream s(f, std::ios::in | std::ios::out | std::ios::binary);
    s.seekp(static_cast<std::streamoff>(size * 3 / 4));
    s.write("\x7f\x7f\x7f\x7f", 4);
  }
  expect_rebuilt("corrupt (checksum mismatch)");
  fs::resize_file(f, size / 2);
  expect_rebuilt("corrupt");
  fs::resize_file(f, 10);
  expect_rebuilt("corrupt");
  {
    std::fstream s(f, std::ios::in | std::ios::out | std::ios::binary);
    s.seekp(static_cast<std::streamoff>(std::strlen("MODELSEG-PPF ")));
    s.write("0", 1);
  }
  expect_rebuilt("has format version 0 (this program reads 1)");
}

TEST_F(PointPairCache, AnyChangedTrainingKeyOrModelInputMisses) {
  const PointPairModelConfig base;
  cached(base);
  const fs::path base_file = file(base);
  const nlohmann::json keys = to_json(base);
  ASSERT_EQ(keys.size(), 5u);  // every PointPairModelConfig key, each changed below
  for (const auto& [key, value] : keys.items()) {
    nlohmann::json changed;
    changed[key] = value.is_number_integer() ? nlohmann::json(value.get<int>() + 2)
                                             : nlohmann::json(value.get<double>() * 1.2);
    PointPairModelConfig c = base;
    apply_config(changed, "test", c);
    EXPECT_NE(file(c), base_file) << key;
    if (key == "angle_bins" || key == "distance_step") {  // training those two is quick
      ::testing::internal::CaptureStderr();
      const PointPairModel m = cached(c);
      EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << key;  // a miss, no warning
      EXPECT_FALSE(m.from_cache) << key;
      EXPECT_TRUE(cached(c).from_cache) << key;
      expect_same_tables(trained(c), m);
    }
  }
  EXPECT_TRUE(fs::exists(base_file));  // other settings' files are kept
  EXPECT_TRUE(cached(base).from_cache);
  // The model: one point moved by 0.1 mm, one normal flipped, another diameter.
  const auto keep = points_;
  points_[7].x() += 1e-4f;
  EXPECT_NE(file(base), base_file);
  EXPECT_FALSE(cached(base).from_cache);
  points_ = keep;
  normals_[7] = -normals_[7];
  EXPECT_NE(file(base), base_file);
  normals_[7] = -normals_[7];
  const double diameter = diameter_;
  diameter_ *= 1.0001;
  EXPECT_NE(file(base), base_file);
  diameter_ = diameter;
  EXPECT_EQ(file(base), base_file);
}

TEST_F(PointPairCache, TrainingIsTheSameOnOneAndTwoThreads) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const PointPairModel one = trained();
  omp_set_num_threads(2);
  const PointPairModel two = trained();
  omp_set_num_threads(threads);
  EXPECT_GT(one.table.entries(), 10000u);
  expect_same_tables(one, two);
}

}  // namespace
}  // namespace modelseg
