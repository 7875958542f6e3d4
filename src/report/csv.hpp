#pragma once
// Tidy CSV tables (RFC 4180 quoting, one row per observation) and number formatting shared by
// every CSV and markdown writer: shortest round-trip decimal, empty for NaN, so the same
// results give byte-identical files.

#include <string>
#include <vector>

namespace modelseg {

/// Shortest decimal that reads back as the same double; "" for NaN or infinity.
std::string format_number(double v);
/// Fixed `digits` decimals (for human-facing tables); "" for NaN or infinity.
std::string format_fixed(double v, int digits);

class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> header);
  /// Appends a row; std::invalid_argument if its size is not the header's.
  void add(std::vector<std::string> row);
  std::size_t rows() const { return rows_.size(); }
  /// The whole table, header first, "\n" line ends.
  std::string str() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

/// Quotes a field if it contains a comma, quote or line break (doubling inner quotes).
std::string csv_field(const std::string& s);

/// One markdown table row: "| a | b |\n" (an empty cell is written as a space).
std::string md_row(const std::vector<std::string>& cells);
/// A markdown header row and its rule: the first column left-aligned, the others right-aligned.
std::string md_header(const std::vector<std::string>& cells);

}  // namespace modelseg
