#pragma once
// Why verification (recognition/hypothesis_verification.hpp) accepted or rejected one
// hypothesis, in the order its tests apply: a hypothesis must have min_supported supported
// points, then min_inlier_fraction of its visible points supported, then at most
// max_free_space_fraction of them in front of the observed surface, then explain at least one
// scene point (of the subset, if one is given), to be a candidate; a candidate is accepted when
// the global selection takes it, and otherwise either overlaps an accepted hypothesis by more
// than max_conflict_fraction (conflict) or would not raise the objective (score).

#include <cstdint>

namespace modelseg {

enum class VerificationVerdict : std::uint8_t {
  accepted,
  supported,         ///< fewer than min_supported supported model points
  inlier_fraction,   ///< supported / visible below min_inlier_fraction
  free_space,        ///< free-space violations / visible above max_free_space_fraction
  interpenetration,  ///< model points inside parts placed before above PlacedSolids::max_fraction
  explained,         ///< explains no scene point (of the subset)
  conflict,          ///< a candidate that overlaps an accepted hypothesis too much
  score,             ///< a candidate the selection did not take (no gain in the objective)
};

inline const char* verdict_name(VerificationVerdict v) {
  switch (v) {
    case VerificationVerdict::accepted:
      return "accepted";
    case VerificationVerdict::supported:
      return "supported";
    case VerificationVerdict::inlier_fraction:
      return "inlier_fraction";
    case VerificationVerdict::free_space:
      return "free_space";
    case VerificationVerdict::interpenetration:
      return "interpenetration";
    case VerificationVerdict::explained:
      return "explained";
    case VerificationVerdict::conflict:
      return "conflict";
    case VerificationVerdict::score:
      return "score";
  }
  return "?";
}

}  // namespace modelseg
