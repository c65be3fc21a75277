#pragma once
// Grasp rankers used by the planner (`jig plan --ranker quality|svm:MODEL|random`).
#include <cstdint>
#include <memory>
#include <optional>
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

// The triples' indices in rank order, one at a time: score descending, index
// ascending among equal scores (the order of a stable sort by score). Every
// triple is scored on construction (the rankers have no bound that would let
// ranges go unscored); the order itself costs O(n) once and O(log n) per
// triple taken, not a full sort. Scores must not be NaN.
class RankedOrder {
 public:
  RankedOrder(const Ranker& ranker, const GraspProblem& problem, Role role, std::span<const Triple> triples);
  struct Item {
    std::size_t index = 0;  // into triples
    double score = 0;
  };
  std::optional<Item> next();  // nullopt after the last
  bool done() const { return heap_.empty(); }
  std::size_t scored() const { return scored_; }  // triples scored

 private:
  std::vector<Item> heap_;
  std::size_t scored_ = 0;
};

// The reference order: a stable sort by score, descending.
std::vector<std::size_t> rank_order_brute(std::span<const double> scores);

// "quality": Ferrari-Canny epsilon (GraspProblem::epsilon);
// "svm:MODEL": P(good) of the jig-svm/1 model file MODEL;
// "random": a seeded hash of (role, triple) in [0, 1), for comparison.
// Throws InputError for an unknown spec or a bad model file.
std::unique_ptr<Ranker> make_ranker(const std::string& spec, std::uint64_t seed = 1);

}  // namespace jig::grasp
