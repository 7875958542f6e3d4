// Bad input to the synthesis: a clear error naming the file and the problem, and no files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/source_dir.hpp"
#include "dataset/scene_cloud.hpp"
#include "models/catalog.hpp"
#include "synthesis/synth.hpp"

namespace fs = std::filesystem;
using namespace modelseg;

namespace {

const fs::path root = modelseg::source_dir();

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("modelseg_synth_bad_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const SceneModels& models() {
  static const SceneModels m = load_scene_models(load_catalog(default_catalog_path()));
  return m;
}

nlohmann::json committed_spec() { return read_json(root / "scenes" / "specs" / "simple_01.json"); }

std::string check_error(const nlohmann::json& j, const fs::path& file) {
  try {
    check_scene_spec(scene_spec_from_json(j, file), models(), file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Runs the CLI; returns the exit code, stderr in `err`.
int run_cli(const std::string& args, std::string& err) {
  const char* bin = std::getenv("MODELSEG_BINARY");
  const fs::path errfile =
      fs::temp_directory_path() / ("modelseg_synth_cli_" + std::to_string(::getpid()) + ".err");
  const int rc = std::system((std::string(bin) + " " + args + " > /dev/null 2> " + errfile.string()).c_str());
  err = read_text_file(errfile);
  fs::remove(errfile);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

bool have_cli() {
  const char* bin = std::getenv("MODELSEG_BINARY");
  return bin && fs::exists(bin);
}

std::size_t files_under(const fs::path& d) {
  std::size_t n = 0;
  if (!fs::exists(d)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(d)) n += e.is_regular_file();
  return n;
}

}  // namespace

TEST(BadSpec, UnknownModelIsNamed) {
  nlohmann::json j = committed_spec();
  j["instances"][3]["model"] = "flux capacitor";
  const std::string e = check_error(j, "bad.json");
  EXPECT_NE(e.find("bad.json: instances[3] names unknown model \"flux capacitor\""), std::string::npos) << e;
  EXPECT_NE(e.find("\"pendulum head\""), std::string::npos) << "lists the known models: " << e;
}

TEST(BadSpec, PoseBelowTheTable) {
  nlohmann::json j = committed_spec();
  j["instances"][0]["pose"]["t"][2] = -0.03;
  const std::string e = check_error(j, "low.json");
  EXPECT_NE(e.find("low.json: instance 1"), std::string::npos) << e;
  EXPECT_NE(e.find("below the table top"), std::string::npos) << e;
}

TEST(BadSpec, OverlappingParts) {
  nlohmann::json j = committed_spec();
  j["instances"][1]["pose"] = j["instances"][0]["pose"];
  if (j["instances"][1]["model"] != j["instances"][0]["model"])
    j["instances"][1]["model"] = j["instances"][0]["model"];
  const std::string e = check_error(j, "overlap.json");
  EXPECT_NE(e.find("overlap.json: instance 1"), std::string::npos) << e;
  EXPECT_NE(e.find("interpenetrate"), std::string::npos) << e;
}

TEST(BadSpec, FloatingPartAndMalformedFields) {
  nlohmann::json j = committed_spec();
  j["instances"][0]["pose"]["t"][2] = j["instances"][0]["pose"]["t"][2].get<double>() + 0.2;
  EXPECT_NE(check_error(j, "float.json").find("floats"), std::string::npos);
  nlohmann::json k = committed_spec();
  k["camera"]["distance"] = -1;
  EXPECT_NE(check_error(k, "cam.json").find("cam.json: camera.distance is -1"), std::string::npos);
  nlohmann::json l = committed_spec();
  l["instances"][2]["id"] = l["instances"][1]["id"];
  EXPECT_NE(check_error(l, "ids.json").find("is used twice"), std::string::npos);
  nlohmann::json m = committed_spec();
  m["instances"][0]["pose"]["R"][0] = 2.0;
  EXPECT_NE(check_error(m, "rot.json").find("rot.json: instances[0].pose"), std::string::npos);
}

TEST(BadSpec, WritingIsAllOrNothing) {
  const fs::path out = fresh_dir("atomic");
  const SceneSpec s = read_scene_spec(root / "scenes" / "specs" / "simple_01.json");
  const RenderedScene r = render_spec(s, models());
  // The label image's place is taken by a folder: nothing of the scene may remain.
  fs::create_directories(out / "groundtruth" / "simple_01.labels.png");
  EXPECT_THROW(write_scene_files(out, s, r), InputError);
  EXPECT_FALSE(fs::exists(out / "scenes" / "simple" / "simple_01.pcd"));
  EXPECT_FALSE(fs::exists(out / "groundtruth" / "simple_01.json"));
  EXPECT_EQ(files_under(out), 0u);
}

TEST(Cli, BadSpecExitsNonZeroAndWritesNothing) {
  if (!have_cli()) GTEST_SKIP() << "MODELSEG_BINARY not set or not built";
  const fs::path d = fresh_dir("cli");
  nlohmann::json good = committed_spec();
  nlohmann::json bad = committed_spec();
  bad["scene"] = "simple_99";
  bad["instances"][5]["model"] = "widget";
  write_json_atomic(d / "specs" / "a_good.json", good);
  write_json_atomic(d / "specs" / "b_bad.json", bad);
  std::string err;
  EXPECT_EQ(run_cli("synth --root " + (d / "out").string() + " --specs " + (d / "specs").string(), err), 2);
  EXPECT_NE(err.find("b_bad.json: instances[5] names unknown model \"widget\""), std::string::npos) << err;
  EXPECT_EQ(files_under(d / "out"), 0u) << "the good spec must not be rendered either";
}

TEST(Cli, DatasetCheckReportsMismatchedAndTruncatedFiles) {
  if (!have_cli()) GTEST_SKIP() << "MODELSEG_BINARY not set or not built";
  const fs::path d = fresh_dir("check");
  for (const char* f :
       {"scenes/simple/simple_01.pcd", "groundtruth/simple_01.json", "groundtruth/simple_01.labels.png",
        "scenes/dense/dense_01.pcd", "groundtruth/dense_01.json", "groundtruth/dense_01.labels.png"}) {
    fs::create_directories((d / f).parent_path());
    fs::copy_file(root / f, d / f);
  }
  std::string err;
  // A dataset needs its catalogue, as `bench` requires (one check for both).
  EXPECT_EQ(run_cli("dataset check --dataset " + d.string(), err), 2);
  EXPECT_NE(err.find((d / "models" / "models.json").string() + ": model catalogue not found"),
            std::string::npos)
      << err;
  fs::copy(root / "models", d / "models", fs::copy_options::recursive);
  EXPECT_EQ(run_cli("dataset check --dataset " + d.string(), err), 0) << err;
  // Ground truth without a scene, and a scene without ground truth.
  fs::copy_file(root / "groundtruth" / "clutter_01.json", d / "groundtruth" / "clutter_01.json");
  fs::remove(d / "groundtruth" / "dense_01.json");
  EXPECT_EQ(run_cli("dataset check --dataset " + d.string(), err), 2);
  EXPECT_NE(err.find("clutter_01.json: ground truth without a scene"), std::string::npos) << err;
  EXPECT_NE(err.find("dense_01.pcd: scene without ground truth"), std::string::npos) << err;
  // A truncated cloud: found by the plain check (the header against the file's size, as bench
  // checks it before any work) and the deep one, named.
  fs::remove(d / "groundtruth" / "clutter_01.json");
  fs::remove_all(d / "scenes" / "dense");
  const std::string bytes = read_text_file(d / "scenes" / "simple" / "simple_01.pcd");
  write_text_atomic(d / "scenes" / "simple" / "simple_01.pcd", bytes.substr(0, bytes.size() - 1000));
  EXPECT_EQ(run_cli("dataset check --dataset " + d.string(), err), 2);
  EXPECT_NE(err.find("simple_01.pcd: truncated PCD"), std::string::npos) << err;
  EXPECT_EQ(run_cli("dataset check --deep --dataset " + d.string(), err), 2);
  EXPECT_NE(err.find("simple_01.pcd: truncated PCD"), std::string::npos) << err;
  EXPECT_THROW(load_scene_cloud(d / "scenes" / "simple" / "simple_01.pcd"), InputError);
}
