#pragma once
// Rendering a scene specification through the simulated Kinect v1 (see kinect.hpp): the
// organized XYZRGBA cloud a method reads, the per-pixel instance labels, and per-instance
// visibility counts for the ground truth.

#include <cstdint>
#include <vector>

#include "core/cloud.hpp"
#include "core/mesh.hpp"
#include "dataset/groundtruth.hpp"
#include "synthesis/kinect.hpp"
#include "synthesis/mesh_query.hpp"
#include "synthesis/scene_spec.hpp"

namespace modelseg {

/// One part to render: its mesh (model frame, metres), pose and colour.
struct RenderPart {
  const Mesh* mesh = nullptr;
  Pose model_to_world = Pose::Identity();
  Rgb color{{128, 128, 128}};
  int id = 0;  ///< instance id, > 0
  /// Optional: the mesh's distance queries. With them, a point that the depth noise carried
  /// more than `max_label_distance` off the part's surface (a flying pixel at a grazing
  /// silhouette) is kept in the cloud but not labelled with the part.
  const MeshQuery* query = nullptr;
};

/// Labelled points lie within this distance (m) of their part's surface (see RenderPart::query).
constexpr double max_label_distance = 0.01;

struct RenderedInstance {
  int id = 0;
  int visible_pixels = 0;         ///< pixels whose camera ray first hits this part (ideal, no sensor effects)
  int unoccluded_pixels = 0;      ///< pixels whose camera ray hits this part when it is alone
  int labelled_points = 0;        ///< finite points labelled with its id (after the sensor model)
  double visible_fraction = 0.0;  ///< visible_pixels / unoccluded_pixels (0 if it covers none)
};

struct RenderedScene {
  CameraIntrinsics camera;
  Pose camera_to_world = Pose::Identity();
  SceneCloudPtr cloud;                   ///< organized, NaN for invalid pixels
  LabelImage labels;                     ///< instance id of each finite point, 0 table/background/invalid
                                         ///< (and 0 for points flown off their part, see RenderPart::query)
  std::vector<float> ideal_depth;        ///< z (m) of the first surface along each pixel's ray, NaN if none
  std::vector<std::uint16_t> ideal_ids;  ///< instance id of that surface, 0 for table and room
  std::vector<std::uint8_t> shadowed;    ///< 1 where the projector cannot see the surface
  std::vector<std::uint8_t> rgb;         ///< the colour image, 3 bytes per pixel
  std::vector<RenderedInstance> instances;  ///< in the order of the parts
};

/// Renders the parts (at their poses) on the spec's table and room, seen by the spec's camera.
/// Pure function of its inputs: the same inputs give the same bytes, whatever the thread count.
RenderedScene render_scene(const SceneSpec& spec, const std::vector<RenderPart>& parts,
                           const KinectConfig& config = {});

}  // namespace modelseg
