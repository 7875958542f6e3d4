#pragma once
// The simulated Kinect v1: its geometry and its depth and colour noise, in one config.
//
// Depth pipeline per pixel (after Khoshelham & Elberink 2012 and Nguyen et al. 2012):
//   ideal depth z -> disparity d = f b / z -> d += N(0, sigma_d), sigma_d = f b sigma_z / z^2
//   -> d quantised to 1/8 pixel -> z = f b / d -> z in whole millimetres (as OpenNI gives it),
// with sigma_z(z, theta) = 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2
// (Nguyen et al. 2012, eq. 6, theta = angle between the surface normal and the camera ray).
// Pixels the projector (baseline b along the camera's x axis) cannot see, pixels outside
// the range, and, increasingly, pixels seen at grazing angles, are invalid (NaN).

#include <cmath>

namespace modelseg {

struct KinectConfig {
  double baseline = 0.075;      ///< m, projector offset along camera +x
  double min_range = 0.5;       ///< m
  double max_range = 4.0;       ///< m
  double sigma_z0 = 0.0012;     ///< m, axial noise at 0.4 m
  double sigma_z2 = 0.0019;     ///< m/m^2, quadratic growth with (z - 0.4)
  double sigma_angle = 0.0001;  ///< m * sqrt(m), Nguyen's angle term coefficient
  double subpixel = 8.0;        ///< disparity quantisation steps per pixel
  double depth_unit = 0.001;    ///< m, OpenNI reports depth in whole millimetres (0 = off)
  double dropout_start = 1.22;  ///< rad (70 deg): grazing pixels begin to drop out
  double dropout_full = 1.48;   ///< rad (85 deg): all pixels at least this grazing drop out
  double xy_resolution =
      1.0 / 8192;  ///< m, x and y are stored on this grid (0.12 mm, far below a pixel's footprint)
  double edge_threshold = 0.02;  ///< m, depth jump that makes a pixel an edge pixel
  double edge_jitter = 0.5;      ///< probability that an edge pixel takes a neighbour's sample
  double color_noise = 2.0;      ///< 8-bit levels, sigma of per-channel colour noise
  double edge_blur = 1.0;        ///< 1 = colour of edge pixels is the 3x3 mean, 0 = no blur

  template <class V>
  void visit(V& v) {
    v.field("baseline", baseline, "m", "projector offset along the camera's x axis", 0.0, 0.5);
    v.field("min_range", min_range, "m", "nearest valid depth", 0.0, 10.0);
    v.field("max_range", max_range, "m", "farthest valid depth", 0.1, 20.0);
    v.field("sigma_z0", sigma_z0, "m", "axial noise constant (Nguyen et al. 2012)", 0.0, 0.1);
    v.field("sigma_z2", sigma_z2, "m^-1", "axial noise growth with (z - 0.4 m)^2", 0.0, 0.1);
    v.field("sigma_angle", sigma_angle, "m^1.5", "axial noise growth at grazing angles", 0.0, 0.01);
    v.field("subpixel", subpixel, "1/px", "disparity quantisation steps per pixel", 1.0, 1024.0);
    v.field("depth_unit", depth_unit, "m", "depth resolution of the driver's output (OpenNI: 1 mm; 0 = off)",
            0.0, 0.01);
    v.field("dropout_start", dropout_start, "rad", "incidence angle where dropouts begin", 0.0, 1.5708);
    v.field("dropout_full", dropout_full, "rad", "incidence angle where every pixel drops out", 0.0, 1.5708);
    v.field("xy_resolution", xy_resolution, "m",
            "grid of the stored x and y (0 = exact floats; coarser compresses better)", 0.0, 0.01);
    v.field("edge_threshold", edge_threshold, "m", "depth jump marking an edge pixel", 0.0, 1.0);
    v.field("edge_jitter", edge_jitter, "", "probability an edge pixel takes a neighbour's sample", 0.0, 1.0);
    v.field("color_noise", color_noise, "levels", "sigma of per-channel colour noise (8-bit)", 0.0, 50.0);
    v.field("edge_blur", edge_blur, "", "colour blur at depth edges (0..1)", 0.0, 1.0);
  }
};

/// Axial depth noise sigma_z (m) at depth z (m) and incidence angle theta (rad).
inline double kinect_sigma_z(const KinectConfig& c, double z, double theta) {
  const double dz = z - 0.4;
  double s = c.sigma_z0 + c.sigma_z2 * dz * dz;
  const double rest = 1.5707963267948966 - theta;
  if (rest > 1e-3)
    s += c.sigma_angle / std::sqrt(z) * theta * theta / (rest * rest);
  else
    s += c.sigma_angle / std::sqrt(z) * theta * theta / 1e-6;
  return s;
}

/// Measured depth from ideal depth z, focal length f (px), angle theta and a standard normal
/// sample g: disparity, noise, 1/subpixel quantisation, back to depth.
inline double kinect_measure(const KinectConfig& c, double f, double z, double theta, double g) {
  const double fb = f * c.baseline;
  const double d = fb / z;
  const double sigma_d = fb * kinect_sigma_z(c, z, theta) / (z * z);
  const double dq = std::round((d + sigma_d * g) * c.subpixel) / c.subpixel;
  if (dq <= 0) return std::nan("");
  const double zq = fb / dq;
  return c.depth_unit > 0 ? std::round(zq / c.depth_unit) * c.depth_unit : zq;
}

/// Probability that a pixel at incidence angle theta drops out (0 below dropout_start,
/// rising quadratically to 1 at dropout_full).
inline double kinect_dropout(const KinectConfig& c, double theta) {
  if (theta <= c.dropout_start) return 0.0;
  if (theta >= c.dropout_full) return 1.0;
  const double s = (theta - c.dropout_start) / (c.dropout_full - c.dropout_start);
  return s * s;
}

}  // namespace modelseg
