#include "evaluation/segmentation_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace modelseg {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_reference(std::uint32_t g, bool count_background) { return count_background || g != 0; }
bool is_segment(std::uint32_t p, bool count_background) { return count_background || p != 0; }

double iou(std::size_t inter, std::size_t a, std::size_t b) {
  const std::size_t uni = a + b - inter;
  return uni ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;
}

double choose2(double k) { return 0.5 * k * (k - 1.0); }

/// -x ln x for a probability x (0 for x = 0).
double plogp(double count, double n) {
  if (count <= 0) return 0.0;
  const double x = count / n;
  return -x * std::log(x);
}

/// The partition-metric view of the table: the counted points and, for each kept cell, its
/// count; predicted segments restricted to the counted points; singletons = counted points
/// whose predicted label is "no segment".
struct Restricted {
  double n = 0;
  std::vector<double> rows;   // a_g of the reference segments
  std::vector<double> cols;   // b'_p of the predicted segments, restricted
  std::vector<double> cells;  // n_gp, reference g, segment p
  double singletons = 0;
};

Restricted restrict(const ContingencyTable& t, bool count_background) {
  Restricted r;
  std::map<std::uint32_t, double> cols;
  for (const auto& c : t.cells) {
    if (!is_reference(c.truth, count_background)) continue;
    r.n += static_cast<double>(c.count);
    if (is_segment(c.predicted, count_background)) {
      r.cells.push_back(static_cast<double>(c.count));
      cols[c.predicted] += static_cast<double>(c.count);
    } else {
      r.singletons += static_cast<double>(c.count);
    }
  }
  for (const auto& [g, a] : t.truth_sizes)
    if (is_reference(g, count_background)) r.rows.push_back(static_cast<double>(a));
  for (const auto& [p, b] : cols) r.cols.push_back(b);
  return r;
}

/// The cells of ground-truth segment g (the cells are sorted by truth label).
std::pair<std::vector<ContingencyTable::Cell>::const_iterator,
          std::vector<ContingencyTable::Cell>::const_iterator>
cells_of(const ContingencyTable& t, std::uint32_t g) {
  auto lo = std::lower_bound(t.cells.begin(), t.cells.end(), g,
                             [](const ContingencyTable::Cell& c, std::uint32_t v) { return c.truth < v; });
  auto hi = std::upper_bound(lo, t.cells.end(), g,
                             [](std::uint32_t v, const ContingencyTable::Cell& c) { return v < c.truth; });
  return {lo, hi};
}

}  // namespace

SegmentAssignment max_iou_assignment(const ContingencyTable& table) {
  struct Candidate {
    double iou;
    std::uint32_t g, p;
  };
  std::vector<Candidate> cand;
  for (const auto& c : table.cells) {
    if (c.truth == 0 || c.predicted == 0) continue;
    cand.push_back({iou(c.count, table.truth_sizes.at(c.truth), table.predicted_sizes.at(c.predicted)),
                    c.truth, c.predicted});
  }
  std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(b.iou, a.g, a.p) < std::tie(a.iou, b.g, b.p);  // IoU desc, then g, p asc
  });
  SegmentAssignment out;
  std::map<std::uint32_t, bool> used_g;
  for (const auto& c : cand) {
    if (out.count(c.p) || used_g[c.g]) continue;
    out[c.p] = c.g;
    used_g[c.g] = true;
  }
  return out;
}

std::vector<InstanceIoU> instance_iou(const ContingencyTable& table, const SegmentAssignment& assignment) {
  std::vector<InstanceIoU> out;
  for (const auto& [g, a] : table.truth_sizes) {
    if (g == 0) continue;
    InstanceIoU r;
    r.instance_id = g;
    r.truth_points = a;
    for (const auto& [p, target] : assignment)
      if (target == g) r.labels.push_back(p);
    for (std::uint32_t p : r.labels) {
      auto b = table.predicted_sizes.find(p);
      if (b != table.predicted_sizes.end()) r.predicted_points += b->second;
      const auto [lo, hi] = cells_of(table, g);
      for (auto c = lo; c != hi; ++c)
        if (c->predicted == p) r.intersection += c->count;
    }
    r.iou = iou(r.intersection, r.truth_points, r.predicted_points);
    out.push_back(std::move(r));
  }
  return out;
}

OsdRates osd_rates(const ContingencyTable& table, bool count_background) {
  double tp = 0, fp = 0, total = 0;
  for (const auto& [g, a] : table.truth_sizes) {
    if (!is_reference(g, count_background)) continue;
    total += static_cast<double>(a);
    // Cells are sorted by (g, p): the first maximum has the smallest label.
    const ContingencyTable::Cell* best = nullptr;
    const auto [lo, hi] = cells_of(table, g);
    for (auto c = lo; c != hi; ++c)
      if (is_segment(c->predicted, count_background) && (!best || c->count > best->count)) best = &*c;
    if (!best) continue;
    tp += static_cast<double>(best->count);
    fp += static_cast<double>(table.predicted_sizes.at(best->predicted) - best->count);
  }
  if (total == 0) return {kNaN, kNaN};
  return {1.0 - tp / total, fp / total};
}

double segmentation_covering(const ContingencyTable& table, bool count_background) {
  double sum = 0, total = 0;
  for (const auto& [g, a] : table.truth_sizes) {
    if (!is_reference(g, count_background)) continue;
    total += static_cast<double>(a);
    double best = 0;
    const auto [lo, hi] = cells_of(table, g);
    for (auto c = lo; c != hi; ++c)
      if (is_segment(c->predicted, count_background))
        best = std::max(best, iou(c->count, a, table.predicted_sizes.at(c->predicted)));
    sum += static_cast<double>(a) * best;
  }
  return total > 0 ? sum / total : kNaN;
}

double variation_of_information(const ContingencyTable& table, bool count_background) {
  const Restricted r = restrict(table, count_background);
  if (r.n == 0) return kNaN;
  double hg = 0, hp = 0, hgp = 0;
  for (double a : r.rows) hg += plogp(a, r.n);
  for (double b : r.cols) hp += plogp(b, r.n);
  for (double c : r.cells) hgp += plogp(c, r.n);
  // Each singleton is its own predicted cluster and its own joint cell.
  const double single = r.singletons * plogp(1.0, r.n);
  hp += single;
  hgp += single;
  return std::max(0.0, 2.0 * hgp - hg - hp);
}

double adjusted_rand_index(const ContingencyTable& table, bool count_background) {
  const Restricted r = restrict(table, count_background);
  if (r.n == 0) return kNaN;
  double sum_cells = 0, sum_a = 0, sum_b = 0;  // singletons add C(1) = 0 everywhere
  for (double c : r.cells) sum_cells += choose2(c);
  for (double a : r.rows) sum_a += choose2(a);
  for (double b : r.cols) sum_b += choose2(b);
  const double pairs = choose2(r.n);
  const double expected = pairs > 0 ? sum_a * sum_b / pairs : 0.0;
  const double max_index = 0.5 * (sum_a + sum_b);
  if (max_index - expected == 0.0) return (sum_cells == sum_a && sum_cells == sum_b) ? 1.0 : 0.0;
  return (sum_cells - expected) / (max_index - expected);
}

SegmentationScores segmentation_scores(const std::vector<std::uint32_t>& predicted, const LabelImage& truth,
                                       const std::vector<std::uint8_t>& valid, int width, int height,
                                       const SegmentationScoreConfig& config,
                                       const SegmentAssignment* assignment) {
  const std::size_t n =
      static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0));
  if (predicted.size() != n || truth.size() != n || (!valid.empty() && valid.size() != n))
    throw std::invalid_argument(
        "segmentation scores: " + std::to_string(predicted.size()) + " predicted labels, " +
        std::to_string(truth.size()) + " ground-truth labels, " + std::to_string(valid.size()) +
        " validity flags for a " + std::to_string(width) + " x " + std::to_string(height) + " scene");
  const ContingencyTable table = contingency_table(predicted, truth, valid);
  const bool bg = config.count_background;
  SegmentationScores s;
  s.valid_points = table.total;
  for (const auto& [g, a] : table.truth_sizes)
    if (is_reference(g, bg)) s.reference_points += a;
  s.instances = instance_iou(table, assignment ? *assignment : max_iou_assignment(table));
  double sum = 0;
  for (const auto& i : s.instances) sum += i.iou;
  s.mean_iou = s.instances.empty() ? kNaN : sum / static_cast<double>(s.instances.size());
  const OsdRates osd = osd_rates(table, bg);
  s.f_os = osd.f_os;
  s.f_us = osd.f_us;
  s.covering = segmentation_covering(table, bg);
  s.variation_of_information = variation_of_information(table, bg);
  s.adjusted_rand_index = adjusted_rand_index(table, bg);
  s.boundary = boundary_score(predicted, truth, valid, width, height, config.boundary);
  return s;
}

std::vector<MetricValue> metric_values(const SegmentationScores& s) {
  return {{"mean_iou", s.mean_iou, ""},
          {"f_os", s.f_os, ""},
          {"f_us", s.f_us, ""},
          {"covering", s.covering, ""},
          {"variation_of_information", s.variation_of_information, "nat"},
          {"adjusted_rand_index", s.adjusted_rand_index, ""},
          {"boundary_precision", s.boundary.precision, ""},
          {"boundary_recall", s.boundary.recall, ""},
          {"boundary_f", s.boundary.f, ""}};
}

bool higher_is_better(const std::string& metric) {
  if (metric == "f_os" || metric == "f_us" || metric == "variation_of_information") return false;
  if (metric == "mean_iou" || metric == "covering" || metric == "adjusted_rand_index" ||
      metric == "boundary_precision" || metric == "boundary_recall" || metric == "boundary_f")
    return true;
  throw std::invalid_argument("unknown segmentation metric \"" + metric + "\"");
}

std::map<std::string, std::map<std::string, double>> mean_by_category(
    const std::vector<std::pair<std::string, SegmentationScores>>& category_scores) {
  std::map<std::string, std::map<std::string, std::pair<double, int>>> acc;
  for (const auto& [category, scores] : category_scores)
    for (const auto& m : metric_values(scores))
      for (const std::string& key : {category, std::string("all")}) {
        auto& [sum, count] = acc[key][m.name];
        if (!std::isnan(m.value)) {
          sum += m.value;
          ++count;
        }
      }
  std::map<std::string, std::map<std::string, double>> out;
  for (const auto& [category, metrics] : acc)
    for (const auto& [name, sc] : metrics) out[category][name] = sc.second ? sc.first / sc.second : kNaN;
  return out;
}

}  // namespace modelseg
