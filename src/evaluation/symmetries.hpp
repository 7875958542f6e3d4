#pragma once
// Symmetry transformations of an object model, as BOP computes them
// (bop_toolkit_lib/misc.py, get_symmetry_transformations; Hodan et al., "BOP: Benchmark for
// 6D Object Pose Estimation", ECCV 2018).
//
// A symmetry S is a rigid transformation of the model frame that leaves the model's appearance
// unchanged: a ground-truth pose P_gt and P_gt * S are indistinguishable. The set returned is
//   { C_k * D_l }  for every discrete symmetry D_l (the identity included, first) and every
//                  discretised continuous symmetry C_k (only { D_l } if there is none),
// where a continuous symmetry about the axis a through the point o is discretised into
//   n = ceil(pi / max_sym_disc_step) rotations by the angles  2 pi k / n,  k = 0 .. n-1:
//   C_k = { R = Rot(a, 2 pi k / n),  t = o - R o }.
// max_sym_disc_step is a fraction of the model diameter: a model point at distance
// r <= diameter / 2 from the axis (an axis through the model) moves along an arc of
// 2 pi r / n <= pi * diameter / n <= max_sym_disc_step * diameter between consecutive rotations.
// BOP's default 0.01 gives n = 315.
// The first element is always the identity.

#include <vector>

#include "core/pose.hpp"
#include "models/catalog.hpp"

namespace modelseg {

struct SymmetryConfig {
  /// BOP's default (eval_calc_errors.py: max_sym_disc_step = 0.01).
  double max_sym_disc_step = 0.01;

  template <class V>
  void visit(V& v) {
    v.field("max_sym_disc_step", max_sym_disc_step, "diameter fraction",
            "continuous symmetries are discretised so that no model point moves more than this "
            "fraction of the diameter between consecutive rotations (BOP)",
            1e-4, 1.0);
  }
};

/// Number of rotations a continuous symmetry is discretised into: ceil(pi / max_sym_disc_step).
int continuous_symmetry_steps(double max_sym_disc_step);

/// The model's symmetry transformations (model frame), identity first; see the file comment.
std::vector<Pose> symmetry_transformations(const ModelInfo& model, const SymmetryConfig& config = {});

}  // namespace modelseg
