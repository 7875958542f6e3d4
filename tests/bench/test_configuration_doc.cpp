// docs/configuration.md is the program's own output: `build/modelseg config --reference` prints
// it, and these tests fail when the committed page is stale.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bench/bench_config.hpp"
#include "bench/config_reference.hpp"
#include "core/config.hpp"
#include "core/source_dir.hpp"

using namespace modelseg;
namespace fs = std::filesystem;

namespace {
std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The first line where `a` and `b` differ, with its number, or "" when they are equal.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(sa, la));
    const bool more_b = static_cast<bool>(std::getline(sb, lb));
    if (!more_a && !more_b) return a == b ? "" : "the files differ in their last newline";
    if (!more_a || !more_b || la != lb)
      return "line " + std::to_string(line) + ":\n  committed: " + (more_a ? la : "(end of file)") +
             "\n  program:   " + (more_b ? lb : "(end of file)");
  }
}
}  // namespace

TEST(ConfigurationDoc, CommittedPageIsWhatTheProgramPrints) {
  const fs::path page = fs::path(source_dir()) / "docs" / "configuration.md";
  ASSERT_TRUE(fs::exists(page)) << page;
  const std::string committed = read_file(page);
  const std::string printed = config_reference_page(load_bench_config(""));
  EXPECT_EQ(first_difference(committed, printed), "")
      << "docs/configuration.md is stale; regenerate it with "
         "build/modelseg config --reference > docs/configuration.md";
}

TEST(ConfigurationDoc, PageSaysHowToRegenerateItAndListsTheDefaults) {
  const std::string page = config_reference_page(load_bench_config(""));
  EXPECT_EQ(page.rfind("# Configuration reference\n", 0), 0u);
  EXPECT_NE(page.find("build/modelseg config --reference > docs/configuration.md"), std::string::npos);
  EXPECT_NE(page.find("| `library.descriptor.support_radius` | `0.03` | m | [0.002, 0.5] |"),
            std::string::npos);
  EXPECT_NE(page.find("| `point_based.labeling.k` | `8` |"), std::string::npos);
  // Every key is one row: the table has as many rows as describe_config has fields.
  BenchConfig config;
  const std::string table = config_reference_table(config);
  const auto rows = static_cast<size_t>(std::count(table.begin(), table.end(), '\n'));
  EXPECT_EQ(rows, describe_config(config).size() + 2);
}

TEST(ConfigurationDoc, DefaultColumnFollowsTheGivenConfiguration) {
  BenchConfig config;
  config.point_based.labeling.k = 3;
  EXPECT_NE(config_reference_table(config).find("| `point_based.labeling.k` | `3` |"), std::string::npos);
  EXPECT_EQ(first_difference("a\nb\n", "a\nc\n"), "line 2:\n  committed: b\n  program:   c");
  EXPECT_EQ(first_difference("a\n", "a\n"), "");
}
