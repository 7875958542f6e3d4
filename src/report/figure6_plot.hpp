#pragma once
// figure6.png, the paper's Figure 6 (recognition rate per model and category), drawn from
// figure6.csv by scripts/plot_figure6.py with python3-matplotlib.

#include <filesystem>
#include <string>

namespace modelseg {

/// Draws `png` from `csv` (written atomically). "" on success, else why it was not drawn (the
/// script or python3 missing, matplotlib failing: its output).
std::string plot_figure6(const std::filesystem::path& csv, const std::filesystem::path& png);

}  // namespace modelseg
