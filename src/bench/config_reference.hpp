#pragma once
// The configuration reference page, docs/configuration.md: a title, one paragraph, and a table
// of every key of the top-level configuration with its default, unit, range and description
// (core/config.hpp's describe_config). `modelseg config --reference` prints it, and a test
// compares it with the committed page.

#include <string>

#include "bench/bench_config.hpp"

namespace modelseg {

/// The markdown table of every key; the default column holds `config`'s values.
std::string config_reference_table(const BenchConfig& config);

/// The whole page: title, how to regenerate it and how overrides work, then the table.
std::string config_reference_page(const BenchConfig& config);

}  // namespace modelseg
