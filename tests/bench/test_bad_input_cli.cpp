// Issue 15 through the command line: every bad input named, exit code 2, nothing silently
// wrong. Runs the built program ($MODELSEG_BINARY, set by ctest).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include <pcl/io/pcd_io.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/output_set.hpp"
#include "core/source_dir.hpp"
#include "dataset/png_io.hpp"
#include "dataset/scene_cloud.hpp"
#include "mini_dataset.hpp"

namespace {
namespace fs = std::filesystem;
using namespace modelseg;
using nlohmann::json;

const fs::path repo = modelseg::source_dir();

struct Cli {
  int code = -1;
  std::string out, err;
};

Cli run(const std::string& args) {
  const char* bin = std::getenv("MODELSEG_BINARY");
  const fs::path base = fs::temp_directory_path() / ("modelseg_badcli_" + std::to_string(::getpid()));
  const int rc = std::system(
      (std::string(bin) + " " + args + " > " + base.string() + ".out 2> " + base.string() + ".err").c_str());
  Cli c;
  c.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  c.out = read_text_file(base.string() + ".out");
  c.err = read_text_file(base.string() + ".err");
  fs::remove(base.string() + ".out");
  fs::remove(base.string() + ".err");
  return c;
}

class BadInputCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* bin = std::getenv("MODELSEG_BINARY");
    if (!bin || !fs::exists(bin)) GTEST_SKIP() << "MODELSEG_BINARY not set (run through ctest)";
    dir_ = fs::temp_directory_path() / ("modelseg_badcli_dir_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }
  /// `dataset check CHECK_ARGS` and `bench` on `root` both exit 2 saying `expected`, and bench
  /// writes no results. Returns bench's output.
  Cli expect_check_and_bench_refuse(const fs::path& root, const std::string& check_args,
                                    const std::string& expected) {
    const Cli check = run("dataset check " + check_args + "--dataset " + root.string());
    EXPECT_EQ(check.code, 2);
    EXPECT_TRUE(has(check.err, expected)) << check.err;
    write_json_atomic(dir_ / "c.json", json{{"dataset", root.string()}, {"figures", false}});
    const Cli bench =
        run("bench --config " + (dir_ / "c.json").string() + " --out " + (dir_ / "out").string());
    EXPECT_EQ(bench.code, 2);
    EXPECT_TRUE(has(bench.err, expected)) << bench.err;
    EXPECT_FALSE(fs::exists(dir_ / "out" / "results.json"));
    return bench;
  }
  fs::path dir_;
};

// Errors naming the file, item 1: numbers that overflow a double, in every kind of JSON file.
TEST_F(BadInputCli, OverflowingNumberInAConfigNamesTheFile) {
  write_text_atomic(dir_ / "c.json", "{\"threads\": 1e999}");
  const Cli c = run("config --print --config " + (dir_ / "c.json").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "c.json").string() + ": invalid JSON")) << c.err;
}

TEST_F(BadInputCli, OverflowingNumberInModelsJsonNamesTheFile) {
  std::string text = read_text_file(repo / "models" / "models.json");
  const auto at = text.find("\"diameter\":");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + std::strlen("\"diameter\":"), " 1e999, \"x\":");
  fs::create_directories(dir_ / "m");
  write_text_atomic(dir_ / "m" / "models.json", text);
  const Cli c = run("models list --models " + (dir_ / "m" / "models.json").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "m" / "models.json").string() + ": invalid JSON")) << c.err;
}

TEST_F(BadInputCli, DatasetCheckListsEveryBadGroundTruthFile) {
  const fs::path root = test::make_mini_dataset("badcli_gt");
  for (const char* s : {"simple_a", "dense_a"}) {
    std::string t = read_text_file(root / "groundtruth" / (std::string(s) + ".json"));
    t.insert(t.find('{') + 1, "\"overflow\": 1e999, ");
    write_text_atomic(root / "groundtruth" / (std::string(s) + ".json"), t);
  }
  const Cli c = run("dataset check --dataset " + root.string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (root / "groundtruth" / "simple_a.json").string() + ": invalid JSON")) << c.err;
  EXPECT_TRUE(has(c.err, (root / "groundtruth" / "dense_a.json").string() + ": invalid JSON")) << c.err;
  EXPECT_TRUE(has(c.err, "2 problem(s)")) << c.err;
  fs::remove_all(root);
}

TEST_F(BadInputCli, OverflowingNumberInResultsJsonNamesTheFile) {
  fs::create_directories(dir_ / "a");
  std::string t = read_text_file(repo / "results" / "reference-ci" / "results.json");
  t.insert(t.find('{') + 1, "\"overflow\": -1e999, ");
  write_text_atomic(dir_ / "a" / "results.json", t);
  const Cli c = run("compare " + (dir_ / "a").string() + " " + (repo / "results" / "reference-ci").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "a" / "results.json").string() + ": invalid JSON")) << c.err;
}

// Item 2: a PCD header claiming more than the file holds.
TEST_F(BadInputCli, PcdHeaderClaimingAHugeSizeNamesTheFile) {
  const std::string header =
      "VERSION 0.7\nFIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 100000000\n"
      "HEIGHT 100000\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 10000000000000\nDATA binary\n";
  write_text_atomic(dir_ / "huge.pcd", header + std::string(64, '\0'));
  Cli c = run("segment --scene " + (dir_ / "huge.pcd").string() + " --out " + (dir_ / "l.pcd").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "huge.pcd").string() + ": implausible PCD header")) << c.err;
  // A compressed body whose stated uncompressed size is 4 GB.
  std::string body(8, '\0');
  const std::uint32_t sizes[2] = {16, 0xFFFFFFF0u};
  std::memcpy(body.data(), sizes, 8);
  write_text_atomic(dir_ / "zip.pcd",
                    "VERSION 0.7\nFIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 640\n"
                    "HEIGHT 480\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 307200\nDATA binary_compressed\n" +
                        body + std::string(16, 'a'));
  c = run("segment --scene " + (dir_ / "zip.pcd").string() + " --out " + (dir_ / "l.pcd").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "zip.pcd").string() + ": corrupt PCD")) << c.err;
  EXPECT_FALSE(fs::exists(dir_ / "l.pcd"));
}

// Item 3: outputs that cannot be written.
TEST_F(BadInputCli, SegmentOutNamingAFolderIsAClearError) {
  fs::create_directories(dir_ / "taken");
  const Cli c = run("segment --scene " + (repo / "scenes" / "simple" / "simple_01.pcd").string() + " --out " +
                    (dir_ / "taken").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "taken").string() + ": is a folder")) << c.err;
  EXPECT_FALSE(has(c.err, "filesystem error")) << c.err;
}

TEST_F(BadInputCli, RecognizeChecksItsOutputBeforeAnyWork) {
  // The scene does not exist either: the output is checked first, so its error is the one given.
  const Cli c = run("recognize --scene " + (dir_ / "absent.pcd").string() + " --models " +
                    (repo / "models").string() + " --out /proc/modelseg-cannot-write/out.json");
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, "/proc/modelseg-cannot-write/out.json: cannot be written")) << c.err;
  EXPECT_FALSE(has(c.err, "absent.pcd")) << c.err;
}

TEST_F(BadInputCli, UnwritableLabelsPcdNamesTheFile) {
  // PCL's writer says only "Error during open!"; the program names the file.
  fs::create_directories(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  if (::access((dir_ / "ro").c_str(), W_OK) == 0) GTEST_SKIP() << "running as root: permissions not enforced";
  const Cli c = run("segment --scene " + (repo / "scenes" / "simple" / "simple_01.pcd").string() + " --out " +
                    (dir_ / "ro" / "l.pcd").string());
  fs::permissions(dir_ / "ro", fs::perms::owner_all);
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "ro" / "l.pcd").string() + ": cannot be written")) << c.err;
}

// The same item where permissions do not hold (root, as CI runs): an output's folder that is a
// file cannot be created by anyone. Both outputs of `segment` are checked before any work.
TEST_F(BadInputCli, AnOutputBelowAFileNamesTheFileEvenAsRoot) {
  write_text_atomic(dir_ / "plain", "x\n");
  const std::string scene = (repo / "scenes" / "simple" / "simple_01.pcd").string();
  Cli c = run("segment --scene " + scene + " --out " + (dir_ / "plain" / "l.pcd").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "plain" / "l.pcd").string() + ": cannot be written")) << c.err;
  c = run("segment --scene " + scene + " --out " + (dir_ / "l.pcd").string() + " --preview " +
          (dir_ / "plain" / "sub" / "p.png").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "plain" / "sub" / "p.png").string() + ": cannot be written")) << c.err;
  EXPECT_FALSE(fs::exists(dir_ / "l.pcd"));
}

// Item 4: what an error quotes is cut.
TEST_F(BadInputCli, AHugePathInAConfigIsNotEchoedWhole) {
  const std::string path = "/nowhere/" + std::string(2'000'000, 'p');
  write_json_atomic(dir_ / "c.json", json{{"dataset", path}});
  const Cli c = run("bench --config " + (dir_ / "c.json").string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, "dataset folder not found")) << c.err.substr(0, 2000);
  EXPECT_TRUE(has(c.err, "characters cut")) << c.err.substr(0, 2000);
  EXPECT_LT(c.err.size(), 4000u);
}

// Silently wrong, item 3: one dataset check for `dataset check` and `bench`.
TEST_F(BadInputCli, DatasetWithoutModelsFailsBothCheckAndBench) {
  const fs::path root = test::make_mini_dataset("badcli_nomodels");
  fs::remove_all(root / "models");
  const std::string expected = (root / "models" / "models.json").string() + ": model catalogue not found";
  const Cli check = run("dataset check --dataset " + root.string());
  EXPECT_EQ(check.code, 2);
  EXPECT_TRUE(has(check.err, expected)) << check.err;
  write_json_atomic(dir_ / "c.json", json{{"dataset", root.string()}});
  const Cli bench = run("bench --config " + (dir_ / "c.json").string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(bench.code, 2);
  EXPECT_TRUE(has(bench.err, expected)) << bench.err;
  fs::remove_all(root);
}

// Item 5: compare refuses a malformed side and says first which configuration keys differ.
TEST_F(BadInputCli, CompareRefusesANullRate) {
  json j = read_json(repo / "results" / "reference-ci" / "results.json");
  j["recognition_rate"]["point-based"]["faceplate"]["all"] = nullptr;
  fs::create_directories(dir_ / "base");
  write_json_atomic(dir_ / "base" / "results.json", j);
  const Cli c =
      run("compare " + (dir_ / "base").string() + " " + (repo / "results" / "reference-ci").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "base" / "results.json").string() +
                             ": malformed results: recognition_rate.point-based.faceplate.all is null"))
      << c.err;
  EXPECT_FALSE(has(c.out, "NaN")) << c.out;
}

TEST_F(BadInputCli, CompareSaysFirstWhichConfigurationKeysDiffer) {
  // A key that changes results: not comparable (exit 2), the key named after the two runs' lines.
  json j = read_json(repo / "results" / "reference-ci" / "results.json");
  j["run"]["config"]["point_based"]["labeling"]["k"] = 3;
  fs::create_directories(dir_ / "new");
  write_json_atomic(dir_ / "new" / "results.json", j);
  Cli c = run("compare " + (repo / "results" / "reference-ci").string() + " " + (dir_ / "new").string());
  EXPECT_EQ(c.code, 2) << c.err;
  auto after_runs = [](const std::string& out) {
    std::size_t p = 0;
    for (int line = 0; line < 3 && p != std::string::npos; ++line) p = out.find('\n', p) + 1;
    return out.substr(p);
  };
  EXPECT_EQ(
      after_runs(c.out).rfind(
          "  NOT COMPARABLE  configuration key that changes results: point_based.labeling.k: 8 -> 3\n", 0),
      0u)
      << c.out;
  // A key that does not: compared (exit 0), the key listed first.
  j = read_json(repo / "results" / "reference-ci" / "results.json");
  j["run"]["config"]["threads"] = 1;
  write_json_atomic(dir_ / "new" / "results.json", j);
  c = run("compare " + (repo / "results" / "reference-ci").string() + " " + (dir_ / "new").string());
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(after_runs(c.out).rfind("  the configurations differ in 1 key(s) that do not change results:\n"
                                    "    threads: 0 -> 1\n",
                                    0),
            0u)
      << c.out;
}

// Item 6: a run killed while writing its outputs is refused by compare.
TEST_F(BadInputCli, CompareRefusesAnIncompleteRun) {
  fs::create_directories(dir_ / "killed");
  fs::copy_file(repo / "results" / "reference-ci" / "results.json", dir_ / "killed" / "results.json");
  begin_output_set(dir_ / "killed");
  const Cli c =
      run("compare " + (repo / "results" / "reference-ci").string() + " " + (dir_ / "killed").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "killed").string() + ": holds an incomplete run")) << c.err;
}

// Item 7: duplicate keys in a configuration.
TEST_F(BadInputCli, DuplicateKeysInAConfigAreRefused) {
  write_text_atomic(dir_ / "dup.json", "{\"point_based\": {\"labeling\": {\"k\": 3, \"k\": 5}}}");
  const Cli c = run("config --print --config " + (dir_ / "dup.json").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(
      has(c.err, (dir_ / "dup.json").string() + ": invalid JSON: duplicate key \"point_based.labeling.k\""))
      << c.err;
}

// Item 8: catalogue entries stay inside the catalogue's folder unless given absolute.
TEST_F(BadInputCli, CatalogueEntriesStayInsideTheirFolder) {
  json cat = read_json(repo / "models" / "models.json");
  json one = cat;
  one["models"] = json::array({cat["models"][0]});
  one["models"][0]["file"] = "../../../../etc/passwd";
  fs::create_directories(dir_ / "cat");
  write_json_atomic(dir_ / "cat" / "models.json", one);
  Cli c = run("models list --models " + (dir_ / "cat" / "models.json").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(
      has(c.err,
          (dir_ / "cat" / "models.json").string() +
              ": models[0] (\"faceplate\"): \"file\" ../../../../etc/passwd leaves the catalogue's folder"))
      << c.err;
  // Asked for explicitly (an absolute path), a file elsewhere is used.
  one["models"][0]["file"] = (repo / "models" / cat["models"][0]["file"].get<std::string>()).string();
  write_json_atomic(dir_ / "cat" / "models.json", one);
  c = run("models list --models " + (dir_ / "cat" / "models.json").string());
  EXPECT_EQ(c.code, 0) << c.err;
}

// Item 10: PCL's console stays at errors; the program's own message says what is wrong.
TEST_F(BadInputCli, PclWarningsStayQuiet) {
  // No HEIGHT line: PCL's reader warns "no HEIGHT given, setting to 1 (unorganized)"; an
  // unorganized scene is accepted, but two points make no virtual camera.
  write_text_atomic(dir_ / "flat.pcd",
                    "VERSION 0.7\nFIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\n"
                    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n0 0 1 0\n0 0 1 0\n");
  const Cli c =
      run("segment --scene " + (dir_ / "flat.pcd").string() + " --out " + (dir_ / "l.pcd").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "flat.pcd").string() + ": virtual camera: the scene has 2 valid points"))
      << c.err;
  EXPECT_FALSE(has(c.err, "[pcl::")) << c.err;
}

}  // namespace

// Issue 32: bad input gets a clear error naming the file and the problem, through every command.
namespace issue32 {

/// A 40 x 30 organized scene (a plane at depth `z`, in the file's units) at `file`.
void write_plane_scene(const fs::path& file, float z) {
  SceneCloud c;
  c.width = 40;
  c.height = 30;
  c.is_dense = true;
  c.points.resize(40 * 30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      auto& p = c.points[y * 40 + x];
      p.x = (x - 19.5f) / 40.0f * std::abs(z);
      p.y = (y - 14.5f) / 40.0f * std::abs(z);
      p.z = z;
      p.r = p.g = p.b = 128;
      p.a = 255;
    }
  save_scene_cloud(file, c);
}

}  // namespace issue32

// Item 8: the units hint names the option of the command that runs.
TEST_F(BadInputCli, UnitsHintNamesTheRunningCommandsOption) {
  issue32::write_plane_scene(dir_ / "mm.pcd", 800.0f);
  Cli c = run("recognize --scene " + (dir_ / "mm.pcd").string() + " --models " + (repo / "models").string() +
              " --out " + (dir_ / "r.json").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "mm.pcd").string() + ": implausible units")) << c.err;
  EXPECT_TRUE(has(c.err, "give --scene-units mm")) << c.err;
  EXPECT_FALSE(has(c.err, "give --units")) << c.err;
  c = run("segment --scene " + (dir_ / "mm.pcd").string() + " --out " + (dir_ / "l.pcd").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, "give --units mm")) << c.err;
}

// Item 15: a JSON number that overflows, or a syntax error, in the user's words with the file.
TEST_F(BadInputCli, JsonErrorsNameTheFileWithoutTheLibrarysExceptionNames) {
  write_text_atomic(dir_ / "c.json", "{\"threads\": 1e999}");
  Cli c = run("config --print --config " + (dir_ / "c.json").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "c.json").string() + ": invalid JSON: number 1e999 is out of range"))
      << c.err;
  EXPECT_FALSE(has(c.err, "json.exception")) << c.err;
  write_text_atomic(dir_ / "s.json", "{\"threads\": }");
  c = run("config --print --config " + (dir_ / "s.json").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, (dir_ / "s.json").string() + ": invalid JSON: parse error")) << c.err;
  EXPECT_FALSE(has(c.err, "json.exception")) << c.err;
}

// Item 16: a bench configuration's unknown scene, category or model names the config file.
TEST_F(BadInputCli, BenchConfigErrorsNameTheConfigFile) {
  const fs::path root = test::make_mini_dataset("badcli_cfgname");
  const std::pair<const char*, json> cases[] = {{"scenes", json::array({"nowhere_01"})},
                                                {"categories", json::array({"nowhere"})},
                                                {"models", json::array({"nothing"})}};
  for (const auto& [key, value] : cases) {
    write_json_atomic(dir_ / "c.json", json{{"dataset", root.string()}, {key, value}});
    const Cli c = run("bench --config " + (dir_ / "c.json").string() + " --out " + (dir_ / "out").string());
    EXPECT_EQ(c.code, 2) << key;
    EXPECT_TRUE(has(c.err, (dir_ / "c.json").string() + ": " + key + " names")) << c.err;
    EXPECT_FALSE(has(c.err, "configuration: ")) << c.err;
  }
  fs::remove_all(root);
}

// Item 1: every reader of a results folder refuses an interrupted run, with compare's message.
TEST_F(BadInputCli, ExportBopRefusesAnIncompleteRunAsCompareDoes) {
  fs::create_directories(dir_ / "killed");
  fs::copy_file(repo / "results" / "reference-ci" / "results.json", dir_ / "killed" / "results.json");
  begin_output_set(dir_ / "killed");
  const std::string message = (dir_ / "killed").string() + ": holds an incomplete run";
  const Cli e = run("export-bop " + (dir_ / "killed").string() + " --out " + (dir_ / "bop").string());
  EXPECT_EQ(e.code, 2);
  EXPECT_TRUE(has(e.err, message)) << e.err;
  EXPECT_FALSE(fs::exists(dir_ / "bop"));
  const Cli c =
      run("compare " + (repo / "results" / "reference-ci").string() + " " + (dir_ / "killed").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c.err, message)) << c.err;
}

// Item 7: a FIFO (or other non-regular file) as a scene, model or config is refused at once
// instead of blocking forever on open. `timeout` ends the old behaviour's wait.
TEST_F(BadInputCli, NonRegularInputFilesAreRefusedWithoutBlocking) {
  const fs::path fifo = dir_ / "scene.pcd";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string bin = std::string("timeout 30 ") + std::getenv("MODELSEG_BINARY");
  const auto run_timed = [&](const std::string& args) {
    const int rc = std::system(
        (bin + " " + args + " > " + (dir_ / "o").string() + " 2> " + (dir_ / "e").string()).c_str());
    return std::make_pair(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, read_text_file(dir_ / "e"));
  };
  const std::string expected = fifo.string() + ": is not a regular file (a FIFO, socket or device)";
  auto [code, err] = run_timed("segment --scene " + fifo.string() + " --out " + (dir_ / "l.pcd").string());
  EXPECT_EQ(code, 2);
  EXPECT_TRUE(has(err, expected)) << err;
  std::tie(code, err) = run_timed("config --print --config " + fifo.string());
  EXPECT_EQ(code, 2);
  EXPECT_TRUE(has(err, expected)) << err;
  std::tie(code, err) = run_timed("models list --models " + fifo.string());
  EXPECT_EQ(code, 2);
  EXPECT_TRUE(has(err, expected)) << err;
}

// Item 5: an organized scene whose every point is behind the sensor (z < 0) is an error naming
// the file, not a run to zero hypotheses.
TEST_F(BadInputCli, OrganizedSceneBehindTheSensorIsAnError) {
  issue32::write_plane_scene(dir_ / "behind.pcd", -0.8f);
  const Cli c =
      run("segment --scene " + (dir_ / "behind.pcd").string() + " --out " + (dir_ / "l.pcd").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(
      has(c.err, (dir_ / "behind.pcd").string() + ": organized scene with no point in front of the sensor"))
      << c.err;
  EXPECT_FALSE(fs::exists(dir_ / "l.pcd"));
}

// Items 2 and 11: `dataset check` (plain, not --deep) and `bench` (before any work) refuse the
// same inputs with the same words: an id no instance has, a label image in RGB or of the wrong
// size, a truncated scene, a camera size that disagrees with the scene and its labels (blamed on
// the ground truth's camera).
TEST_F(BadInputCli, CheckAndBenchRefuseTheSameBadScenesBeforeAnyWork) {
  const fs::path root = test::make_mini_dataset("badcli_scenes");
  const fs::path gt = root / "groundtruth";
  // simple_a: a pixel with id 7 (the instances are 1 and 2).
  std::vector<std::uint16_t> ids(test::kW * test::kH, 0);
  ids[100] = 7;
  write_png_gray16(gt / "simple_a.labels.png", test::kW, test::kH, ids);
  // simple_b: the label image in RGB.
  write_png_rgb8(gt / "simple_b.labels.png", test::kW, test::kH,
                 std::vector<std::uint8_t>(3 * test::kW * test::kH, 0));
  // dense_a: a truncated scene, and a camera width that the scene and labels contradict.
  const fs::path pcd = root / "scenes" / "dense" / "dense_a.pcd";
  const std::string bytes = read_text_file(pcd);
  write_text_atomic(pcd, bytes.substr(0, bytes.size() * 2 / 3));
  json j = read_json(gt / "dense_a.json");
  j["camera"]["width"] = 41;
  write_json_atomic(gt / "dense_a.json", j);
  const std::vector<std::string> expected = {
      (gt / "simple_a.labels.png").string() + ": 1 pixels carry an id that no instance has",
      (gt / "simple_b.labels.png").string() + ": expected a single-channel (grey) PNG", pcd.string() + ": ",
      (gt / "dense_a.json").string() + ": camera.width x camera.height is 41 x 30, but the scene"};
  const Cli check = run("dataset check --dataset " + root.string());
  EXPECT_EQ(check.code, 2);
  write_json_atomic(dir_ / "c.json", json{{"dataset", root.string()}, {"figures", false}});
  const Cli bench = run("bench --config " + (dir_ / "c.json").string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(bench.code, 2);
  for (const auto& e : expected) {
    EXPECT_TRUE(has(check.err, e)) << e << "\n" << check.err;
    EXPECT_TRUE(has(bench.err, e)) << e << "\n" << bench.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "out" / "results.json"));
  fs::remove_all(root);
}

/// The mini dataset with simple_b's labelled pixel (8, 10) NaN and (30, 10) at x = +inf: what
/// `dataset check --deep` refuses ("labelled pixels have no finite point").
fs::path mini_dataset_with_nonfinite_labelled_points(const std::string& tag) {
  const fs::path root = test::make_mini_dataset(tag);
  const fs::path pcd = root / "scenes" / "simple" / "simple_b.pcd";
  SceneCloud cloud;
  EXPECT_EQ(pcl::io::loadPCDFile(pcd.string(), cloud), 0);
  cloud.points[10 * test::kW + 8].x = cloud.points[10 * test::kW + 8].y = cloud.points[10 * test::kW + 8].z =
      std::numeric_limits<float>::quiet_NaN();
  cloud.points[10 * test::kW + 30].x = std::numeric_limits<float>::infinity();
  save_scene_cloud(pcd, cloud);
  return root;
}

// `bench` reads its scenes as `dataset check --deep` does before any work (the same code):
// a labelled pixel without a finite point once went unnoticed until the scene's turn came.
TEST(BenchPlan, ALabelledPixelWithoutAFinitePointIsRefusedBeforeAnyWork) {
  const fs::path root = mini_dataset_with_nonfinite_labelled_points("plan_nonfinite");
  const std::string expected =
      (root / "groundtruth" / "simple_b.labels.png").string() + ": 2 labelled pixels have no finite point";
  BenchConfig c = test::mini_config(root);
  try {
    plan_bench(c, root / "out", false);
    ADD_FAILURE() << "planned";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(root / "out"));
  // A run of the other scenes alone does not read simple_b.
  c.scenes = {"simple_a", "dense_a"};
  EXPECT_EQ(plan_bench(c, root / "out", false).scenes.size(), 2u);
  fs::remove_all(root);
}

TEST_F(BadInputCli, BenchRefusesWhatDatasetCheckDeepRefusesBeforeAnyWork) {
  const fs::path root = mini_dataset_with_nonfinite_labelled_points("badcli_nonfinite");
  const std::string expected =
      (root / "groundtruth" / "simple_b.labels.png").string() + ": 2 labelled pixels have no finite point";
  EXPECT_EQ(run("dataset check --dataset " + root.string()).code, 0);  // the headers are fine
  const Cli bench = expect_check_and_bench_refuse(root, "--deep ", expected);
  EXPECT_FALSE(has(bench.err, "bench: [")) << "a scene was run:\n" << bench.err;
  fs::remove_all(root);
}

// Item 12: a symlink loop in a dataset folder is a problem naming the path, in check and bench
// alike (bench's dataset checksum reads what the check reads).
TEST_F(BadInputCli, ASymlinkLoopInADatasetIsNamedByCheckAndBench) {
  const fs::path root = test::make_mini_dataset("badcli_loop");
  fs::create_symlink("loop", root / "models" / "loop");
  const std::string expected =
      (root / "models" / "loop").string() + ": cannot be read: Too many levels of symbolic links";
  const Cli bench = expect_check_and_bench_refuse(root, "", expected);
  EXPECT_FALSE(has(bench.err, "filesystem error")) << bench.err;
  fs::remove_all(root);
}

// Issue 32 (minor): every command creates a missing parent folder of its --out, and says so.
TEST_F(BadInputCli, OutputsCreateMissingParentFoldersAndTheHelpSaysSo) {
  for (const char* cmd : {"recognize", "segment", "bench", "sweep"}) {
    const Cli h = run(std::string(cmd) + " --help");
    EXPECT_EQ(h.code, 0) << cmd;
    EXPECT_TRUE(has(h.out, "missing parent folders")) << cmd << ":\n" << h.out;
  }
  const fs::path out = dir_ / "a" / "b" / "l.pcd";
  const Cli c = run("segment --scene " + (repo / "scenes" / "simple" / "simple_01.pcd").string() + " --out " +
                    out.string());
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_TRUE(fs::exists(out));
}
