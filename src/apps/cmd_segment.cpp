// `modelseg segment`: the model-free colour segmentation of one scene (paper section 3.2).
#include <cmath>
#include <iostream>
#include <map>
#include <memory>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "apps/command.hpp"
#include "bench/bench_config.hpp"
#include "core/output_set.hpp"
#include "core/timer.hpp"
#include "dataset/png_io.hpp"
#include "dataset/scene_cloud.hpp"
#include "segmentation/colour_segmentation.hpp"
#include "segmentation/label_cloud.hpp"

namespace {

struct SegmentArgs {
  std::string scene, out, config, preview;
};

// A distinct, stable colour per segment id (0 black).
std::array<std::uint8_t, 3> segment_colour(std::uint32_t id) {
  if (id == 0) return {0, 0, 0};
  const std::uint32_t h = id * 2654435761u;
  return {std::uint8_t(64 + (h >> 8) % 192), std::uint8_t(64 + (h >> 16) % 192),
          std::uint8_t(64 + (h >> 24) % 192)};
}

const bool registered = modelseg::register_command(
    {"segment",
     "Model-free colour segmentation of a scene: a segment id per point (0 = invalid or too small)",
     [](CLI::App& sub) {
       auto args = std::make_shared<SegmentArgs>();
       sub.add_option("--scene", args->scene, "Organized scene PCD (XYZRGBA, metres)")
           ->required();
       sub.add_option("--out", args->out,
                      "Output PCD: the scene's points with fields x y z label, written atomically")
           ->required();
       sub.add_option("--config", args->config,
                      "JSON configuration; its \"segmentation\" section applies (see modelseg "
                      "config --reference)");
       sub.add_option("--preview", args->preview, "Also write a PNG of the segments");
       sub.callback([args] {
         using namespace modelseg;
         check_output_file(args->out);  // before the work
         if (!args->preview.empty()) check_output_file(args->preview);
         const BenchConfig config = load_bench_config(args->config);
         const SceneCloudPtr cloud = load_scene_cloud(args->scene);
         StageTimer timer;
         const auto labels = segment_scene(*cloud, config.segmentation);
         const StageTiming t = timer.lap("segmentation");
         save_label_cloud(args->out, *cloud, labels);
         std::map<std::uint32_t, std::size_t> sizes;
         std::size_t invalid = 0, unlabelled = 0;
         for (std::size_t i = 0; i < labels.size(); ++i) {
           const auto& p = (*cloud)[i];
           if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
             ++invalid;
           else if (labels[i])
             ++sizes[labels[i]];
           else
             ++unlabelled;
         }
         if (!args->preview.empty()) {
           std::vector<std::uint8_t> rgb(3 * labels.size());
           for (std::size_t i = 0; i < labels.size(); ++i) {
             const auto c = segment_colour(labels[i]);
             for (int k = 0; k < 3; ++k) rgb[3 * i + k] = c[k];
           }
           write_png_rgb8(args->preview, int(cloud->width), int(cloud->height), rgb);
         }
         std::cout << args->out << ": " << sizes.size() << " segments, " << invalid
                   << " invalid points, " << unlabelled << " valid points without a segment, "
                   << t.wall_s << " s\n";
       });
     }});
}  // namespace
