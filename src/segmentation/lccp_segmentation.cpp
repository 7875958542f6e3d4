#include "segmentation/lccp_segmentation.hpp"

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include "segmentation/region_merging.hpp"

namespace modelseg {

std::string lccp_config_problem(const LccpConfig& c) {
  // PCL's seeding searches 0.5 seed_resolution around each seed and keeps seeds with more than
  // 0.05 pi (0.5 s / v)^2 voxels; below two voxels per seed the supervoxels degenerate.
  if (c.seed_resolution < 2.0 * c.voxel_resolution)
    return "segmentation.lccp.seed_resolution (" + std::to_string(c.seed_resolution) +
           " m) must be at least twice segmentation.lccp.voxel_resolution (" +
           std::to_string(c.voxel_resolution) + " m)";
  return "";
}

std::vector<std::uint32_t> segment_lccp(const SceneCloud& cloud, const LccpConfig& config,
                                        const DepthContinuity& depth) {
  const int w = int(cloud.width), h = int(cloud.height);
  if (cloud.empty() || h < 2 || std::size_t(w) * std::size_t(h) != cloud.size())
    throw std::invalid_argument("segment_lccp: the scene must be an organized cloud (height > 1)");
  if (const std::string problem = lccp_config_problem(config); !problem.empty())
    throw std::invalid_argument(problem);
  const std::size_t n = cloud.size();

  // The valid points, unorganized (see the header: no single camera transform).
  pcl::PointCloud<pcl::PointXYZRGBA>::Ptr valid(new pcl::PointCloud<pcl::PointXYZRGBA>);
  std::vector<std::size_t> pixel_of;  // valid point -> pixel
  valid->reserve(n);
  pixel_of.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    valid->push_back(p);
    pixel_of.push_back(i);
  }
  std::vector<std::uint32_t> lccp_label(n, 0);  // per pixel, LCCP's segment label (0 = none)
  if (!valid->empty()) {
    valid->width = std::uint32_t(valid->size());
    valid->height = 1;
    valid->is_dense = true;
    // PCL's console stays quiet (restored on every way out).
    struct Quiet {
      pcl::console::VERBOSITY_LEVEL before = pcl::console::getVerbosityLevel();
      Quiet() { pcl::console::setVerbosityLevel(pcl::console::L_ERROR); }
      ~Quiet() { pcl::console::setVerbosityLevel(before); }
    } quiet;

    pcl::SupervoxelClustering<pcl::PointXYZRGBA> supervoxels(float(config.voxel_resolution),
                                                             float(config.seed_resolution));
    supervoxels.setUseSingleCameraTransform(false);
    supervoxels.setInputCloud(valid);
    supervoxels.setColorImportance(float(config.colour_importance));
    supervoxels.setSpatialImportance(float(config.spatial_importance));
    supervoxels.setNormalImportance(float(config.normal_importance));
    std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr> clusters;
    supervoxels.extract(clusters);
    if (config.refine_iterations > 0) supervoxels.refineSupervoxels(config.refine_iterations, clusters);
    std::multimap<std::uint32_t, std::uint32_t> adjacency;
    supervoxels.getSupervoxelAdjacency(adjacency);

    pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = supervoxels.getLabeledCloud();
    if (!clusters.empty()) {
      pcl::LCCPSegmentation<pcl::PointXYZRGBA> lccp;
      lccp.setConcavityToleranceThreshold(float(config.concavity_tolerance * 180.0 / M_PI));
      lccp.setSanityCheck(config.sanity_check);
      lccp.setSmoothnessCheck(config.smoothness_check, float(config.voxel_resolution),
                              float(config.seed_resolution), float(config.smoothness_threshold));
      lccp.setKFactor(config.extended_convexity ? 1u : 0u);
      lccp.setMinSegmentSize(0);  // order-dependent in PCL: done below on the grid
      lccp.setInputSupervoxels(clusters, adjacency);
      lccp.segment();
      lccp.relabelCloud(*labelled);  // supervoxel label 0 stays 0
    }
    if (labelled->size() != valid->size())
      throw std::logic_error("segment_lccp: PCL returned " + std::to_string(labelled->size()) +
                             " labels for " + std::to_string(valid->size()) + " points");
    for (std::size_t k = 0; k < valid->size(); ++k) lccp_label[pixel_of[k]] = (*labelled)[k].label;
  }

  // Small segments on the pixel grid: LCCP's labels to region ids 0..m-1, then the colour
  // segmenter's deterministic absorb step (merge into the depth-continuous neighbour of closest
  // mean RGB, or drop), then ids 1..N by first pixel.
  std::map<std::uint32_t, int> region_of;
  std::vector<int> pixel_region(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (lccp_label[i])
      pixel_region[i] = region_of.emplace(lccp_label[i], int(region_of.size())).first->second;
  std::vector<std::array<float, 3>> colour(n, {0.0f, 0.0f, 0.0f});
  for (std::size_t i = 0; i < n; ++i)
    if (pixel_region[i] >= 0) colour[i] = {float(cloud[i].r), float(cloud[i].g), float(cloud[i].b)};
  const auto continuous = [&](int a, int b) { return depth.continuous(cloud[a].z, cloud[b].z); };
  RegionSet regions = build_regions(w, h, std::move(pixel_region), int(region_of.size()), colour, continuous);
  absorb_small_regions(regions, config.min_segment_size, config.small_segments == "drop");
  return region_labels(regions);
}

}  // namespace modelseg
