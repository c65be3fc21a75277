#pragma once
// The learned grasp ranker (issue 4): libsvm C-SVC with an RBF or a
// degree-2 polynomial kernel on scaled grasp features, C and gamma chosen by
// grid search with an inner stratified cross-validation on the training data
// only, Platt probability outputs, and stratified k-fold cross-validation.
// A degree-2 polynomial model collapses to one quadratic form in the
// features (QuadraticForm), the fast path of ranking. No libsvm in this header.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "jig/grasp/labels.hpp"

namespace jig::grasp {

// The largest |number| a model file may hold (SvmModel::parse): C, gamma, scales,
// coefficients, support vectors, rho, Platt's A and B.
inline constexpr double kMaxModelMagnitude = 1e12;

struct TrainOptions {
  std::string features = "paper9";              // feature set (features.hpp)
  std::string kernel = "rbf";                   // "rbf": exp(-gamma |x-y|^2); "poly2": (gamma x.y + 1)^2
  std::vector<double> c_grid = {1, 10, 100, 1000};
  std::vector<double> gamma_grid = {0.1, 0.5, 2, 8};  // rbf, on features scaled to [-1, 1]
  // poly2: gamma x.y with x.y up to d (9 or 20) on scaled features; larger values
  // make libsvm's solver crawl (badly conditioned kernel matrix).
  std::vector<double> poly_gamma_grid = {0.02, 0.1, 0.5};
  int inner_folds = 3;                          // grid search CV (inside the training data)
  bool probability = true;                      // fit Platt scaling (needed by probability())
  std::uint64_t seed = 1;                       // fold assignment
};

class SvmModel {
 public:
  // Grid search (inner stratified CV on `data` only), then a fit on all of
  // `data` with the best (C, gamma). Throws InputError when `data` lacks one
  // of the classes or has fewer than 2 * inner_folds rows, or the feature set is unknown.
  static SvmModel train(const std::vector<LabelledGrasp>& data, const TrainOptions& options);
  // A fit with given C and gamma (no search).
  static SvmModel fit(const std::vector<LabelledGrasp>& data, const std::string& features, double c, double gamma,
                      bool probability, const std::string& kernel = "rbf");

  SvmModel(SvmModel&&) noexcept;
  SvmModel& operator=(SvmModel&&) noexcept;
  ~SvmModel();

  int predict(const Grasp3& g) const;             // 1 good, -1 bad
  double decision(const Grasp3& g) const;         // signed decision value (> 0: good)
  // P(good) from Platt scaling. Precondition: trained with probability (else throws InputError).
  double probability(const Grasp3& g) const;
  // P(good) of many grasps at once (Eigen batches; equal to probability() up to
  // rounding, ~1e-12). Same precondition.
  std::vector<double> probabilities(std::span<const Grasp3> grasps) const;
  bool has_probability() const;
  // P(good) of a decision value oriented like decision() (Platt; same precondition).
  double probability_of_decision(double good_decision) const;
  const std::string& feature_set() const;
  const std::string& kernel() const;  // "rbf" or "poly2"
  double c() const;
  double gamma() const;
  std::size_t support_vectors() const;

  // Decision of a raw (unscaled) feature vector of the model's set, oriented
  // like decision(): the fast path (the quadratic form for poly2, the sum over
  // support vectors for rbf). Throws InputError for a wrong length, naming both counts.
  double decision_of_features(std::span<const double> features) const;
  // The decisions of n raw feature rows at once (`rows`: n x d, row-major;
  // `out`: n values, oriented like decision()). Each row is computed on its own
  // (the same value whatever the batch around it, unlike probabilities()'s
  // matrix products): rbf, the sum over the support vectors with direct
  // differences, vectorised across the support vectors (AVX-512/AVX2 clones
  // where the CPU has them); poly2, the quadratic form. Equal to
  // decision_of_features() up to rounding. Throws InputError when rows.size()
  // is not out.size() * d.
  void decisions_of_features(std::span<const double> rows, std::span<double> out) const;
  // The reference: libsvm's own svm_predict_values on this model's support
  // vectors, coefficients and rho (oriented like decision()). Same throw.
  double libsvm_decision_of_features(std::span<const double> features) const;

  // A poly2 model as f^T A f + b.f + c on the RAW features f (scaling folded
  // in), equal to decision_of_features() up to rounding. Empty for rbf.
  struct QuadraticForm {
    std::size_t d = 0;
    std::vector<double> a;  // d x d, row-major, symmetric
    std::vector<double> b;  // d
    double c = 0;
  };
  const QuadraticForm* quadratic_form() const;  // nullptr for rbf
  // A quadratic form on the raw features (oriented like decision()) whose order
  // approximates the decision's: poly2, the exact form (*quadratic_form());
  // rbf, a least-squares fit made when the model is built or loaded, through
  // the decision values at the support vectors and seeded copies of them moved
  // by up to half the kernel's width (deterministic for a model). The rbf
  // ranker's pre-filter (RankedOrder); no bound on its error is claimed.
  const QuadraticForm& surrogate_form() const;
  // Platt scaling on decision(): P(good) = clamp(1 / (1 + exp(a g + b)), 1e-7, 1 - 1e-7)
  // for a decision value g (what probability_of_decision computes). Precondition: has_probability().
  struct Platt {
    double a = 0, b = 0;
  };
  Platt platt() const;

  // Model file (JSON): feature set, scaling (per-feature min/max of the
  // training data), kernel, C, gamma, the libsvm model (SVs, coefficients,
  // rho, Platt A/B). `jig-svm/1`: kernel "rbf" (written for rbf models, as
  // before); `jig-svm/2`: as /1 plus kernel "poly" with "degree": 2 and
  // "coef0" (written for poly2 models). Both are read. Saving is atomic;
  // loading validates every field and throws InputError naming the file and field.
  void save(const std::filesystem::path& path) const;
  std::string to_json() const;
  static SvmModel load(const std::filesystem::path& path);
  static SvmModel parse(const std::string& text, const std::string& source);

  struct Impl;  // opaque

 private:
  explicit SvmModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct MeanStd {
  double mean = 0, std = 0;  // std: sample standard deviation over folds (n - 1)
};
struct FoldResult {
  double accuracy = 0, precision = 0, recall = 0;  // precision/recall of the "good" class
  double c = 0, gamma = 0;                         // chosen inside the fold
  std::size_t test_size = 0;
};
struct CvResult {
  int folds = 0;
  MeanStd accuracy, precision, recall;
  std::vector<FoldResult> per_fold;
};

// Stratified k-fold CV: each outer fold trains with SvmModel::train (grid
// search inside the training part only) and tests on the held-out part.
// `progress(done, total)` is called after each fold. Throws InputError when a
// class has fewer than `folds` rows or folds < 2.
CvResult cross_validate(const std::vector<LabelledGrasp>& data, int folds, const TrainOptions& options,
                        const std::function<void(int, int)>& progress = {});

// Stratified fold index (0..folds-1) of every row: each class shuffled with
// `seed`, then dealt round-robin.
std::vector<int> stratified_folds(const std::vector<LabelledGrasp>& data, int folds, std::uint64_t seed);

}  // namespace jig::grasp
