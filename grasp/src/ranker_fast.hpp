#pragma once
// The SVM ranker's fast path, exposed for tests (internal to jig::grasp).
#include <string>
#include <vector>

#include "jig/grasp/features.hpp"

namespace jig::grasp::detail {

// The feature vector of `g` as the fast path computes it (from the formulas
// of feature_formulas.hpp, with shared reciprocals), in grasp_features order.
// Equal to grasp_features(g, set) within a few ulps. Sets: "paper9", "ext",
// "ext2" (else throws InputError).
std::vector<double> fast_path_features(const Grasp3& g, const std::string& set);

}  // namespace jig::grasp::detail
