// Rankers: analytic epsilon, the SVM's P(good), seeded random.
#include "jig/grasp/ranker.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <utility>

#include <Eigen/Core>

#include "feature_formulas.hpp"
#include "jig/core/assert.hpp"
#include "jig/core/error.hpp"
#include "jig/grasp/svm.hpp"
#include "ranker_fast.hpp"
#include "target_clones.hpp"

namespace jig::grasp {
namespace {

namespace fm = formulas;

class QualityRanker final : public Ranker {
 public:
  std::vector<double> score(const GraspProblem& p, Role role, std::span<const Triple> t) const override {
    std::vector<double> s;
    s.reserve(t.size());
    for (const Triple& x : t) s.push_back(p.epsilon(role, x));
    return s;
  }
  std::string name() const override { return "quality"; }
};

// The fast path's feature layouts. A layout splits its feature set into the
// features fixed by the finger pair (kPair) and those that vary with the
// support contact (kVar), and computes both straight from the samples
// (points [mm], inward unit normals) with the formulas of feature_formulas.hpp
// (the ones features.cpp uses), sharing reciprocals between the divisions.
struct FingerPair {
  double p1x, p1y, n1x, n1y, p2x, p2y, n2x, n2y;
  double l12;      // |p1 - p2| [mm]
  double inv_l12;  // 1 / l12 [1/mm]
};

[[gnu::always_inline]] inline FingerPair finger_pair(Vec2d p1, Vec2d n1, Vec2d p2, Vec2d n2) {
  FingerPair fp{p1.x, p1.y, n1.x, n1.y, p2.x, p2.y, n2.x, n2.y, 0, 0};
  fp.l12 = std::sqrt((fp.p1x - fp.p2x) * (fp.p1x - fp.p2x) + (fp.p1y - fp.p2y) * (fp.p1y - fp.p2y));
  fp.inv_l12 = 1.0 / fp.l12;
  return fp;
}

struct Paper9Layout {
  static constexpr int kN = fm::kPaper9, kP = 2, kV = 7;
  static constexpr std::array<int, kP> kPair = {0, 3};
  static constexpr int kVar[kV] = {1, 2, 4, 5, 6, 7, 8};
  [[gnu::always_inline]] static void pair(const FingerPair& a, double* x) {
    x[0] = fm::normals(a.n1x, a.n1y, a.n2x, a.n2y);
    x[1] = fm::side_along(a.p1x - a.p2x, a.p1y - a.p2y, a.n1x, a.n1y) / a.l12;
  }
  // The varying features of one triple, support contact (p3, n3); the loop over triples vectorises.
  // Divisions are the costly part: the five lengths share one reciprocal.
  [[gnu::always_inline]] static void var(const FingerPair& a, double p3x, double p3y, double n3x, double n3y, double* f) {
    f[0] = fm::normals(a.n1x, a.n1y, n3x, n3y);
    f[1] = fm::normals(a.n2x, a.n2y, n3x, n3y);
    const double ex = a.p2x - p3x, ey = a.p2y - p3y, l23 = std::sqrt(ex * ex + ey * ey);
    const double gx = p3x - a.p1x, gy = p3y - a.p1y, l31 = std::sqrt(gx * gx + gy * gy);
    Centroid c(a, p3x, p3y);
    const double l2331 = l23 * l31, inv = 1.0 / (l2331 * c.l123);
    const double inv23 = l31 * c.l123 * inv, inv31 = l23 * c.l123 * inv;
    f[2] = fm::side_along(ex, ey, a.n2x, a.n2y) * inv23;
    f[3] = fm::side_along(gx, gy, n3x, n3y) * inv31;
    c.terms(a, n3x, n3y, l2331 * inv, f + 4);
  }
  // (c - p_i).n_i / |c - p_i| for i = 1, 2, 3, computed on 3 (c - p_i): the factor cancels.
  struct Centroid {
    double u1x, u1y, u2x, u2y, u3x, u3y, l1, l2, l3, l123;
    [[gnu::always_inline]] Centroid(const FingerPair& a, double p3x, double p3y) {
      const double sx3 = a.p1x + a.p2x + p3x, sy3 = a.p1y + a.p2y + p3y;
      u1x = sx3 - 3 * a.p1x, u1y = sy3 - 3 * a.p1y, u2x = sx3 - 3 * a.p2x, u2y = sy3 - 3 * a.p2y;
      u3x = sx3 - 3 * p3x, u3y = sy3 - 3 * p3y;
      l1 = std::sqrt(u1x * u1x + u1y * u1y), l2 = std::sqrt(u2x * u2x + u2y * u2y), l3 = std::sqrt(u3x * u3x + u3y * u3y);
      l123 = l1 * l2 * l3;
    }
    // inv123 = 1 / (l1 l2 l3).
    [[gnu::always_inline]] void terms(const FingerPair& a, double n3x, double n3y, double inv123, double* f) const {
      f[0] = fm::centroid_along(u1x, u1y, a.n1x, a.n1y) * (l2 * l3 * inv123);
      f[1] = fm::centroid_along(u2x, u2y, a.n2x, a.n2y) * (l1 * l3 * inv123);
      f[2] = fm::centroid_along(u3x, u3y, n3x, n3y) * (l1 * l2 * inv123);
    }
  };
};

// "ext": paper9 then the 11 of features.cpp (ext_features), u = (p2 - p1)/|p2 - p1|, r = p3 - p1;
// "ext2" (kMargins): then min and max of (u.n1, -u.n2), both fixed by the finger pair.
template <bool kMargins>
struct ExtLayout {
  static constexpr int kN = kMargins ? fm::kExt2 : fm::kExt, kP = kMargins ? 7 : 5, kV = 15;
  static constexpr std::array<int, kP> kPair = [] {
    std::array<int, kP> p{};
    const int base[5] = {0, 3, 9, 16, 17};
    for (int i = 0; i < 5; ++i) p[static_cast<std::size_t>(i)] = base[i];
    if constexpr (kMargins) p[5] = 20, p[6] = 21;
    return p;
  }();
  static constexpr int kVar[kV] = {1, 2, 4, 5, 6, 7, 8, 10, 11, 12, 13, 14, 15, 18, 19};
  [[gnu::always_inline]] static void pair(const FingerPair& a, double* x) {
    const double dx = a.p1x - a.p2x, dy = a.p1y - a.p2y;
    const double ux = -dx / a.l12, uy = -dy / a.l12;
    x[0] = fm::normals(a.n1x, a.n1y, a.n2x, a.n2y);
    x[1] = fm::side_along(dx, dy, a.n1x, a.n1y) / a.l12;
    x[2] = fm::side_across(dx, dy, a.n1x, a.n1y) / a.l12;
    x[3] = fm::finger1_on_axis(ux, uy, a.n1x, a.n1y);
    x[4] = fm::finger2_on_axis(ux, uy, a.n2x, a.n2y);
    if constexpr (kMargins) x[5] = fm::worse_finger(x[3], x[4]), x[6] = fm::better_finger(x[3], x[4]);
  }
  // As Paper9Layout::var, with one reciprocal for all seven divisors.
  [[gnu::always_inline]] static void var(const FingerPair& a, double p3x, double p3y, double n3x, double n3y, double* f) {
    f[0] = fm::normals(a.n1x, a.n1y, n3x, n3y);
    f[1] = fm::normals(a.n2x, a.n2y, n3x, n3y);
    const double ex = a.p2x - p3x, ey = a.p2y - p3y, l23 = std::sqrt(ex * ex + ey * ey);
    const double gx = p3x - a.p1x, gy = p3y - a.p1y, l31 = std::sqrt(gx * gx + gy * gy);
    const double la = a.l12, inv_la = a.inv_l12;
    const double squares = fm::sum_squared_sides(la, l23, l31);
    const double longest = fm::longest_side(la, l23, l31);
    const Paper9Layout::Centroid c(a, p3x, p3y);
    const double l2331 = l23 * l31, sl = squares * longest;
    const double inv = 1.0 / (l2331 * c.l123 * sl);
    const double inv23 = l31 * c.l123 * sl * inv, inv31 = l23 * c.l123 * sl * inv;
    f[2] = fm::side_along(ex, ey, a.n2x, a.n2y) * inv23;
    f[3] = fm::side_along(gx, gy, n3x, n3y) * inv31;
    c.terms(a, n3x, n3y, l2331 * sl * inv, f + 4);
    f[7] = fm::side_across(ex, ey, a.n2x, a.n2y) * inv23;
    f[8] = fm::side_across(gx, gy, n3x, n3y) * inv31;
    const double ax = a.p2x - a.p1x, ay = a.p2y - a.p1y;
    const double ux = ax * inv_la, uy = ay * inv_la;
    f[9] = fm::support_normal_along_axis(ux, uy, n3x, n3y);
    f[10] = fm::support_normal_across_axis(ux, uy, n3x, n3y);
    f[11] = fm::support_offset(ux, uy, gx, gy) * inv_la;
    f[12] = fm::support_position(ux, uy, gx, gy) * inv_la;
    const double inv_sl = l2331 * c.l123 * inv;  // 1 / (squares * longest)
    f[13] = fm::triangle_area2(ax, ay, gx, gy) * (longest * inv_sl);
    f[14] = fm::shortest_side(la, l23, l31) * (squares * inv_sl);
  }
};

// Every feature of a layout is either fixed by the finger pair or varies with the support.
template <class L>
constexpr bool covers_all_features() {
  std::array<int, L::kN> seen{};
  for (int i : L::kPair) ++seen[static_cast<std::size_t>(i)];
  for (int i : L::kVar) ++seen[static_cast<std::size_t>(i)];
  for (int n : seen)
    if (n != 1) return false;
  return true;
}
static_assert(covers_all_features<Paper9Layout>() && covers_all_features<ExtLayout<false>>() &&
              covers_all_features<ExtLayout<true>>());

// One grasp's features the way the fast path computes them, in grasp_features order.
template <class L>
std::vector<double> layout_features(const Grasp3& g) {
  const FingerPair fp = finger_pair(g.p[0], g.n[0], g.p[1], g.n[1]);
  double xp[L::kP], xv[L::kV];
  L::pair(fp, xp);
  L::var(fp, g.p[2].x, g.p[2].y, g.n[2].x, g.n[2].y, xv);
  std::vector<double> f(static_cast<std::size_t>(L::kN));
  for (int i = 0; i < L::kP; ++i) f[static_cast<std::size_t>(L::kPair[static_cast<std::size_t>(i)])] = xp[i];
  for (int k = 0; k < L::kV; ++k) f[static_cast<std::size_t>(L::kVar[k])] = xv[k];
  return f;
}

// A poly2 model's quadratic form x^T A x + b.x + c regrouped for a layout:
// the part fixed by the finger pair (once per run of triples with the same
// pair, as the enumerator emits them) and the part that varies with the
// support contact, evaluated straight-line over a chunk of triples. Everything
// is forced inline into SvmRanker::score_fast, so that it is compiled for each
// of that function's instruction-set clones.
template <class L>
class FastQuadratic {
 public:
  static constexpr int kV = L::kV, kP = L::kP;

  explicit FastQuadratic(const SvmModel::QuadraticForm& q) {
    JIG_ASSERT(q.d == static_cast<std::size_t>(L::kN), "svm ranker: quadratic form of the wrong size (bug)");
    const auto A = [&](int i, int j) { return q.a[static_cast<std::size_t>(i * L::kN + j)]; };
    for (int k = 0; k < kV; ++k) {
      bv_[k] = q.b[static_cast<std::size_t>(L::kVar[k])];
      for (int j = 0; j < kP; ++j) avp_[k][j] = 2 * A(L::kVar[k], L::kPair[j]);
    }
    int w = 0;
    for (int k = 0; k < kV; ++k)
      for (int l = k; l < kV; ++l) avv_[w++] = (k == l ? 1.0 : 2.0) * A(L::kVar[k], L::kVar[l]);
    for (int i = 0; i < kP; ++i) {
      bp_[i] = q.b[static_cast<std::size_t>(L::kPair[i])];
      for (int j = 0; j < kP; ++j) app_[i][j] = A(L::kPair[i], L::kPair[j]);
    }
    c_ = q.c;
  }

  // Decision values of the `n` <= kChunk triples (f1, f2, s_q) with support samples given as arrays.
  static constexpr std::size_t kChunk = 64;
  [[gnu::always_inline]] void decisions(const FingerPair& a, std::size_t n, const double* sx, const double* sy,
                                        const double* snx, const double* sny, double* dec) const {
    double xp[kP];
    L::pair(a, xp);
    double cp = c_;
    for (int i = 0; i < kP; ++i) {
      cp += bp_[i] * xp[i];
      for (int j = 0; j < kP; ++j) cp += app_[i][j] * xp[i] * xp[j];
    }
    double w[kV];
    for (int k = 0; k < kV; ++k) {
      w[k] = bv_[k];
      for (int j = 0; j < kP; ++j) w[k] += avp_[k][j] * xp[j];
    }
    double f[kV][kChunk];
    for (std::size_t q = 0; q < n; ++q) {
      double x[kV];
      L::var(a, sx[q], sy[q], snx[q], sny[q], x);
      for (int k = 0; k < kV; ++k) f[k][q] = x[k];
    }
    // cp + sum_k x_k (w_k + sum_{l >= k} avv_kl x_l), straight-line per triple (the loop over q vectorises).
    for (std::size_t q = 0; q < n; ++q) {
      double x[kV];
      for (int k = 0; k < kV; ++k) x[k] = f[k][q];
      dec[q] = cp + quad(x, w, std::make_index_sequence<kV>{});
    }
  }

 private:
  static constexpr std::size_t row_start(std::size_t r) { return r * kV - r * (r - 1) / 2; }  // in avv_
  // Row R of the packed upper triangle: sum_{l >= R} avv_Rl x_l (unrolled at compile time).
  template <std::size_t R, std::size_t... J>
  [[gnu::always_inline]] double row(const double* x, std::index_sequence<J...>) const {
    return ((avv_[row_start(R) + J] * x[R + J]) + ...);
  }
  template <std::size_t... K>
  [[gnu::always_inline]] double quad(const double* x, const double* w, std::index_sequence<K...>) const {
    return ((x[K] * (w[K] + row<K>(x, std::make_index_sequence<kV - K>{}))) + ...);
  }

  double bv_[kV]{}, avp_[kV][kP]{}, avv_[kV * (kV + 1) / 2]{};
  double bp_[kP]{}, app_[kP][kP]{}, c_ = 0;
};

// P(good) of every triple. A poly2 model on "paper9", "ext" or "ext2" takes the fast
// path (FastQuadratic): features come straight from the samples (no Grasp3, no
// allocation per triple). Other models: features per triple, then the model.
// Equal to SvmModel::probability(problem.grasp(...)) up to rounding (tested).
class SvmRanker final : public Ranker {
 public:
  SvmRanker(SvmModel m, std::string path) : model_(std::move(m)), path_(std::move(path)) {
    if (model_.has_probability()) platt_ = model_.platt();
    const SvmModel::QuadraticForm* q = model_.quadratic_form();
    const std::string& set = model_.feature_set();
    if (q == nullptr) {
      // rbf: the fitted quadratic (SvmModel::surrogate_form) on the poly2 fast path is the pre-filter.
      const SvmModel::QuadraticForm& s = model_.surrogate_form();
      if (set == "paper9") s_paper9_.emplace(s);
      if (set == "ext") s_ext_.emplace(s);
      if (set == "ext2") s_ext2_.emplace(s);
      return;
    }
    if (set == "paper9") paper9_.emplace(*q);
    if (set == "ext") ext_.emplace(*q);
    if (set == "ext2") ext2_.emplace(*q);
  }

  std::vector<double> score(const GraspProblem& p, Role role, std::span<const Triple> t) const override {
    if (paper9_) return score_fast(*paper9_, p, role, t);
    if (ext_) return score_fast(*ext_, p, role, t);
    if (ext2_) return score_fast(*ext2_, p, role, t);
    if (model_.kernel() == "rbf") return score_rbf(p, role, t);
    std::vector<Grasp3> g;
    g.reserve(t.size());
    for (const Triple& x : t) g.push_back(p.grasp(role, x));
    return model_.probabilities(g);
  }
  // rbf models only (a poly2 model's own fast path costs as little as a
  // surrogate would): the fitted quadratic's decision, times -A of Platt so
  // that it increases with P(good); -inf where the features are not finite.
  // ~30 ns a triple against ~1.2 us for the RBF sum (bench_speed).
  std::vector<double> surrogate(const GraspProblem& p, Role role, std::span<const Triple> t) const override {
    if (s_paper9_) return score_fast<true>(*s_paper9_, p, role, t);
    if (s_ext_) return score_fast<true>(*s_ext_, p, role, t);
    if (s_ext2_) return score_fast<true>(*s_ext2_, p, role, t);
    return {};
  }
  std::string name() const override { return "svm:" + path_; }

 private:
  // The AVX-512 (8 doubles a vector) or AVX2 (4) clone picked at load time where the CPU
  // has it, else SSE2. (An AVX2+FMA "arch=haswell" clone measured slower here.)
  // kSurrogate: the oriented decision values (see surrogate()) instead of P(good).
  template <bool kSurrogate = false, class L>
  JIG_TARGET_CLONES std::vector<double> score_fast(const FastQuadratic<L>& form,
                                                                                  const GraspProblem& p, Role role,
                                                                                  std::span<const Triple> t) const {
    constexpr std::size_t kChunk = FastQuadratic<L>::kChunk;
    const auto& H = p.samples(GraspProblem::held_object(role));
    const auto& S = p.samples(GraspProblem::supported_object(role));
    std::vector<double> out(t.size());
    // The support samples as arrays (contiguous loads in the gather below).
    const std::size_t ns = S.size();
    std::array<std::vector<double>, 4> soa;
    for (auto& v : soa) v.resize(ns);
    for (std::size_t k = 0; k < ns; ++k)
      soa[0][k] = S[k].point.x, soa[1][k] = S[k].point.y, soa[2][k] = S[k].normal_in.x, soa[3][k] = S[k].normal_in.y;
    double sx[kChunk], sy[kChunk], snx[kChunk], sny[kChunk], dec[kChunk];
    std::size_t i = 0;
    while (i < t.size()) {
      const std::uint32_t f1 = t[i].f1, f2 = t[i].f2;
      const ContactSample& a = H.at(f1);
      const ContactSample& b = H.at(f2);
      const FingerPair fp = finger_pair(a.point, a.normal_in, b.point, b.normal_in);
      // The run of triples with this finger pair, in chunks.
      std::size_t end = i;
      while (end < t.size() && end - i < kChunk && t[end].f1 == f1 && t[end].f2 == f2) ++end;
      const std::size_t n = end - i;
      for (std::size_t q = 0; q < n; ++q) {
        const std::uint32_t k = t[i + q].s;
        JIG_ASSERT(k < ns, "svm ranker: support sample index out of range (bug)");
        sx[q] = soa[0][k], sy[q] = soa[1][k], snx[q] = soa[2][k], sny[q] = soa[3][k];
      }
      form.decisions(fp, n, sx, sy, snx, sny, dec);
      // Platt (SvmModel::platt), clamped like libsvm; Eigen's vectorised exp.
      double sum = 0;
      for (std::size_t q = 0; q < n; ++q) sum += dec[q];
      const bool finite = fp.l12 > 0 && std::isfinite(sum);
      const auto m = static_cast<Eigen::Index>(n);
      const Eigen::Map<const Eigen::ArrayXd> d(dec, m);
      if constexpr (kSurrogate) {
        Eigen::Map<Eigen::ArrayXd>(out.data() + i, m) = -platt_.a * d;
        if (!finite)
          for (std::size_t q = 0; q < n; ++q)
            if (!std::isfinite(out[i + q]) || !(fp.l12 > 0)) out[i + q] = -std::numeric_limits<double>::infinity();
        i = end;
        continue;
      }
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

  // rbf: grasp_features of each triple, then SvmModel::decisions_of_features
  // (each triple's value independent of the batch it is scored in, so that
  // RankedOrder's blocks and the full scoring agree exactly) and Platt.
  std::vector<double> score_rbf(const GraspProblem& p, Role role, std::span<const Triple> t) const {
    const std::size_t d = feature_count(model_.feature_set());
    std::vector<double> rows;
    rows.reserve(t.size() * d);
    for (const Triple& x : t) {
      const std::vector<double> f = grasp_features(p.grasp(role, x), model_.feature_set());
      rows.insert(rows.end(), f.begin(), f.end());
    }
    std::vector<double> out(t.size());
    model_.decisions_of_features(rows, out);
    for (double& v : out) v = model_.probability_of_decision(v);
    return out;
  }

  SvmModel model_;
  std::string path_;
  std::optional<FastQuadratic<Paper9Layout>> paper9_;
  std::optional<FastQuadratic<ExtLayout<false>>> ext_;
  std::optional<FastQuadratic<ExtLayout<true>>> ext2_;
  std::optional<FastQuadratic<Paper9Layout>> s_paper9_;  // rbf: the surrogate's
  std::optional<FastQuadratic<ExtLayout<false>>> s_ext_;
  std::optional<FastQuadratic<ExtLayout<true>>> s_ext2_;
  SvmModel::Platt platt_;
};

// SplitMix64 of (seed, role, triple): a reproducible uniform score.
class RandomRanker final : public Ranker {
 public:
  explicit RandomRanker(std::uint64_t seed) : seed_(seed) {}
  std::vector<double> score(const GraspProblem&, Role role, std::span<const Triple> t) const override {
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

namespace {
// "x comes after y" in rank order (a max-heap's comparator): lower score, or
// an equal score and a larger index.
bool ranks_after(const RankedOrder::Item& x, const RankedOrder::Item& y) {
  return x.score != y.score ? x.score < y.score : x.index > y.index;
}
}  // namespace

std::vector<double> Ranker::surrogate(const GraspProblem&, Role, std::span<const Triple>) const { return {}; }

RankedOrder::RankedOrder(const Ranker& ranker, const GraspProblem& problem, Role role, std::span<const Triple> triples,
                         RankOptions options)
    : ranker_(&ranker), problem_(&problem), role_(role), triples_(triples), block_size_(options.block) {
  const std::size_t n = triples.size();
  std::vector<double> s;
  if (block_size_ > 0 && block_size_ < n) s = ranker.surrogate(problem, role, triples);
  lazy_ = !s.empty();
  if (!lazy_) {
    s = ranker.score(problem, role, triples);
    JIG_ASSERT(s.size() == n, "ranker: one score per triple (bug)");
    scored_ = n;
  }
  JIG_ASSERT(s.size() == n, "ranker: one surrogate value per triple (bug)");
  heap_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    JIG_ASSERT(!std::isnan(s[i]), "ranker: NaN score (bug)");
    heap_[i] = Item{i, s[i]};
  }
  std::make_heap(heap_.begin(), heap_.end(), ranks_after);
}

// The surrogate's next block_size_ best, scored, sorted with the best last.
void RankedOrder::fill_block() {
  const std::size_t k = std::min(block_size_, heap_.size());
  std::vector<Triple> t(k);
  block_.resize(k);
  for (std::size_t j = 0; j < k; ++j) {
    std::pop_heap(heap_.begin(), heap_.end(), ranks_after);
    block_[j] = heap_.back();
    heap_.pop_back();
    t[j] = triples_[block_[j].index];
  }
  const std::vector<double> s = ranker_->score(*problem_, role_, t);
  JIG_ASSERT(s.size() == k, "ranker: one score per triple (bug)");
  scored_ += k;
  for (std::size_t j = 0; j < k; ++j) {
    JIG_ASSERT(!std::isnan(s[j]), "ranker: NaN score (bug)");
    block_[j].score = s[j];
  }
  std::sort(block_.begin(), block_.end(), ranks_after);  // "comes after" first: the best is last
}

std::optional<RankedOrder::Item> RankedOrder::next() {
  if (lazy_) {
    if (block_.empty() && !heap_.empty()) fill_block();
    if (block_.empty()) return std::nullopt;
    const Item it = block_.back();
    block_.pop_back();
    return it;
  }
  if (heap_.empty()) return std::nullopt;
  std::pop_heap(heap_.begin(), heap_.end(), ranks_after);
  const Item it = heap_.back();
  heap_.pop_back();
  return it;
}

std::vector<std::size_t> rank_order_brute(std::span<const double> scores) {
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return scores[x] > scores[y]; });
  return order;
}

std::vector<std::size_t> rank_order_blocks_brute(std::span<const double> scores, std::span<const double> surrogate,
                                                 std::size_t block) {
  JIG_ASSERT(scores.size() == surrogate.size(), "rank_order_blocks_brute: one surrogate value per score");
  if (block == 0 || block >= scores.size()) return rank_order_brute(scores);
  std::vector<std::size_t> order = rank_order_brute(surrogate);
  for (std::size_t b = 0; b < order.size(); b += block) {
    const auto first = order.begin() + static_cast<std::ptrdiff_t>(b);
    const auto last = order.begin() + static_cast<std::ptrdiff_t>(std::min(order.size(), b + block));
    std::sort(first, last, [&](std::size_t x, std::size_t y) { return scores[x] != scores[y] ? scores[x] > scores[y] : x < y; });
  }
  return order;
}

namespace detail {
std::vector<double> fast_path_features(const Grasp3& g, const std::string& set) {
  if (set == "paper9") return layout_features<Paper9Layout>(g);
  if (set == "ext") return layout_features<ExtLayout<false>>(g);
  if (set == "ext2") return layout_features<ExtLayout<true>>(g);
  throw InputError(fmt::format("svm ranker: no fast path for feature set \"{}\"", set));
}
}  // namespace detail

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
