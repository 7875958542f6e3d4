// models/models.json: reading, reproducing it with `models build`, and its error cases.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "models/build_models.hpp"
#include "models/catalog.hpp"
#include "models/mesh_check.hpp"
#include "models/mesh_io.hpp"
#include "models/parts.hpp"
#include "models/test_util.hpp"

namespace fs = std::filesystem;
using namespace modelseg;

namespace {

using namespace modelseg_test;

TEST(Catalog, CommittedCatalogHasTheSevenPartsInMetres) {
  const Catalog cat = load_catalog(default_catalog_path());
  ASSERT_EQ(cat.models.size(), 7u);
  const std::vector<std::string> names{"faceplate",    "separator",   "pendulum",     "shaft",
                                       "bolt angular", "bolt sensor", "pendulum head"};
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(cat.models[i].name, names[i]);
  for (const auto& m : cat.models) {
    EXPECT_EQ(m.units, "mm");
    EXPECT_TRUE(fs::exists(m.file)) << m.file;
    const Mesh mesh = load_mesh(m.file, m.units);
    EXPECT_TRUE(check_mesh(mesh).closed_outward()) << m.name;
    // Diameter (BOP: largest vertex distance) in metres, as the loaded mesh has it.
    EXPECT_NEAR(m.diameter, mesh_diameter(mesh), 1e-6) << m.name;
  }
  // Shaft: from one tip's d27 rim to the opposite side of the other tip's, 60 apart.
  EXPECT_NEAR(cat.at("shaft").diameter, std::hypot(27.0, 60.0) * 1e-3, 0.05e-3);
  EXPECT_TRUE(cat.contains("bolt sensor"));
  EXPECT_FALSE(cat.contains("milk"));
  // Shared colours: the colour segmentation cannot tell these apart.
  EXPECT_EQ(cat.at("faceplate").color, cat.at("separator").color);
  EXPECT_EQ(cat.at("pendulum").color, cat.at("pendulum head").color);
  EXPECT_EQ(cat.at("shaft").color, cat.at("bolt sensor").color);
}

TEST(Catalog, UnknownModelNameNamesTheCatalogue) {
  const Catalog cat = load_catalog(default_catalog_path());
  const std::string msg = input_error([&] { cat.at("flux capacitor"); });
  EXPECT_TRUE(contains(msg, "models.json")) << msg;
  EXPECT_TRUE(contains(msg, "flux capacitor")) << msg;
  EXPECT_TRUE(contains(msg, "\"pendulum head\"")) << msg;
}

TEST(Catalog, BuildReproducesTheCommittedModelsByteForByte) {
  const fs::path out = temp_dir("build");
  const auto written = build_models(out);
  EXPECT_EQ(written.size(), 8u);
  const fs::path committed = fs::path(modelseg::source_dir()) / "models";
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(committed)) {
    if (!entry.is_regular_file()) continue;
    const fs::path mine = out / entry.path().filename();
    ASSERT_TRUE(fs::exists(mine)) << mine << " was not written";
    EXPECT_EQ(sha256_file(mine), sha256_file(entry.path())) << entry.path().filename();
    ++n;
  }
  EXPECT_EQ(n, written.size());
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_FALSE(contains(e.path().string(), ".tmp")) << e.path();
}

TEST(Catalog, CliBuildReproducesTheCommittedModels) {
  const char* bin = std::getenv("MODELSEG_BINARY");
  if (!bin || !fs::exists(bin)) GTEST_SKIP() << "MODELSEG_BINARY not set or not built (run through ctest)";
  const fs::path out = temp_dir("cli");
  const std::string cmd = std::string(bin) + " models build --out " + out.string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_EQ(read_text_file(out / "models.json"), read_text_file(default_catalog_path()));
  EXPECT_EQ(sha256_file(out / "bolt_sensor.ply"),
            sha256_file(fs::path(modelseg::source_dir()) / "models/bolt_sensor.ply"));
}

// A valid one-model catalogue beside a copy of the shaft mesh, to break in one place.
struct Fixture {
  fs::path dir;
  nlohmann::json j;
  explicit Fixture(const std::string& name) : dir(temp_dir(name)) {
    fs::copy_file(fs::path(modelseg::source_dir()) / "models/shaft.ply", dir / "shaft.ply");
    j = read_json(default_catalog_path());
    j["models"] = nlohmann::json::array({j["models"][3]});
  }
  fs::path write() const {
    write_json_atomic(dir / "models.json", j);
    return dir / "models.json";
  }
  std::string error() const {
    const fs::path p = write();
    return input_error([&] { load_catalog(p); });
  }
};

TEST(Catalog, FixtureIsValidAndConvertsUnits) {
  Fixture f("valid");
  const Catalog cat = load_catalog(f.write());
  ASSERT_EQ(cat.models.size(), 1u);
  EXPECT_EQ(cat.models[0].file, (f.dir / "shaft.ply").lexically_normal());
  // The square collar: quarter turns about z and the flips (7 besides the identity), nothing continuous.
  EXPECT_EQ(cat.models[0].symmetries_discrete.size(), 7u);
  EXPECT_TRUE(cat.models[0].symmetries_continuous.empty());
  f.j["models"][0]["symmetries_continuous"] = {{{"axis", {0, 0, 2}}, {"offset", {0, 0, 0}}}};
  ASSERT_EQ(load_catalog(f.write()).models[0].symmetries_continuous.size(), 1u);
  EXPECT_TRUE(
      load_catalog(f.write()).models[0].symmetries_continuous[0].axis.isApprox(Eigen::Vector3d::UnitZ()));
  // Translations of symmetries are converted to metres.
  f.j["models"][0]["symmetries_discrete"][0][3] = 20.0;  // 20 mm
  f.j["models"][0]["units"] = "cm";
  f.j["models"][0]["diameter"] = 6.58;
  const Catalog cm = load_catalog(f.write());
  EXPECT_NEAR(cm.models[0].symmetries_discrete[0].translation().x(), 0.2, 1e-12);
  EXPECT_NEAR(cm.models[0].diameter, 0.0658, 1e-12);
}

TEST(Catalog, ErrorsNameTheFileTheEntryAndTheProblem) {
  struct Case {
    std::function<void(nlohmann::json&)> breakit;
    std::string expect;
  };
  const std::vector<Case> cases{
      {[](auto& j) {
         j["models"][0]["colour"] = {1, 2, 3};
       },
       "unknown key \"colour\""},
      {[](auto& j) { j["models"][0]["file"] = "nowhere.ply"; }, "nowhere.ply not found"},
      {[](auto& j) { j["models"][0]["units"] = "inch"; }, "unknown units \"inch\""},
      {[](auto& j) { j["models"][0].erase("units"); }, "\"units\" must be"},
      {[](auto& j) { j["models"][0].erase("name"); }, "\"name\" must be a non-empty string"},
      {[](auto& j) { j["models"][0]["symmetries_discrete"][0][0] = 2.0; },
       "symmetries_discrete[0] is not a rotation"},
      {[](auto& j) {
         j["models"][0]["symmetries_discrete"][0] = {1, 0, 0};
       },
       "symmetries_discrete[0] must be 16 numbers"},
      {[](auto& j) {
         j["models"][0]["symmetries_discrete"][0] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
       },
       "is a reflection"},
      {[](auto& j) {
         j["models"][0]["symmetries_continuous"] = {{{"axis", {0, 0, 0}}, {"offset", {0, 0, 0}}}};
       },
       "axis must not be zero"},
      {[](auto& j) {
         j["models"][0]["color"] = {300, 0, 0};
       },
       "color must be 3 integers 0..255"},
      {[](auto& j) { j["models"][0]["diameter"] = -1; }, "diameter must be positive"},
      {[](auto& j) { j["models"].push_back(j["models"][0]); }, "models[1] (\"shaft\"): duplicate model name"},
      {[](auto& j) { j["extra"] = 1; }, "unknown top-level key \"extra\""},
      {[](auto& j) { j["models"] = nlohmann::json::array(); }, "\"models\" is empty"},
  };
  for (const auto& c : cases) {
    Fixture f("errors");
    c.breakit(f.j);
    const std::string msg = f.error();
    EXPECT_TRUE(contains(msg, (f.dir / "models.json").string())) << msg;
    EXPECT_TRUE(contains(msg, c.expect)) << "expected \"" << c.expect << "\" in: " << msg;
  }
  // Entry-level errors name the entry.
  Fixture f("entry");
  f.j["models"][0]["units"] = "inch";
  EXPECT_TRUE(contains(f.error(), "models[0] (\"shaft\")"));
}

TEST(Catalog, InvalidJsonAndMissingCatalogue) {
  const fs::path dir = temp_dir("json");
  write_text_atomic(dir / "models.json", "{\"models\": [ {\"name\": ");
  const std::string msg = input_error([&] { load_catalog(dir / "models.json"); });
  EXPECT_TRUE(contains(msg, "models.json")) << msg;
  EXPECT_TRUE(contains(msg, "invalid JSON")) << msg;
  const std::string missing = input_error([&] { load_catalog(dir / "absent.json"); });
  EXPECT_TRUE(contains(missing, "absent.json")) << missing;
  EXPECT_TRUE(contains(missing, "not found")) << missing;
}

}  // namespace
