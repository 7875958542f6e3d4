// Polygon-with-holes triangulation through the GLU tessellator (SGI Free License B, permissive;
// needs no GL context). Used rather than a hand-written ear clipper with hole bridging.
#include "models/triangulate.hpp"

#include <GL/glu.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace modelseg {
namespace {

struct TessState {
  std::vector<int> indices;  // every three form a triangle (edge-flag callback forces GL_TRIANGLES)
  std::string error;
};

void GLAPIENTRY on_begin(GLenum type, void* data) {
  if (type != GL_TRIANGLES)
    static_cast<TessState*>(data)->error = "tessellator emitted a non-triangle primitive";
}
void GLAPIENTRY on_vertex(void* vertex, void* data) {
  static_cast<TessState*>(data)->indices.push_back(*static_cast<const int*>(vertex));
}
void GLAPIENTRY on_edge_flag(GLboolean, void*) {}
void GLAPIENTRY on_combine(GLdouble[3], void* [4], GLfloat[4], void** out, void* data) {
  static_cast<TessState*>(data)->error = "contours intersect (the tessellator had to add a vertex)";
  *out = nullptr;
}
void GLAPIENTRY on_error(GLenum code, void* data) {
  static_cast<TessState*>(data)->error =
      std::string("GLU tessellator error: ") + reinterpret_cast<const char*>(gluErrorString(code));
}

using Callback = _GLUfuncptr;

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d e1 = b - a, e2 = c - a;
  return e1.x() * e2.y() - e1.y() * e2.x();
}

// The tessellator emits zero-area triangles where vertices of different contours are
// collinear (e.g. a hole's side in line with an outline edge). Each such sliver (a, b, c), b on
// the segment ac, is removed by splitting its neighbour (c, a, d) across ac into (a, b, d) and
// (b, c, d), which keeps the triangulation conforming.
void remove_slivers(std::vector<std::array<int, 3>>& tris, const std::vector<Eigen::Vector2d>& p) {
  auto is_sliver = [&](const std::array<int, 3>& t, int& apex) {
    double longest = 0;
    apex = 0;
    for (int k = 0; k < 3; ++k) {
      const double len = (p[t[(k + 1) % 3]] - p[t[(k + 2) % 3]]).squaredNorm();
      if (len > longest) longest = len, apex = k;
    }
    return std::abs(cross2(p[t[0]], p[t[1]], p[t[2]])) <= 1e-9 * longest;
  };
  for (std::size_t guard = 0; guard < 4 * tris.size() + 16; ++guard) {
    std::size_t s = 0;
    int apex = 0;
    for (; s < tris.size(); ++s)
      if (is_sliver(tris[s], apex)) break;
    if (s == tris.size()) return;
    const int b = tris[s][apex], a = tris[s][(apex + 1) % 3], c = tris[s][(apex + 2) % 3];
    std::size_t n = 0;
    int d = -1;
    for (; n < tris.size(); ++n) {
      if (n == s) continue;
      const auto& t = tris[n];
      const bool has_a = t[0] == a || t[1] == a || t[2] == a, has_c = t[0] == c || t[1] == c || t[2] == c;
      if (has_a && has_c) {
        for (int k = 0; k < 3; ++k)
          if (t[k] != a && t[k] != c) d = t[k];
        break;
      }
    }
    if (n == tris.size() || d < 0)
      throw std::runtime_error("triangulate_polygon: a zero-area triangle lies on a contour edge");
    tris[s] = {{a, b, d}};
    tris[n] = {{b, c, d}};
  }
  throw std::runtime_error("triangulate_polygon: could not remove zero-area triangles");
}

}  // namespace

std::vector<std::array<int, 3>> triangulate_polygon(
    const std::vector<std::vector<Eigen::Vector2d>>& contours) {
  std::unique_ptr<GLUtesselator, void (*)(GLUtesselator*)> tess(gluNewTess(), gluDeleteTess);
  if (!tess) throw std::runtime_error("gluNewTess failed");
  TessState state;
  gluTessCallback(tess.get(), GLU_TESS_BEGIN_DATA, reinterpret_cast<Callback>(&on_begin));
  gluTessCallback(tess.get(), GLU_TESS_VERTEX_DATA, reinterpret_cast<Callback>(&on_vertex));
  gluTessCallback(tess.get(), GLU_TESS_EDGE_FLAG_DATA, reinterpret_cast<Callback>(&on_edge_flag));
  gluTessCallback(tess.get(), GLU_TESS_COMBINE_DATA, reinterpret_cast<Callback>(&on_combine));
  gluTessCallback(tess.get(), GLU_TESS_ERROR_DATA, reinterpret_cast<Callback>(&on_error));
  gluTessProperty(tess.get(), GLU_TESS_WINDING_RULE, GLU_TESS_WINDING_ODD);
  gluTessNormal(tess.get(), 0.0, 0.0, 1.0);

  // The tessellator keeps pointers to the coordinates and the vertex data until it ends.
  std::vector<std::array<GLdouble, 3>> coords;
  std::vector<int> ids;
  std::size_t total = 0;
  for (const auto& c : contours) total += c.size();
  coords.reserve(total);
  ids.reserve(total);
  std::vector<Eigen::Vector2d> all;
  all.reserve(total);

  gluTessBeginPolygon(tess.get(), &state);
  for (const auto& contour : contours) {
    gluTessBeginContour(tess.get());
    for (const auto& p : contour) {
      coords.push_back({p.x(), p.y(), 0.0});
      ids.push_back(static_cast<int>(ids.size()));
      all.push_back(p);
      gluTessVertex(tess.get(), coords.back().data(), &ids.back());
    }
    gluTessEndContour(tess.get());
  }
  gluTessEndPolygon(tess.get());
  if (!state.error.empty()) throw std::runtime_error("triangulate_polygon: " + state.error);
  if (state.indices.size() % 3 != 0) throw std::runtime_error("triangulate_polygon: incomplete triangle");

  std::vector<std::array<int, 3>> triangles;
  triangles.reserve(state.indices.size() / 3);
  for (std::size_t i = 0; i < state.indices.size(); i += 3)
    triangles.push_back({{state.indices[i], state.indices[i + 1], state.indices[i + 2]}});
  remove_slivers(triangles, all);
  for (auto& t : triangles)
    if (cross2(all[t[0]], all[t[1]], all[t[2]]) < 0) std::swap(t[1], t[2]);
  return triangles;
}

}  // namespace modelseg
