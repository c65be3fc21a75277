#pragma once
// Grasp rankers used by the planner (`jig plan --ranker quality|svm:MODEL|random`).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "jig/grasp/enumerate.hpp"

namespace jig::grasp {

class Ranker {
 public:
  virtual ~Ranker() = default;
  // Higher is better. Deterministic for a given ranker and triple. Safe to
  // call from several threads at once (no state changes).
  virtual std::vector<double> score(const GraspProblem& problem, Role role, std::span<const Triple> triples) const = 0;
  virtual std::string name() const = 0;
};

// "quality": Ferrari-Canny epsilon (GraspProblem::epsilon);
// "svm:MODEL": P(good) of the jig-svm/1 model file MODEL;
// "random": a seeded hash of (role, triple) in [0, 1), for comparison.
// Throws InputError for an unknown spec or a bad model file.
std::unique_ptr<Ranker> make_ranker(const std::string& spec, std::uint64_t seed = 1);

}  // namespace jig::grasp
