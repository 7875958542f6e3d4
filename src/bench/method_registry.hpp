#pragma once
// The method registry: every method the harness can run is registered here once (name, whether
// it reads the model-free segmentation, what it trains once per model library, which
// configuration parts decide its result, and how it runs on a prepared scene). `bench`, `sweep`,
// shards (all through bench/stage_cache.hpp) and `recognize` run methods only through it, so a
// method added here is available to every command; no other file names a method.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "methods/method.hpp"

namespace modelseg {

struct BenchConfig;  // bench/bench_config.hpp
class ModelLibrary;  // recognition/model_library.hpp

/// Keeps an intermediate result of a method (the scene features, a recognition before its
/// labelling) across the runs that share it: the value kept for this scene under the stage name
/// and the configuration parts it reads (JSON pointers such as "/point_based/scene", minus the
/// sub-keys in `drop`), or make()'s result, kept. bench/stage_cache.hpp implements it; empty:
/// every value is computed.
using KeepFn = std::function<std::shared_ptr<const void>(
    const std::string& stage, const std::vector<std::string>& parts, const std::vector<std::string>& drop,
    const std::function<std::shared_ptr<const void>()>& make)>;

/// One method run on one scene.
struct MethodCall {
  const SceneInput& input;  ///< SceneInput::segments filled when the method needs them
  const ModelLibrary& library;
  const BenchConfig& config;
  const void* trained = nullptr;  ///< what the entry's `train` made for this library (or null)
  KeepFn keep;                    ///< may be empty
};

/// `call.keep` typed: the kept T, or make()'s (a std::shared_ptr<const T> or convertible).
template <class T, class Make>
std::shared_ptr<const T> keep(const MethodCall& call, const std::string& stage,
                              const std::vector<std::string>& parts, const std::vector<std::string>& drop,
                              Make make) {
  if (!call.keep) return make();
  return std::static_pointer_cast<const T>(
      call.keep(stage, parts, drop, [&]() -> std::shared_ptr<const void> { return make(); }));
}

struct MethodEntry {
  std::string name;             ///< as `methods` and `--method` name it
  std::string description;      ///< one line, for help texts
  bool needs_segments = false;  ///< reads the model-free segmentation (SceneInput::segments)
  bool by_default = true;       ///< in the default `methods` list
  /// The configuration parts (JSON pointers, "/models" = the selected models) that decide the
  /// method's result on a scene: settings equal in these share one result (bench/stage_cache.hpp).
  std::vector<std::string> reads;
  /// What the method trains once per model library (null: nothing), its timing's stage name,
  /// and the configuration parts that decide it (minus `train_drop`).
  std::function<std::shared_ptr<const void>(const ModelLibrary&, const BenchConfig&)> train;
  std::string train_stage;
  std::vector<std::string> train_reads, train_drop;
  std::function<MethodResult(const MethodCall&)> run;
};

/// Every registered method, in the order reports show them.
const std::vector<MethodEntry>& method_registry();

/// The entry named `name`; std::invalid_argument listing the known names if there is none.
const MethodEntry& method_entry(const std::string& name);

/// The registered names, in registry order.
std::vector<std::string> method_names();

/// The registered names as a list for messages: "point-based, segment-based, ...".
std::string method_list();

/// The methods `bench` runs when the configuration does not list them (MethodEntry::by_default).
std::vector<std::string> default_methods();

}  // namespace modelseg
