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
  // A cheap pre-filter for RankedOrder: one value per triple whose order
  // (higher first) approximates score()'s, at a small fraction of its cost.
  // Empty (the default) when the ranker has none: RankedOrder then scores
  // every triple. Same determinism and thread safety as score(); never NaN.
  virtual std::vector<double> surrogate(const GraspProblem& problem, Role role, std::span<const Triple> triples) const;
  virtual std::string name() const = 0;
};

// How RankedOrder orders the triples of a ranker that has a surrogate.
struct RankOptions {
  // The surrogate's next `block` best triples (surrogate descending, index
  // ascending on ties) are scored together and handed out in rank order within
  // the block. 0, or at least the number of triples: every triple is scored up
  // front and the order is exactly the reference (rank_order_brute).
  // 128, measured with bench/results/svm_own.model (rbf, 163 support
  // vectors; bench/results/speed_rbf.txt): the first triple is the exact
  // order's first in 55/60 regression instances and 426/562 real ones
  // (block 64: 49/60, 340/562), and ranking costs ~0.5x enumerating (exact: 10-20x).
  std::size_t block = 128;
  static RankOptions exact() { return RankOptions{0}; }
};

// The triples' indices in rank order, one at a time.
// Rankers without a surrogate (quality, random, svm with a poly2 model), or
// RankOptions::exact(): the exact order, score descending, index ascending
// among equal scores (the order of a stable sort by score); every triple is
// scored on construction, the order costs O(n) once and O(log n) per triple.
// A ranker with a surrogate (svm with an rbf model) and a block K < n: the
// surrogate of every triple on construction (O(n), cheap), then blocks of the
// surrogate's next K best, each scored when the previous one is used up and
// handed out by score (descending, index ascending). So only ~K triples are
// scored per block taken, and the order is NOT the exact one: the first item
// is the score's best among the surrogate's top K (the exact first when the
// surrogate ranks it there). Every triple comes out exactly once either way.
// Scores must not be NaN. `ranker`, `problem` and `triples` must outlive the order.
class RankedOrder {
 public:
  RankedOrder(const Ranker& ranker, const GraspProblem& problem, Role role, std::span<const Triple> triples,
              RankOptions options = {});
  struct Item {
    std::size_t index = 0;  // into triples
    double score = 0;       // the ranker's score() of the triple
  };
  std::optional<Item> next();  // nullopt after the last
  bool done() const { return heap_.empty() && block_.empty(); }
  std::size_t scored() const { return scored_; }  // triples scored with score() so far
  bool exact() const { return !lazy_; }           // the order is the reference's

 private:
  void fill_block();
  const Ranker* ranker_;
  const GraspProblem* problem_;
  Role role_;
  std::span<const Triple> triples_;
  std::size_t block_size_ = 0;
  bool lazy_ = false;
  std::vector<Item> heap_;   // exact: by score; lazy: by surrogate (Item::score holds the surrogate)
  std::vector<Item> block_;  // lazy: the current block, best last
  std::size_t scored_ = 0;
};

// The reference of the block order: indices by surrogate (stable, descending),
// cut into blocks of `block`, each block sorted by score descending, index
// ascending on ties (block 0 or >= n: the whole, i.e. rank_order_brute(scores)).
std::vector<std::size_t> rank_order_blocks_brute(std::span<const double> scores, std::span<const double> surrogate,
                                                 std::size_t block);

// The reference order: a stable sort by score, descending.
std::vector<std::size_t> rank_order_brute(std::span<const double> scores);

// "quality": Ferrari-Canny epsilon (GraspProblem::epsilon);
// "svm:MODEL": P(good) of the jig-svm/1 model file MODEL;
// "random": a seeded hash of (role, triple) in [0, 1), for comparison.
// Throws InputError for an unknown spec or a bad model file.
std::unique_ptr<Ranker> make_ranker(const std::string& spec, std::uint64_t seed = 1);

}  // namespace jig::grasp
