#pragma once
// Counter-based random numbers: every random value is a pure function of (seed, pixel,
// stream), so a rendering gives the same bytes whatever the thread count or the order in
// which pixels are visited. Gaussian values come from Box-Muller on two hashed uniforms
// (std::normal_distribution's output is implementation-defined, so it is not used).

#include <cmath>
#include <cstdint>

namespace modelseg::noise {

/// SplitMix64's finaliser (Steele et al. 2014): a bijective 64-bit mix.
inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// The hash of (seed, index, stream): independent streams per purpose (depth noise,
/// dropouts, colour channels, ...).
inline std::uint64_t hash3(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  return mix64(mix64(mix64(seed) ^ index) + stream * 0xd1b54a32d192ed03ULL);
}

/// Uniform in (0, 1): never exactly 0, so log() in Box-Muller is finite.
inline double uniform(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  return (static_cast<double>(hash3(seed, index, stream) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

/// Standard normal by Box-Muller from streams `stream` and `stream + 1`.
inline double gaussian(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  const double u1 = uniform(seed, index, stream);
  const double u2 = uniform(seed, index, stream + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

/// Smooth value noise in 2D (lattice values hashed, smoothstep-interpolated), in [0, 1].
inline double value_noise(std::uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  auto lattice = [&](std::int64_t a, std::int64_t b) {
    return uniform(seed, static_cast<std::uint64_t>(a) * 0x100000001b3ULL ^ static_cast<std::uint64_t>(b),
                   77);
  };
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  const double a = lattice(ix, iy), b = lattice(ix + 1, iy), c = lattice(ix, iy + 1),
               d = lattice(ix + 1, iy + 1);
  return (a * (1 - sx) + b * sx) * (1 - sy) + (c * (1 - sx) + d * sx) * sy;
}

}  // namespace modelseg::noise
