#pragma once
// `--auto-pair` of `jig scene` and `jig demo`: the objects found in an image as a
// scene without a human's choices. Every component with a polygon becomes an
// object obj1..objN; the largest is the support (jig::pair::choose_support); the
// pair and its goal come from jig::pair::propose, best first.
#include <fmt/core.h>

#include <optional>
#include <string>
#include <vector>

#include "jig/core/error.hpp"
#include "jig/core/scene.hpp"
#include "jig/pair/pair.hpp"
#include "jig/vision/detect.hpp"

namespace jig::app {

// Contact tolerance for outlines traced in an image [mm] (their noise is a few tenths).
inline constexpr double kImagePairTolerance = 0.5;

struct AutoPair {
  Scene scene;                          // with the best proposal as its goal
  std::vector<pair::Proposal> proposals;  // best first (at least one)
};

// Throws InputError naming `source` when fewer than three objects were found or no
// pair is proposed.
inline AutoPair auto_pair_scene(const vision::Detection& det, const std::optional<Workspace>& workspace,
                                const std::string& source) {
  Scene s;
  for (const auto& ob : det.objects)
    if (!ob.polygon_mm.empty()) s.objects.push_back({fmt::format("obj{}", s.objects.size() + 1), ob.polygon_mm});
  s.workspace = workspace;
  try {
    s = pair::choose_support(s);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: --auto-pair: {}", source, e.what()));
  }
  pair::PairOptions po;
  po.top = 3;
  po.contact_tolerance = kImagePairTolerance;
  AutoPair out;
  out.proposals = pair::propose(s.objects, po).proposals;
  if (out.proposals.empty()) throw InputError(fmt::format("{}: --auto-pair: no pair proposed among the objects", source));
  out.scene = pair::with_goal(s, out.proposals.front());
  return out;
}

// One line per proposal, as `jig pair` prints them.
inline void print_proposals(const std::vector<pair::Proposal>& proposals, const char* indent) {
  for (std::size_t i = 0; i < proposals.size(); ++i)
    fmt::print(stderr, "{}{}. a={} b={} ({}, score {:.3f}): {}\n", indent, i + 1, proposals[i].a, proposals[i].b,
               pair::to_string(proposals[i].kind), proposals[i].score, proposals[i].note);
}

}  // namespace jig::app
