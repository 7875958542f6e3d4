#pragma once
// The seven Cranfield parts of the paper, built from the dimensions in
// shared/design/cranfield-parts.md (millimetres), with their symmetries and scene colours.
//
// Model frames (chosen so that the symmetries are simple rotations about the origin):
//   - plates (faceplate, separator, pendulum): z is the thickness axis, z = 0 at mid-thickness;
//     x and y in the plate's plane with the origin at the centre of the design bounding box
//     (`design_origin` below gives that point in the drawing's coordinates);
//   - turned parts (shaft, bolt sensor, pendulum head) and the square peg (bolt angular): z is
//     the axis, the origin at the centre of the bounding box.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.hpp"
#include "core/pose.hpp"
#include "models/catalog.hpp"

namespace modelseg {

struct PartSpec {
  std::string name;                     ///< as in the paper and models.json
  std::string file;                     ///< mesh file name in models/
  std::array<std::uint8_t, 3> color{};  ///< sRGB colour the part has in the scenes
  /// Non-identity discrete symmetries (BOP's symmetries_discrete), translations in metres.
  std::vector<Pose> symmetries_discrete;
  std::vector<ContinuousSymmetry> symmetries_continuous;
  /// The point of the drawing (x, y) in mm that is the model origin (plates; zero otherwise).
  Eigen::Vector2d design_origin = Eigen::Vector2d::Zero();
  std::string frame;  ///< one-line description of the model frame
};

/// The seven parts, in the paper's order.
const std::vector<PartSpec>& part_specs();

/// Their names: faceplate, separator, pendulum, shaft, bolt angular, bolt sensor, pendulum head.
std::vector<std::string> part_names();

/// The spec of a part; InputError listing the known names for an unknown one.
const PartSpec& part_spec(const std::string& name);

/// Builds the closed, outward-oriented mesh of a part, in metres.
Mesh build_part(const std::string& name);

/// The sag (mm) allowed between a discretized curve and the true curve.
constexpr double kPartCurveSagMm = 0.02;

}  // namespace modelseg
