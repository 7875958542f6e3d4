// `modelseg segment`: the model-free segmentation of one scene (paper section 3.2), by the
// configured segmenter (segmentation.method: colour, lccp or file).
#include <cmath>
#include <iostream>
#include <map>
#include <memory>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "apps/command.hpp"
#include "apps/scene_file_options.hpp"
#include "bench/bench_config.hpp"
#include "core/output_set.hpp"
#include "core/timer.hpp"
#include "dataset/png_io.hpp"
#include "dataset/scene_io.hpp"
#include "methods/scene_grid.hpp"
#include "segmentation/label_cloud.hpp"
#include "segmentation/segmenter.hpp"

namespace {

struct SegmentArgs {
  std::string scene, out, config, preview;
  modelseg::SceneFileArgs scene_file;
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
     "Model-free segmentation of a scene (segmentation.method: colour, lccp, file): a segment id per point "
     "(0 = invalid or too small)",
     [](CLI::App& sub) {
       auto args = std::make_shared<SegmentArgs>();
       sub.add_option("--scene", args->scene,
                      "Scene file: PCD or PLY (ASCII or binary), organized or not, with or without "
                      "colour (without: depth-only segmentation)")
           ->required();
       modelseg::add_scene_file_options(sub, args->scene_file, "--units");
       sub.add_option("--out", args->out,
                      "Output PCD: the scene's points with fields x y z label, written atomically; missing "
                      "parent folders are created")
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
         const SceneGrid scene = make_scene_grid(
             read_scene(args->scene, scene_read_options(args->scene_file)), config.virtual_camera);
         std::vector<std::string> warnings = scene.warnings;
         StageTimer timer;
         const auto grid_labels = run_segmenter(*scene.grid, args->scene, config.segmentation, &warnings);
         const auto labels = scene.to_points(grid_labels);
         const StageTiming t = timer.lap("segmentation");
         const SceneCloudPtr cloud = scene.file.cloud;
         save_label_cloud(args->out, *cloud, labels);
         for (const auto& w : warnings) std::cerr << "modelseg: warning: " << w << "\n";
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
           // The grid the segmentation ran on (an unorganized scene's virtual image).
           std::vector<std::uint8_t> rgb(3 * grid_labels.size());
           for (std::size_t i = 0; i < grid_labels.size(); ++i) {
             const auto c = segment_colour(grid_labels[i]);
             for (int k = 0; k < 3; ++k) rgb[3 * i + k] = c[k];
           }
           write_png_rgb8(args->preview, int(scene.grid->width), int(scene.grid->height), rgb);
         }
         std::cout << args->out << ": " << sizes.size() << " segments, " << invalid << " invalid points, "
                   << unlabelled << " valid points without a segment, " << t.wall_s << " s\n";
       });
     }});
}  // namespace
