// Rankers: analytic epsilon, the SVM's P(good), seeded random.
#include "jig/grasp/ranker.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <Eigen/Core>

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

// P(good) of every triple. A poly2 model on "paper9" takes the fast path: the
// quadratic form split into the part fixed by the finger pair (computed once
// per run of triples with the same pair, as the enumerator emits them) and the
// part that varies with the support contact; features come straight from the
// samples (no Grasp3, no allocation per triple). Other models: features per
// triple, then the model. Equal to SvmModel::probability(problem.grasp(...))
// up to rounding (tested).
class SvmRanker final : public Ranker {
 public:
  SvmRanker(SvmModel m, std::string path) : model_(std::move(m)), path_(std::move(path)) {
    const SvmModel::QuadraticForm* q = model_.quadratic_form();
    fast_ = q != nullptr && model_.feature_set() == "paper9";
    if (!fast_) return;
    const auto A = [&](int i, int j) { return q->a[static_cast<std::size_t>(i * 9 + j)]; };
    for (int k = 0; k < kV; ++k) {
      bv_[k] = q->b[static_cast<std::size_t>(kVar[k])];
      av0_[k] = 2 * A(kVar[k], 0);
      av3_[k] = 2 * A(kVar[k], 3);
    }
    int w = 0;
    for (int k = 0; k < kV; ++k)
      for (int l = k; l < kV; ++l) avv_[w++] = (k == l ? 1.0 : 2.0) * A(kVar[k], kVar[l]);
    a00_ = A(0, 0), a03_ = 2 * A(0, 3), a33_ = A(3, 3), b0_ = q->b[0], b3_ = q->b[3], c_ = q->c;
    if (model_.has_probability()) platt_ = model_.platt();
  }

  std::vector<double> score(const GraspProblem& p, int role, std::span<const Triple> t) const override {
    if (!fast_) {
      std::vector<Grasp3> g;
      g.reserve(t.size());
      for (const Triple& x : t) g.push_back(p.grasp(role, x));
      return model_.probabilities(g);
    }
    return score_fast(p, role, t);
  }
  std::string name() const override { return "svm:" + path_; }

 private:
  // paper9 indices that vary with the support contact (0: n1.n2 and 3: (p1-p2).n1/|p1-p2| do not).
  static constexpr int kV = 7;
  static constexpr int kVar[kV] = {1, 2, 4, 5, 6, 7, 8};
  static constexpr std::size_t kChunk = 64;
  static constexpr std::size_t row_start(std::size_t r) { return r * kV - r * (r - 1) / 2; }  // in avv_

  // Row R of the packed upper triangle: sum_{l >= R} avv_Rl x_l (unrolled at compile time).
  template <std::size_t R, std::size_t... J>
  double row(const double* x, std::index_sequence<J...>) const {
    return ((avv_[row_start(R) + J] * x[R + J]) + ...);
  }
  template <std::size_t... K>
  double quad(const double* x, const double* w, std::index_sequence<K...>) const {
    return ((x[K] * (w[K] + row<K>(x, std::make_index_sequence<kV - K>{}))) + ...);
  }

  // AVX2 clone picked at load time where the CPU has it (4 doubles a vector), else SSE2. (An
  // AVX2+FMA "arch=haswell" clone measured slower here.)
  __attribute__((target_clones("avx2", "default"))) std::vector<double> score_fast(const GraspProblem& p, int role,
                                                                                  std::span<const Triple> t) const {
    const auto& H = p.samples(GraspProblem::held_object(role));
    const auto& S = p.samples(GraspProblem::supported_object(role));
    std::vector<double> out(t.size());
    // The support samples as arrays (contiguous loads in the gather below).
    const std::size_t ns = S.size();
    std::array<std::vector<double>, 4> soa;
    for (auto& v : soa) v.resize(ns);
    for (std::size_t k = 0; k < ns; ++k)
      soa[0][k] = S[k].point.x, soa[1][k] = S[k].point.y, soa[2][k] = S[k].normal_in.x, soa[3][k] = S[k].normal_in.y;
    double sx[kChunk], sy[kChunk], snx[kChunk], sny[kChunk], f[kV][kChunk], dec[kChunk];
    std::size_t i = 0;
    while (i < t.size()) {
      const std::uint32_t f1 = t[i].f1, f2 = t[i].f2;
      const ContactSample& a = H.at(f1);
      const ContactSample& b = H.at(f2);
      const double p1x = a.point.x, p1y = a.point.y, n1x = a.normal_in.x, n1y = a.normal_in.y;
      const double p2x = b.point.x, p2y = b.point.y, n2x = b.normal_in.x, n2y = b.normal_in.y;
      const double dx = p1x - p2x, dy = p1y - p2y, l12 = std::sqrt(dx * dx + dy * dy);
      const double f0 = n1x * n2x + n1y * n2y, f3 = (dx * n1x + dy * n1y) / l12;
      const double cp = c_ + b0_ * f0 + b3_ * f3 + a00_ * f0 * f0 + a03_ * f0 * f3 + a33_ * f3 * f3;
      double w[kV];
      for (int k = 0; k < kV; ++k) w[k] = bv_[k] + av0_[k] * f0 + av3_[k] * f3;
      // The run of triples with this finger pair, in chunks.
      std::size_t end = i;
      while (end < t.size() && end - i < kChunk && t[end].f1 == f1 && t[end].f2 == f2) ++end;
      const std::size_t n = end - i;
      for (std::size_t q = 0; q < n; ++q) {
        const std::uint32_t k = t[i + q].s;
        if (k >= ns) throw std::out_of_range("svm ranker: support sample index");
        sx[q] = soa[0][k], sy[q] = soa[1][k], snx[q] = soa[2][k], sny[q] = soa[3][k];
      }
      for (std::size_t q = 0; q < n; ++q) {
        const double p3x = sx[q], p3y = sy[q], n3x = snx[q], n3y = sny[q];
        f[0][q] = n1x * n3x + n1y * n3y;
        f[1][q] = n2x * n3x + n2y * n3y;
        const double ex = p2x - p3x, ey = p2y - p3y;
        f[2][q] = (ex * n2x + ey * n2y) / std::sqrt(ex * ex + ey * ey);
        const double gx = p3x - p1x, gy = p3y - p1y;
        f[3][q] = (gx * n3x + gy * n3y) / std::sqrt(gx * gx + gy * gy);
        // 3 (c - p_i): the factor 3 cancels in (c - p_i).n_i / |c - p_i|.
        const double sx3 = p1x + p2x + p3x, sy3 = p1y + p2y + p3y;
        const double u1x = sx3 - 3 * p1x, u1y = sy3 - 3 * p1y, u2x = sx3 - 3 * p2x, u2y = sy3 - 3 * p2y;
        const double u3x = sx3 - 3 * p3x, u3y = sy3 - 3 * p3y;
        f[4][q] = (u1x * n1x + u1y * n1y) / std::sqrt(u1x * u1x + u1y * u1y);
        f[5][q] = (u2x * n2x + u2y * n2y) / std::sqrt(u2x * u2x + u2y * u2y);
        f[6][q] = (u3x * n3x + u3y * n3y) / std::sqrt(u3x * u3x + u3y * u3y);
      }
      // cp + sum_k x_k (w_k + sum_{l >= k} avv_kl x_l), straight-line per triple (the loop over q vectorises).
      for (std::size_t q = 0; q < n; ++q) {
        const double x[kV] = {f[0][q], f[1][q], f[2][q], f[3][q], f[4][q], f[5][q], f[6][q]};
        dec[q] = cp + quad(x, w, std::make_index_sequence<kV>{});
      }
      // Platt (SvmModel::platt), clamped like libsvm; Eigen's vectorised exp.
      double sum = 0;
      for (std::size_t q = 0; q < n; ++q) sum += dec[q];
      const bool finite = l12 > 0 && std::isfinite(sum);
      const auto m = static_cast<Eigen::Index>(n);
      const Eigen::Map<const Eigen::ArrayXd> d(dec, m);
      Eigen::Map<Eigen::ArrayXd>(out.data() + i, m) =
          (1.0 / (1.0 + (platt_.a * d + platt_.b).exp())).max(1e-7).min(1 - 1e-7);
      // Coincident points (the features' precondition) give a non-finite value:
      // the generic path then throws as SvmModel::probability does.
      if (!finite)
        for (std::size_t q = 0; q < n; ++q) out[i + q] = model_.probability(p.grasp(role, t[i + q]));
      i = end;
    }
    return out;
  }

  SvmModel model_;
  std::string path_;
  bool fast_ = false;
  SvmModel::Platt platt_;
  // The raw-feature quadratic form regrouped: pair part (features 0, 3) and varying part.
  double bv_[kV]{}, av0_[kV]{}, av3_[kV]{}, avv_[kV * (kV + 1) / 2]{};
  double a00_ = 0, a03_ = 0, a33_ = 0, b0_ = 0, b3_ = 0, c_ = 0;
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
