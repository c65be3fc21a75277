// Rankers: analytic epsilon, the SVM's P(good), seeded random.
#include "jig/grasp/ranker.hpp"

#include <fmt/core.h>

#include "jig/geometry/error.hpp"
#include "jig/grasp/svm.hpp"

namespace jig::grasp {
namespace {

class QualityRanker final : public Ranker {
 public:
  std::vector<double> score(const GraspProblem& p, int role, std::span<const Triple> t) const override {
    std::vector<double> s;
    s.reserve(t.size());
    for (const Triple& x : t) s.push_back(p.epsilon(role, x));
    return s;
  }
  std::string name() const override { return "quality"; }
};

class SvmRanker final : public Ranker {
 public:
  SvmRanker(SvmModel m, std::string path) : model_(std::move(m)), path_(std::move(path)) {}
  std::vector<double> score(const GraspProblem& p, int role, std::span<const Triple> t) const override {
    std::vector<Grasp3> g;
    g.reserve(t.size());
    for (const Triple& x : t) g.push_back(p.grasp(role, x));
    return model_.probabilities(g);
  }
  std::string name() const override { return "svm:" + path_; }

 private:
  SvmModel model_;
  std::string path_;
};

// SplitMix64 of (seed, role, triple): a reproducible uniform score.
class RandomRanker final : public Ranker {
 public:
  explicit RandomRanker(std::uint64_t seed) : seed_(seed) {}
  std::vector<double> score(const GraspProblem&, int role, std::span<const Triple> t) const override {
    std::vector<double> s;
    s.reserve(t.size());
    for (const Triple& x : t) {
      std::uint64_t z = seed_ ^ (static_cast<std::uint64_t>(role) << 62) ^ (static_cast<std::uint64_t>(x.f1) << 42) ^
                        (static_cast<std::uint64_t>(x.f2) << 21) ^ x.s;
      z += 0x9e3779b97f4a7c15ULL;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      z ^= z >> 31;
      s.push_back(static_cast<double>(z >> 11) * 0x1.0p-53);
    }
    return s;
  }
  std::string name() const override { return "random"; }

 private:
  std::uint64_t seed_;
};

}  // namespace

std::unique_ptr<Ranker> make_ranker(const std::string& spec, std::uint64_t seed) {
  if (spec == "quality") return std::make_unique<QualityRanker>();
  if (spec == "random") return std::make_unique<RandomRanker>(seed);
  if (spec.rfind("svm:", 0) == 0) {
    const std::string path = spec.substr(4);
    if (path.empty()) throw InputError("--ranker svm:MODEL needs a model file after \"svm:\"");
    SvmModel m = SvmModel::load(path);
    if (!m.has_probability()) throw InputError(fmt::format("{}: model has no probability estimates (retrain)", path));
    return std::make_unique<SvmRanker>(std::move(m), path);
  }
  throw InputError(fmt::format("unknown ranker \"{}\" (use quality, svm:MODEL or random)", spec));
}

}  // namespace jig::grasp
