// libsvm C-SVC (RBF or degree-2 polynomial) on scaled grasp features; grid
// search inside training folds; Platt probabilities; stratified k-fold
// cross-validation; jig-svm/1 and /2 model files (our own JSON, so every field
// is validated on load and libsvm's file parser never sees user input).
// A poly2 model is evaluated as one quadratic form (exact algebra of the
// kernel sum, checked against libsvm's svm_predict_values).
#include "jig/grasp/svm.hpp"

#include <fmt/core.h>
#include <svm.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <memory>

#include "jig/core/assert.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/json_fields.hpp"
#include "target_clones.hpp"

namespace jig::grasp {

constexpr double kPolyCoef0 = 1.0;  // poly2: (gamma x.y + 1)^2

struct SvmModel::Impl {
  std::string features;
  std::string kernel = "rbf";  // "rbf" or "poly2"
  std::vector<double> lo, hi;  // scaling: x -> 2 (x - lo) / (hi - lo) - 1 (0 when hi == lo)
  double c = 1, gamma = 1, coef0 = kPolyCoef0;
  int label0 = 1;              // the class with positive decision values
  double rho = 0;
  std::vector<std::vector<double>> sv;  // scaled support vectors
  std::vector<double> coef;
  bool has_prob = false;
  double prob_a = 0, prob_b = 0;
  // Batch evaluation (Eigen): SVs as rows, their squared norms, coefficients.
  Eigen::MatrixXd sv_mat;
  Eigen::VectorXd sv_norm2, coef_vec;
  std::vector<double> sv_t;  // rbf: the support vectors by feature (d x l, row-major): sv_t[i * l + k] = sv[k][i]
  // poly2: the kernel sum as x^T qs_a x + qs_b.x + qs_c on SCALED features
  // (label0-oriented, rho included), and on RAW features oriented to "good".
  Eigen::MatrixXd qs_a;
  Eigen::VectorXd qs_b;
  double qs_c = 0;
  QuadraticForm raw;
  QuadraticForm surrogate;  // finalize_surrogate
  bool poly() const { return kernel == "poly2"; }

  // Sum_k a_k (g x.s_k + r)^2 - rho = g^2 x^T (Sum a_k s_k s_k^T) x + 2 g r (Sum a_k s_k).x + r^2 Sum a_k - rho.
  void finalize_kernel() {
    if (!poly()) return;
    const auto d = static_cast<Eigen::Index>(sv.empty() ? 0 : sv.front().size());
    qs_a = Eigen::MatrixXd::Zero(d, d);
    qs_b = Eigen::VectorXd::Zero(d);
    double sum_a = 0;
    for (std::size_t k = 0; k < sv.size(); ++k) {
      const Eigen::Map<const Eigen::VectorXd> s(sv[k].data(), d);
      qs_a.noalias() += coef[k] * (s * s.transpose());
      qs_b += coef[k] * s;
      sum_a += coef[k];
    }
    qs_a *= gamma * gamma;
    qs_b *= 2 * gamma * coef0;
    qs_c = coef0 * coef0 * sum_a - rho;
  }
  // After the scaling is known: a form x^T qa x + qb.x + qc on SCALED features
  // (label0-oriented) as f^T A f + b.f + c on RAW features oriented to "good",
  // with x = D f + e (D = 2 / (hi - lo), e = -2 lo / (hi - lo) - 1; 0 when hi == lo).
  QuadraticForm to_raw(const Eigen::MatrixXd& qa, const Eigen::VectorXd& qb, double qc) const {
    const auto d = static_cast<Eigen::Index>(lo.size());
    Eigen::VectorXd D(d), e(d);
    for (Eigen::Index i = 0; i < d; ++i) {
      const auto u = static_cast<std::size_t>(i);
      D(i) = hi[u] > lo[u] ? 2 / (hi[u] - lo[u]) : 0.0;
      e(i) = hi[u] > lo[u] ? -2 * lo[u] / (hi[u] - lo[u]) - 1 : 0.0;
    }
    const double sign = label0 == 1 ? 1.0 : -1.0;
    const Eigen::MatrixXd A = sign * (D.asDiagonal() * qa * D.asDiagonal());
    const Eigen::VectorXd Ae = qa * e;
    const Eigen::VectorXd b = sign * D.cwiseProduct(2 * Ae + qb);
    const double c0 = sign * (e.dot(Ae) + qb.dot(e) + qc);
    QuadraticForm out;
    out.d = static_cast<std::size_t>(d);
    out.a.resize(out.d * out.d);
    out.b.resize(out.d);
    for (Eigen::Index i = 0; i < d; ++i) {
      out.b[static_cast<std::size_t>(i)] = b(i);
      for (Eigen::Index j = 0; j < d; ++j) out.a[static_cast<std::size_t>(i * d + j)] = A(i, j);
    }
    out.c = c0;
    return out;
  }
  void finalize_raw() {
    raw = QuadraticForm{};
    if (poly()) raw = to_raw(qs_a, qs_b, qs_c);
  }
  // rbf: the weighted least-squares quadratic in the scaled features through
  // the decision values at the support vectors and at kSurrogateJitter seeded
  // copies of each, moved by up to kSurrogateReach / sqrt(gamma) per
  // coordinate (the kernel's width), so that the fit sees the function around
  // the support vectors, where the features of grasps lie. Each point weighs
  // exp(kSurrogateWeight * its good-oriented decision), so the fit follows the
  // top of the function, the part RankedOrder's blocks need (unweighted, the
  // first grasp was the exact first in 21% of the roles at block 64; weighted,
  // 63%: the tuning of bench/results/speed_rbf.txt, done on the same
  // regression and real sets it reports, so not a held-out figure). It only
  // orders candidates for the pre-filter, so it needs no accuracy promise.
  // Normal equations (55 unknowns for paper9) with a tiny ridge for rank safety.
  static constexpr int kSurrogateJitter = 8;
  static constexpr double kSurrogateReach = 0.5;
  static constexpr double kSurrogateWeight = 4;
  static constexpr double kSurrogateWeightCap = 50;  // decision values beyond it weigh as it (no overflow)
  static constexpr double kSurrogateRidge = 1e-9;
  void finalize_surrogate() {
    if (poly() || sv.empty()) {
      surrogate = raw;
      return;
    }
    const std::size_t d = lo.size();
    const std::size_t nb = 1 + d + d * (d + 1) / 2;  // 1, x_i, x_i x_j (i <= j)
    Eigen::MatrixXd ata = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(nb), static_cast<Eigen::Index>(nb));
    Eigen::VectorXd aty = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nb));
    Eigen::VectorXd phi(static_cast<Eigen::Index>(nb));
    std::mt19937_64 rng(0x5eed5u);
    const double reach = kSurrogateReach / std::sqrt(gamma);
    std::vector<double> x(d);
    for (const auto& s : sv)
      for (int j = 0; j <= kSurrogateJitter; ++j) {
        for (std::size_t i = 0; i < d; ++i) {
          // Uniform in [-reach, reach] from the raw 64 bits (std::mt19937_64 is the same everywhere; the distributions are not).
          const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
          x[i] = s[i] + (j == 0 ? 0.0 : reach * (2 * u - 1));
        }
        Eigen::Index w = 0;
        phi(w++) = 1;
        for (std::size_t i = 0; i < d; ++i) phi(w++) = x[i];
        for (std::size_t i = 0; i < d; ++i)
          for (std::size_t k = i; k < d; ++k) phi(w++) = x[i] * x[k];
        const double yv = decision_scaled(x);
        const double wt = std::exp(kSurrogateWeight * std::min(label0 == 1 ? yv : -yv, kSurrogateWeightCap));
        ata.selfadjointView<Eigen::Lower>().rankUpdate(phi, wt);
        aty += wt * yv * phi;
      }
    ata = ata.selfadjointView<Eigen::Lower>();
    ata.diagonal().array() += kSurrogateRidge * std::max(1.0, ata.diagonal().maxCoeff());
    const Eigen::VectorXd coef_q = ata.ldlt().solve(aty);
    Eigen::MatrixXd qa = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(d));
    Eigen::VectorXd qb(static_cast<Eigen::Index>(d));
    Eigen::Index w = 0;
    const double qc = coef_q(w++);
    for (std::size_t i = 0; i < d; ++i) qb(static_cast<Eigen::Index>(i)) = coef_q(w++);
    for (std::size_t i = 0; i < d; ++i)
      for (std::size_t k = i; k < d; ++k) {
        const double v = coef_q(w++);
        const auto ii = static_cast<Eigen::Index>(i), kk = static_cast<Eigen::Index>(k);
        if (i == k) qa(ii, ii) = v;
        else qa(ii, kk) = qa(kk, ii) = v / 2;
      }
    surrogate = to_raw(qa, qb, qc);
  }
  double raw_decision(std::span<const double> f) const {  // good-oriented
    const std::size_t d = raw.d;
    double s = raw.c;
    for (std::size_t i = 0; i < d; ++i) {
      double r = raw.b[i];
      for (std::size_t j = 0; j < d; ++j) r += raw.a[i * d + j] * f[j];
      s += r * f[i];
    }
    return s;
  }
  void finalize() {
    finalize_kernel();
    finalize_raw();
    finalize_surrogate();
    const auto l = static_cast<Eigen::Index>(sv.size()), d = static_cast<Eigen::Index>(lo.size());
    sv_mat.resize(l, d);
    for (Eigen::Index k = 0; k < l; ++k)
      for (Eigen::Index i = 0; i < d; ++i) sv_mat(k, i) = sv[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
    sv_norm2 = sv_mat.rowwise().squaredNorm();
    coef_vec = Eigen::Map<const Eigen::VectorXd>(coef.data(), l);
    sv_t.assign(static_cast<std::size_t>(l * d), 0.0);
    for (std::size_t k = 0; k < sv.size(); ++k)
      for (std::size_t i = 0; i < lo.size(); ++i) sv_t[i * sv.size() + k] = sv[k][i];
  }
  double p_good(double dec) const {
    // libsvm's sigmoid_predict: P(label0) = 1 / (1 + exp(A dec + B)), clipped like its coupling step.
    const double fApB = dec * prob_a + prob_b;
    double p0 = fApB >= 0 ? std::exp(-fApB) / (1.0 + std::exp(-fApB)) : 1.0 / (1 + std::exp(fApB));
    p0 = std::clamp(p0, 1e-7, 1 - 1e-7);
    return label0 == 1 ? p0 : 1 - p0;
  }

  std::vector<double> scaled(const Grasp3& g) const {
    std::vector<double> x = grasp_features(g, features);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = hi[i] > lo[i] ? 2 * (x[i] - lo[i]) / (hi[i] - lo[i]) - 1 : 0.0;
    return x;
  }
  double decision_scaled(const std::vector<double>& x) const {
    if (poly()) {
      const Eigen::Map<const Eigen::VectorXd> v(x.data(), static_cast<Eigen::Index>(x.size()));
      return v.dot(qs_a * v) + qs_b.dot(v) + qs_c;
    }
    double s = 0;
    for (std::size_t k = 0; k < sv.size(); ++k) {
      double d2 = 0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double d = x[i] - sv[k][i];
        d2 += d * d;
      }
      s += coef[k] * std::exp(-gamma * d2);
    }
    return s - rho;  // > 0: label0
  }
  // Decision value oriented so that > 0 means "good" (label 1).
  double good_decision(const Grasp3& g) const {
    const double d = decision_scaled(scaled(g));
    return label0 == 1 ? d : -d;
  }
};

namespace {
void quiet(const char*) {}

void check_kernel(const std::string& k) {
  if (k != "rbf" && k != "poly2") throw InputError(fmt::format("unknown kernel \"{}\" (known: rbf, poly2)", k));
}

// Sum of |a_k K(x, s_k)| + |rho|: the size of the terms the decision adds up
// (what rounding differences between evaluation orders scale with).
double term_scale(const SvmModel::Impl& m, const std::vector<double>& x) {
  double s = std::abs(m.rho);
  for (std::size_t k = 0; k < m.sv.size(); ++k) {
    double dot = 0, d2 = 0;
    for (std::size_t i = 0; i < x.size(); ++i) dot += x[i] * m.sv[k][i], d2 += (x[i] - m.sv[k][i]) * (x[i] - m.sv[k][i]);
    const double kv = m.poly() ? (m.gamma * dot + m.coef0) * (m.gamma * dot + m.coef0) : std::exp(-m.gamma * d2);
    s += std::abs(m.coef[k] * kv);
  }
  return s;
}

// A model from svm_train, owned: svm_free_and_destroy_model on every path out.
struct LibsvmModelDeleter {
  void operator()(svm_model* m) const noexcept { svm_free_and_destroy_model(&m); }
};
using LibsvmModel = std::unique_ptr<svm_model, LibsvmModelDeleter>;

// A libsvm problem whose node rows and pointer arrays are owned by the vectors
// (svm_problem itself only points into them; libsvm never frees it).
struct Problem {
  std::vector<std::vector<svm_node>> nodes;
  std::vector<svm_node*> x;
  std::vector<double> y;
  svm_problem prob{};
};

// Feature matrix (unscaled) of the rows.
std::vector<std::vector<double>> feature_rows(const std::vector<LabelledGrasp>& data, const std::string& set) {
  std::vector<std::vector<double>> f;
  f.reserve(data.size());
  for (const auto& r : data) f.push_back(grasp_features(r.grasp, set));
  return f;
}

void make_problem(Problem& p, const std::vector<std::vector<double>>& scaled, const std::vector<int>& labels,
                  const std::vector<std::size_t>& rows) {
  p.nodes.clear();
  p.nodes.reserve(rows.size());
  for (std::size_t r : rows) {
    std::vector<svm_node> n;
    for (std::size_t i = 0; i < scaled[r].size(); ++i) n.push_back(svm_node{static_cast<int>(i) + 1, scaled[r][i]});
    n.push_back(svm_node{-1, 0});
    p.nodes.push_back(std::move(n));
    p.y.push_back(labels[r]);
  }
  for (auto& n : p.nodes) p.x.push_back(n.data());
  p.prob.l = static_cast<int>(rows.size());
  p.prob.y = p.y.data();
  p.prob.x = p.x.data();
}

svm_parameter params(double c, double gamma, bool probability, const std::string& kernel) {
  svm_parameter prm{};
  prm.svm_type = C_SVC;
  prm.kernel_type = kernel == "poly2" ? POLY : RBF;
  prm.degree = 2;
  prm.coef0 = kPolyCoef0;
  prm.gamma = gamma;
  prm.C = c;
  prm.cache_size = 200;
  prm.eps = 1e-3;
  prm.shrinking = 1;
  prm.probability = probability ? 1 : 0;
  return prm;
}

// Scaling from the given rows only (training data).
void fit_scaling(const std::vector<std::vector<double>>& f, const std::vector<std::size_t>& rows, std::vector<double>& lo,
                 std::vector<double>& hi) {
  const std::size_t d = f.front().size();
  lo.assign(d, INFINITY);
  hi.assign(d, -INFINITY);
  for (std::size_t r : rows)
    for (std::size_t i = 0; i < d; ++i) lo[i] = std::min(lo[i], f[r][i]), hi[i] = std::max(hi[i], f[r][i]);
}

std::vector<std::vector<double>> apply_scaling(const std::vector<std::vector<double>>& f, const std::vector<double>& lo,
                                               const std::vector<double>& hi) {
  auto out = f;
  for (auto& x : out)
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = hi[i] > lo[i] ? 2 * (x[i] - lo[i]) / (hi[i] - lo[i]) - 1 : 0.0;
  return out;
}

// Trains libsvm on `rows` of the scaled matrix; returns our model.
std::unique_ptr<SvmModel::Impl> train_rows(const std::vector<std::vector<double>>& scaled, const std::vector<int>& labels,
                                           const std::vector<std::size_t>& rows, double c, double gamma,
                                           bool probability, std::uint64_t seed, const std::string& kernel) {
  svm_set_print_string_function(&quiet);
  Problem p;
  make_problem(p, scaled, labels, rows);
  const svm_parameter prm = params(c, gamma, probability, kernel);
  if (const char* err = svm_check_parameter(&p.prob, &prm)) throw InputError(fmt::format("libsvm: {} (C = {}, gamma = {})", err, c, gamma));
  std::srand(static_cast<unsigned>(seed));  // libsvm's probability CV shuffles with rand()
  const LibsvmModel m(svm_train(&p.prob, &prm));
  JIG_ASSERT(m != nullptr, "libsvm: svm_train returned no model (bug)");
  auto impl = std::make_unique<SvmModel::Impl>();
  impl->kernel = kernel;
  impl->c = c;
  impl->gamma = gamma;
  if (m->nr_class != 2) throw InputError(fmt::format("training data must hold both labels (1 and -1), got {} class(es)", m->nr_class));
  impl->label0 = m->label[0];
  impl->rho = m->rho[0];
  const std::size_t d = scaled.front().size();
  for (int k = 0; k < m->l; ++k) {
    std::vector<double> v(d, 0.0);
    for (const svm_node* n = m->SV[k]; n->index != -1; ++n) v[static_cast<std::size_t>(n->index - 1)] = n->value;
    impl->sv.push_back(std::move(v));
    impl->coef.push_back(m->sv_coef[0][k]);
  }
  impl->has_prob = probability && m->probA && m->probB;
  if (impl->has_prob) impl->prob_a = m->probA[0], impl->prob_b = m->probB[0];
  impl->finalize_kernel();
  // Self-check: our decision function equals libsvm's on a few training rows.
  for (std::size_t k = 0; JIG_ASSERTIONS && k < std::min<std::size_t>(rows.size(), 5); ++k) {
    double dec = 0;
    svm_predict_values(m.get(), p.x[k], &dec);
    const double ours = impl->decision_scaled(scaled[rows[k]]);
    JIG_ASSERT(std::abs(dec - ours) <= 1e-9 * (1 + term_scale(*impl, scaled[rows[k]])),
               "svm: our decision function differs from libsvm's (bug)");
    (void)ours;
  }
  return impl;
}

std::vector<int> folds_of(const std::vector<int>& labels, const std::vector<std::size_t>& rows, int k, std::uint64_t seed) {
  std::vector<std::size_t> pos, neg;
  for (std::size_t i = 0; i < rows.size(); ++i) (labels[rows[i]] == 1 ? pos : neg).push_back(i);
  std::mt19937_64 rng(seed);
  std::shuffle(pos.begin(), pos.end(), rng);
  std::shuffle(neg.begin(), neg.end(), rng);
  std::vector<int> fold(rows.size());
  for (std::size_t i = 0; i < pos.size(); ++i) fold[pos[i]] = static_cast<int>(i % k);
  for (std::size_t i = 0; i < neg.size(); ++i) fold[neg[i]] = static_cast<int>((i + pos.size()) % k);
  return fold;
}

void check_classes(const std::vector<int>& labels, const std::vector<std::size_t>& rows, std::size_t min_each,
                   const std::string& what) {
  std::size_t pos = 0, neg = 0;
  for (std::size_t r : rows) (labels[r] == 1 ? pos : neg)++;
  if (pos < min_each || neg < min_each)
    throw InputError(fmt::format("{}: need at least {} good and {} bad labels, got {} good and {} bad", what, min_each,
                                 min_each, pos, neg));
}

// Grid search with an inner stratified CV on `rows`, then the final fit on all of `rows`.
std::unique_ptr<SvmModel::Impl> train_impl(const std::vector<std::vector<double>>& f, const std::vector<int>& labels,
                                           const std::vector<std::size_t>& rows, const TrainOptions& o) {
  if (o.inner_folds < 2) throw InputError(fmt::format("inner folds must be >= 2 (got {})", o.inner_folds));
  check_kernel(o.kernel);
  const std::vector<double>& gamma_grid = o.kernel == "poly2" ? o.poly_gamma_grid : o.gamma_grid;
  if (o.c_grid.empty() || gamma_grid.empty()) throw InputError("empty C or gamma grid");
  check_classes(labels, rows, static_cast<std::size_t>(o.inner_folds), "training data");
  std::vector<double> lo, hi;
  fit_scaling(f, rows, lo, hi);
  const auto scaled = apply_scaling(f, lo, hi);
  double best_c = o.c_grid.front(), best_g = gamma_grid.front();
  if (o.c_grid.size() * gamma_grid.size() > 1) {
    const auto fold = folds_of(labels, rows, o.inner_folds, o.seed + 17);
    double best = -1;
    for (double c : o.c_grid)
      for (double g : gamma_grid) {
        std::size_t correct = 0;
        for (int k = 0; k < o.inner_folds; ++k) {
          std::vector<std::size_t> tr, te;
          for (std::size_t i = 0; i < rows.size(); ++i) (fold[i] == k ? te : tr).push_back(rows[i]);
          // Scaling inside the inner fold too (no leakage of the held-out part).
          std::vector<double> ilo, ihi;
          fit_scaling(f, tr, ilo, ihi);
          const auto iscaled = apply_scaling(f, ilo, ihi);
          const auto m = train_rows(iscaled, labels, tr, c, g, false, o.seed, o.kernel);
          for (std::size_t r : te) correct += ((m->decision_scaled(iscaled[r]) > 0 ? m->label0 : -m->label0) == labels[r]);
        }
        const double acc = static_cast<double>(correct) / static_cast<double>(rows.size());
        if (acc > best) best = acc, best_c = c, best_g = g;
      }
  }
  auto impl = train_rows(scaled, labels, rows, best_c, best_g, o.probability, o.seed, o.kernel);
  impl->lo = lo;
  impl->hi = hi;
  return impl;
}

double sample_std(const std::vector<double>& v, double mean) {
  if (v.size() < 2) return 0;
  double s = 0;
  for (double x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}
}  // namespace

SvmModel::SvmModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SvmModel::SvmModel(SvmModel&&) noexcept = default;
SvmModel& SvmModel::operator=(SvmModel&&) noexcept = default;
SvmModel::~SvmModel() = default;

SvmModel SvmModel::train(const std::vector<LabelledGrasp>& data, const TrainOptions& o) {
  (void)feature_count(o.features);
  const auto f = feature_rows(data, o.features);
  std::vector<int> labels;
  for (const auto& r : data) labels.push_back(r.label);
  std::vector<std::size_t> rows(data.size());
  std::iota(rows.begin(), rows.end(), 0);
  auto impl = train_impl(f, labels, rows, o);
  impl->features = o.features;
  impl->finalize();
  return SvmModel(std::move(impl));
}

SvmModel SvmModel::fit(const std::vector<LabelledGrasp>& data, const std::string& features, double c, double gamma,
                       bool probability, const std::string& kernel) {
  TrainOptions o;
  o.features = features;
  o.kernel = kernel;
  o.c_grid = {c};
  o.gamma_grid = {gamma};
  o.poly_gamma_grid = {gamma};
  o.probability = probability;
  return train(data, o);
}

int SvmModel::predict(const Grasp3& g) const { return impl_->good_decision(g) > 0 ? 1 : -1; }
double SvmModel::decision(const Grasp3& g) const { return impl_->good_decision(g); }
double SvmModel::probability(const Grasp3& g) const {
  if (!impl_->has_prob) throw InputError("svm model has no probability estimates (retrain with probability)");
  return impl_->p_good(impl_->decision_scaled(impl_->scaled(g)));
}

std::vector<double> SvmModel::probabilities(std::span<const Grasp3> grasps) const {
  if (!impl_->has_prob) throw InputError("svm model has no probability estimates (retrain with probability)");
  const Impl& m = *impl_;
  const auto d = static_cast<Eigen::Index>(m.lo.size());
  std::vector<double> out;
  out.reserve(grasps.size());
  if (m.poly()) {
    for (const Grasp3& g : grasps) out.push_back(probability_of_decision(m.raw_decision(grasp_features(g, m.features))));
    return out;
  }
  constexpr std::size_t kBatch = 256;
  Eigen::MatrixXd x(static_cast<Eigen::Index>(kBatch), d);
  for (std::size_t b = 0; b < grasps.size(); b += kBatch) {
    const std::size_t n = std::min(kBatch, grasps.size() - b);
    for (std::size_t r = 0; r < n; ++r) {
      const auto f = m.scaled(grasps[b + r]);
      for (Eigen::Index i = 0; i < d; ++i) x(static_cast<Eigen::Index>(r), i) = f[static_cast<std::size_t>(i)];
    }
    const auto xb = x.topRows(static_cast<Eigen::Index>(n));
    // |x - sv|^2 = |x|^2 + |sv|^2 - 2 x.sv, then the kernel and the decision values.
    Eigen::MatrixXd d2 = -2.0 * (xb * m.sv_mat.transpose());
    d2.colwise() += xb.rowwise().squaredNorm();
    d2.rowwise() += m.sv_norm2.transpose();
    const Eigen::VectorXd dec = (-m.gamma * d2.array().max(0.0)).exp().matrix() * m.coef_vec;
    for (std::size_t r = 0; r < n; ++r) out.push_back(m.p_good(dec(static_cast<Eigen::Index>(r)) - m.rho));
  }
  return out;
}
bool SvmModel::has_probability() const { return impl_->has_prob; }
double SvmModel::probability_of_decision(double good_decision) const {
  if (!impl_->has_prob) throw InputError("svm model has no probability estimates (retrain with probability)");
  return impl_->p_good(impl_->label0 == 1 ? good_decision : -good_decision);
}
const std::string& SvmModel::kernel() const { return impl_->kernel; }
SvmModel::Platt SvmModel::platt() const {
  if (!impl_->has_prob) throw InputError("svm model has no probability estimates (retrain with probability)");
  // label0 = 1: P(good) = p0(g); label0 = -1: 1 - p0(-g) = 1 / (1 + exp(A g - B)).
  return Platt{impl_->prob_a, impl_->label0 == 1 ? impl_->prob_b : -impl_->prob_b};
}
const SvmModel::QuadraticForm* SvmModel::quadratic_form() const { return impl_->poly() ? &impl_->raw : nullptr; }
const SvmModel::QuadraticForm& SvmModel::surrogate_form() const { return impl_->surrogate; }

double SvmModel::decision_of_features(std::span<const double> f) const {
  const Impl& m = *impl_;
  if (f.size() != m.lo.size())
    throw InputError(fmt::format("svm: {} features given, the model has {}", f.size(), m.lo.size()));
  if (m.poly()) return m.raw_decision(f);
  std::vector<double> x(f.begin(), f.end());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = m.hi[i] > m.lo[i] ? 2 * (x[i] - m.lo[i]) / (m.hi[i] - m.lo[i]) - 1 : 0.0;
  const double dec = m.decision_scaled(x);
  return m.label0 == 1 ? dec : -dec;
}

namespace {
// The rbf decision sum - rho (label0-oriented) of each scaled row x (n x d):
// squared distances to all l support vectors accumulated feature by feature
// (the loop over support vectors vectorises at the clone's width), then
// Eigen's exp and the dot with the coefficients, row by row.
JIG_TARGET_CLONES void rbf_rows(const SvmModel::Impl& m, const double* x,
                                                                             std::size_t n, double* out) {
  const std::size_t l = m.sv.size(), d = m.lo.size();
  std::vector<double> d2(l);
  for (std::size_t r = 0; r < n; ++r) {
    const double* xr = x + r * d;
    std::fill(d2.begin(), d2.end(), 0.0);
    for (std::size_t i = 0; i < d; ++i) {
      const double xi = xr[i];
      const double* s = m.sv_t.data() + i * l;
      for (std::size_t k = 0; k < l; ++k) d2[k] += (xi - s[k]) * (xi - s[k]);
    }
    const Eigen::Map<const Eigen::ArrayXd> a(d2.data(), static_cast<Eigen::Index>(l));
    out[r] = (-m.gamma * a).exp().matrix().dot(m.coef_vec) - m.rho;
  }
}
}  // namespace

void SvmModel::decisions_of_features(std::span<const double> rows, std::span<double> out) const {
  const Impl& m = *impl_;
  const std::size_t d = m.lo.size(), n = out.size();
  if (rows.size() != n * d)
    throw InputError(fmt::format("svm: {} feature values given for {} rows of {}", rows.size(), n, d));
  if (m.poly()) {
    for (std::size_t r = 0; r < n; ++r) out[r] = m.raw_decision(rows.subspan(r * d, d));
    return;
  }
  std::vector<double> x(rows.begin(), rows.end());
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t i = 0; i < d; ++i) {
      double& v = x[r * d + i];
      v = m.hi[i] > m.lo[i] ? 2 * (v - m.lo[i]) / (m.hi[i] - m.lo[i]) - 1 : 0.0;
    }
  rbf_rows(m, x.data(), n, out.data());
  if (m.label0 != 1)
    for (double& v : out) v = -v;
}

double SvmModel::libsvm_decision_of_features(std::span<const double> f) const {
  const Impl& m = *impl_;
  if (f.size() != m.lo.size())
    throw InputError(fmt::format("svm: {} features given, the model has {}", f.size(), m.lo.size()));
  // libsvm's model struct filled from ours (dense nodes), then its own predictor.
  auto nodes_of = [](const std::vector<double>& v) {
    std::vector<svm_node> n;
    for (std::size_t i = 0; i < v.size(); ++i) n.push_back(svm_node{static_cast<int>(i) + 1, v[i]});
    n.push_back(svm_node{-1, 0});
    return n;
  };
  std::vector<std::vector<svm_node>> sv_nodes;
  std::vector<svm_node*> sv_ptr;
  for (const auto& s : m.sv) sv_nodes.push_back(nodes_of(s));
  for (auto& n : sv_nodes) sv_ptr.push_back(n.data());
  std::vector<double> coef = m.coef;
  double* coef_rows[1] = {coef.data()};
  double rho = m.rho;
  int label[2] = {m.label0, -m.label0};
  int nsv[2] = {static_cast<int>(m.sv.size()), 0};  // 2 classes: one coefficient row covers all SVs
  svm_model model{};
  model.param = params(m.c, m.gamma, false, m.kernel);
  model.param.coef0 = m.coef0;
  model.nr_class = 2;
  model.l = static_cast<int>(m.sv.size());
  model.SV = sv_ptr.data();
  model.sv_coef = coef_rows;
  model.rho = &rho;
  model.label = label;
  model.nSV = nsv;
  model.free_sv = 0;
  std::vector<double> x(f.begin(), f.end());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = m.hi[i] > m.lo[i] ? 2 * (x[i] - m.lo[i]) / (m.hi[i] - m.lo[i]) - 1 : 0.0;
  const auto xn = nodes_of(x);
  double dec = 0;
  svm_predict_values(&model, xn.data(), &dec);
  return m.label0 == 1 ? dec : -dec;
}
const std::string& SvmModel::feature_set() const { return impl_->features; }
double SvmModel::c() const { return impl_->c; }
double SvmModel::gamma() const { return impl_->gamma; }
std::size_t SvmModel::support_vectors() const { return impl_->sv.size(); }

std::string SvmModel::to_json() const {
  const Impl& m = *impl_;
  nlohmann::json j{{"format", m.poly() ? "jig-svm/2" : "jig-svm/1"},
                   {"features", m.features},
                   {"kernel", m.poly() ? "poly" : "rbf"},
                   {"C", m.c},                {"gamma", m.gamma},       {"scale_min", m.lo},
                   {"scale_max", m.hi},       {"label0", m.label0},     {"rho", m.rho},
                   {"coef", m.coef},          {"sv", m.sv}};
  if (m.poly()) j["degree"] = 2, j["coef0"] = m.coef0;
  if (m.has_prob) j["probability"] = {{"A", m.prob_a}, {"B", m.prob_b}};
  return j.dump() + "\n";
}

void SvmModel::save(const std::filesystem::path& path) const { write_file_atomic(path, to_json()); }

SvmModel SvmModel::parse(const std::string& text, const std::string& source) {
  const json::Json doc = json::parse(text, source);
  const json::Field root(doc, source);
  root.require_object();
  const std::string format = root["format"].string();
  if (format != "jig-svm/1" && format != "jig-svm/2")
    root["format"].fail(fmt::format("expected \"jig-svm/1\" or \"jig-svm/2\", got \"{}\"", format));
  auto m = std::make_unique<Impl>();
  // Every number of a model within +-kMaxModelMagnitude (larger ones only overflow the decision value).
  auto num = [&](const json::Field& f) {
    const double x = f.number();
    if (!(std::abs(x) <= kMaxModelMagnitude))
      f.fail(fmt::format("{} is beyond +-{:g} (kMaxModelMagnitude)", x, kMaxModelMagnitude));
    return x;
  };
  m->features = root["features"].string();
  std::size_t d = 0;
  try {
    d = feature_count(m->features);
  } catch (const InputError& e) {
    root["features"].fail(e.what());
  }
  const std::string kernel = root["kernel"].string();
  if (format == "jig-svm/1" && kernel != "rbf") root["kernel"].fail("jig-svm/1 has only \"rbf\"");
  if (kernel != "rbf" && kernel != "poly") root["kernel"].fail(fmt::format("expected \"rbf\" or \"poly\", got \"{}\"", kernel));
  if (kernel == "poly") {
    m->kernel = "poly2";
    if (root["degree"].number() != 2) root["degree"].fail("only degree 2 is supported");
    m->coef0 = num(root["coef0"]);
  }
  m->c = root["C"].positive_number();
  m->gamma = root["gamma"].positive_number();
  (void)num(root["C"]), (void)num(root["gamma"]);
  auto vec = [&](const json::Field& f, std::size_t n) {
    if (f.array_size() != n) f.fail(fmt::format("expected {} numbers, got {}", n, f.array_size()));
    std::vector<double> v;
    for (std::size_t i = 0; i < n; ++i) v.push_back(num(f[i]));
    return v;
  };
  m->lo = vec(root["scale_min"], d);
  m->hi = vec(root["scale_max"], d);
  for (std::size_t i = 0; i < d; ++i)
    if (m->lo[i] > m->hi[i]) root["scale_max"][i].fail("scale_max below scale_min");
  const double l0 = root["label0"].number();
  if (l0 != 1 && l0 != -1) root["label0"].fail("must be 1 or -1");
  m->label0 = static_cast<int>(l0);
  m->rho = num(root["rho"]);
  const json::Field sv = root["sv"];
  const std::size_t l = sv.array_size();
  if (l == 0) sv.fail("no support vectors");
  m->coef = vec(root["coef"], l);
  for (std::size_t k = 0; k < l; ++k) m->sv.push_back(vec(sv[k], d));
  if (root.has("probability")) {
    const json::Field p = root["probability"];
    m->has_prob = true;
    m->prob_a = num(p["A"]);
    m->prob_b = num(p["B"]);
  }
  m->finalize();
  return SvmModel(std::move(m));
}

SvmModel SvmModel::load(const std::filesystem::path& path) { return parse(read_file(path), path.string()); }

std::vector<int> stratified_folds(const std::vector<LabelledGrasp>& data, int folds, std::uint64_t seed) {
  std::vector<int> labels;
  for (const auto& r : data) labels.push_back(r.label);
  std::vector<std::size_t> rows(data.size());
  std::iota(rows.begin(), rows.end(), 0);
  return folds_of(labels, rows, folds, seed);
}

CvResult cross_validate(const std::vector<LabelledGrasp>& data, int folds, const TrainOptions& o,
                        const std::function<void(int, int)>& progress) {
  if (folds < 2) throw InputError(fmt::format("folds must be >= 2 (got {})", folds));
  (void)feature_count(o.features);
  std::vector<int> labels;
  for (const auto& r : data) labels.push_back(r.label);
  std::vector<std::size_t> all(data.size());
  std::iota(all.begin(), all.end(), 0);
  check_classes(labels, all, static_cast<std::size_t>(folds), "cross-validation");
  const auto f = feature_rows(data, o.features);
  const auto fold = folds_of(labels, all, folds, o.seed);
  CvResult res;
  res.folds = folds;
  TrainOptions inner = o;
  inner.probability = false;  // labels only are scored
  std::vector<double> acc, prec, rec;
  for (int k = 0; k < folds; ++k) {
    std::vector<std::size_t> tr, te;
    for (std::size_t i = 0; i < all.size(); ++i) (fold[i] == k ? te : tr).push_back(i);
    const auto m = train_impl(f, labels, tr, inner);
    const auto scaled = apply_scaling(f, m->lo, m->hi);
    std::size_t tp = 0, fp = 0, tn = 0, fn = 0;
    for (std::size_t r : te) {
      const int pred = (m->decision_scaled(scaled[r]) > 0) ? m->label0 : -m->label0;
      if (pred == 1) (labels[r] == 1 ? tp : fp)++;
      else (labels[r] == -1 ? tn : fn)++;
    }
    FoldResult fr;
    fr.test_size = te.size();
    fr.accuracy = static_cast<double>(tp + tn) / static_cast<double>(te.size());
    fr.precision = tp + fp > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fp) : 0.0;
    fr.recall = tp + fn > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fn) : 0.0;
    fr.c = m->c;
    fr.gamma = m->gamma;
    res.per_fold.push_back(fr);
    acc.push_back(fr.accuracy);
    prec.push_back(fr.precision);
    rec.push_back(fr.recall);
    if (progress) progress(k + 1, folds);
  }
  auto ms = [](const std::vector<double>& v) {
    const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    return MeanStd{mean, sample_std(v, mean)};
  };
  res.accuracy = ms(acc);
  res.precision = ms(prec);
  res.recall = ms(rec);
  return res;
}

}  // namespace jig::grasp
