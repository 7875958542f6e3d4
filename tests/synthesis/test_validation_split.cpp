// The validation split (benchmarks/validation/): same generator, categories, counts and sensor
// model as the bundled test split, another seed; only its specs (and the checksums of its
// rendering) are committed. Its specs render byte for byte to the committed checksums, and it
// shares no scene with the test split.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "dataset/dataset.hpp"
#include "models/catalog.hpp"
#include "synthesis/synth.hpp"

namespace fs = std::filesystem;
using namespace modelseg;

namespace {

const fs::path root = source_dir();
const fs::path validation = root / "benchmarks" / "validation";

const SceneModels& models() {
  static const SceneModels m = load_scene_models(load_catalog(default_catalog_path()));
  return m;
}

std::vector<SceneSpec> specs_in(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<SceneSpec> out;
  for (const auto& f : files) out.push_back(read_scene_spec(f));
  return out;
}

// benchmarks/validation/SHA256SUMS: "<sha256>  <path under the rendered root>" per line.
std::map<std::string, std::string> stored_sums() {
  std::ifstream in(validation / "SHA256SUMS");
  std::map<std::string, std::string> sums;
  std::string hash, path;
  while (in >> hash >> path) sums[path] = hash;
  return sums;
}

}  // namespace

TEST(ValidationSplit, SameCategoriesCountsAndGeneratorAsTheTestSplit) {
  const auto specs = specs_in(validation / "specs");
  ASSERT_EQ(specs.size(), 24u);
  std::map<std::string, std::map<std::string, int>> count;
  std::map<std::string, int> scenes;
  for (const auto& s : specs) {
    EXPECT_EQ(s.scene.rfind("val_" + s.category + "_", 0), 0u) << s.scene;
    ++scenes[s.category];
    for (const auto& i : s.instances) ++count[s.category][i.model];
  }
  for (const auto& c : standard_categories()) {
    EXPECT_EQ(scenes[c], 6) << c;
    EXPECT_EQ(count[c].size(), 7u) << c;
    for (const auto& [model, n] : count[c]) EXPECT_EQ(n, 12) << c << " / " << model;
  }
}

TEST(ValidationSplit, SharesNoSceneWithTheTestSplit) {
  const auto val = specs_in(validation / "specs");
  const auto test = specs_in(root / "scenes" / "specs");
  ASSERT_EQ(test.size(), 24u);
  std::set<std::string> names;
  std::set<std::uint32_t> seeds;
  for (const auto& t : test) names.insert(t.scene), seeds.insert(t.seed);
  for (const auto& v : val) {
    EXPECT_EQ(names.count(v.scene), 0u) << v.scene;
    EXPECT_EQ(seeds.count(v.seed), 0u) << v.scene << " has the seed of a test scene";
    for (const auto& t : test) {
      EXPECT_FALSE(v.camera.target.isApprox(t.camera.target, 1e-9) && v.camera.distance == t.camera.distance)
          << v.scene << " has the camera of " << t.scene;
      // No part placed where a test scene has one (world pose of any instance).
      for (const auto& vi : v.instances)
        for (const auto& ti : t.instances)
          EXPECT_FALSE(vi.model == ti.model && vi.pose.isApprox(ti.pose, 1e-6))
              << v.scene << " instance " << vi.id << " is " << t.scene << " instance " << ti.id;
    }
  }
}

TEST(ValidationSplit, EverySceneIsPhysicallyPlausible) {
  for (const auto& s : specs_in(validation / "specs"))
    EXPECT_NO_THROW(check_scene_spec(s, models(), s.scene)) << s.scene;
}

TEST(ValidationSplit, RendersByteForByteToTheCommittedChecksums) {
  // One scene per category (the whole split: scripts/make_validation.sh checks every file).
  const auto sums = stored_sums();
  ASSERT_GE(sums.size(), 3u * 24u) << "benchmarks/validation/SHA256SUMS lists every rendered file";
  const fs::path out = fs::temp_directory_path() / ("modelseg_validation_" + std::to_string(::getpid()));
  fs::remove_all(out);
  for (const auto& category : standard_categories()) {
    const SceneSpec s = read_scene_spec(validation / "specs" / ("val_" + category + "_01.json"));
    const SceneFiles made = write_scene_files(out, s, render_spec(s, models()));
    for (const fs::path& f : {made.cloud, made.groundtruth, made.labels}) {
      const std::string rel = fs::relative(f, out).generic_string();
      ASSERT_EQ(sums.count(rel), 1u) << rel << " is not in SHA256SUMS";
      EXPECT_EQ(sha256_file(f), sums.at(rel)) << rel;
    }
  }
  fs::remove_all(out);
}
