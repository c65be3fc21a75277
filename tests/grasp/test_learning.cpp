// Issue 4: labels CSV, the SVM (train/predict, save/load, CV), rankers, and
// the labelling of scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <fstream>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <numeric>
#include <random>

#include <fmt/core.h>

#include "helpers.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/grasp/closure.hpp"
#include "jig/corpus/outlines.hpp"
#include "jig/grasp/labelling.hpp"
#include "jig/grasp/ranker.hpp"
#include "jig/grasp/svm.hpp"
#include "ranker_fast.hpp"  // internal (grasp/src): the fast path's features

namespace jig::grasp {
namespace {

Vec2d unit_at(double a) { return {std::cos(a), std::sin(a)}; }

// Random grasps labelled by whether the finger normals oppose (n1.n2 < -0.3
// good, > 0.3 bad; in between dropped): separable in the paper's feature 1.
std::vector<LabelledGrasp> toy_set(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<LabelledGrasp> out;
  while (static_cast<int>(out.size()) < n) {
    LabelledGrasp r;
    for (int k = 0; k < 3; ++k) {
      r.grasp.p[k] = {100 * u(rng), 100 * u(rng)};
      r.grasp.n[k] = unit_at(2 * std::numbers::pi * u(rng));
    }
    const double d = r.grasp.n[0].dot(r.grasp.n[1]);
    if (std::abs(d) < 0.3) continue;
    r.label = d < 0 ? 1 : -1;
    out.push_back(r);
  }
  return out;
}

std::filesystem::path tmp(const std::string& name) { return std::filesystem::path(JIG_TEST_TMP) / name; }

// ---- CSV ---------------------------------------------------------------------
TEST(GraspLabels, RoundTripIsExact) {
  const auto rows = toy_set(50, 1);
  const auto back = parse_labels(labels_to_csv(rows), "mem.csv");
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].label, rows[i].label);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(back[i].grasp.p[k], rows[i].grasp.p[k]);
      EXPECT_EQ(back[i].grasp.n[k], rows[i].grasp.n[k]);
    }
  }
  write_labels(tmp("labels_rt.csv"), rows);
  EXPECT_EQ(read_labels(tmp("labels_rt.csv")).size(), rows.size());
}

TEST(GraspLabels, MalformedRowsNameTheLine) {
  const std::string h = std::string(kLabelsHeader) + "\n";
  const std::string good = "0,0,0,1,0,10,0,-1,5,5,-1,0,1\n";
  auto msg = [](const std::string& text) {
    return test::error_of<InputError>([&] { (void)parse_labels(text, "l.csv"); });
  };
  EXPECT_NE(msg("").find("l.csv: empty file"), std::string::npos);
  EXPECT_NE(msg(h).find("l.csv: no labelled grasps"), std::string::npos);
  EXPECT_NE(msg("a,b,c\n" + good).find("l.csv:1: expected the header"), std::string::npos);
  EXPECT_NE(msg(h + good + "0,0,0,1,0,10,0,-1,5,5,-1,0\n").find("l.csv:3: expected 13 fields, got 12"), std::string::npos);
  EXPECT_NE(msg(h + good + "\n0,0,0,1,0,x,0,-1,5,5,-1,0,1\n").find("l.csv:4: column p2y is not a finite number: \"x\""),
            std::string::npos);
  EXPECT_NE(msg(h + "0,0,0,1,0,10,0,-1,5,5,-1,nan,1\n").find("l.csv:2: column n3y is not a finite number"), std::string::npos);
  EXPECT_NE(msg(h + "0,0,0,1,0,10,0,-1,5,5,-1,0,0\n").find("l.csv:2: label must be 1 or -1, got \"0\""), std::string::npos);
  EXPECT_NE(msg(h + "0,0,0,2,0,10,0,-1,5,5,-1,0,1\n").find("l.csv:2: n1 = (0, 2) is not a unit vector"), std::string::npos);
  EXPECT_NE(msg(h + "0,0,0,1,0,0,0,-1,5,5,-1,0,1\n").find("l.csv:2: points p1 and p2 coincide"), std::string::npos);
  // CRLF and blank lines are fine.
  EXPECT_EQ(parse_labels(std::string(kLabelsHeader) + "\r\n\r\n" + "0,0,0,1,0,10,0,-1,5,5,-1,0,-1\r\n", "l.csv").size(), 1u);
  EXPECT_NE(test::error_of<InputError>([] { (void)read_labels(tmp("does_not_exist.csv")); }).find("does_not_exist.csv"),
            std::string::npos);
}

// ---- SVM ---------------------------------------------------------------------
TEST(GraspSvm, TrainPredictRoundTripAndSaveLoadIdentical) {
  const auto train = toy_set(300, 2), test_rows = toy_set(200, 3);
  TrainOptions o;
  o.c_grid = {1, 100};
  o.gamma_grid = {0.5, 2};
  const SvmModel m = SvmModel::train(train, o);
  int correct = 0;
  for (const auto& r : test_rows) correct += m.predict(r.grasp) == r.label;
  EXPECT_GE(correct, 196) << "held-out accuracy on a separable toy set";
  ASSERT_TRUE(m.has_probability());
  m.save(tmp("toy.model"));
  const SvmModel l = SvmModel::load(tmp("toy.model"));
  EXPECT_EQ(l.feature_set(), m.feature_set());
  EXPECT_EQ(l.c(), m.c());
  EXPECT_EQ(l.gamma(), m.gamma());
  for (const auto& r : test_rows) {
    EXPECT_EQ(l.predict(r.grasp), m.predict(r.grasp));
    EXPECT_EQ(l.decision(r.grasp), m.decision(r.grasp));  // bit-identical
    EXPECT_EQ(l.probability(r.grasp), m.probability(r.grasp));
    // Probability follows the decision value's side.
    EXPECT_EQ(m.probability(r.grasp) > 0.5, m.decision(r.grasp) > 0) << m.decision(r.grasp);
  }
}

TEST(GraspSvm, CrossValidationOnASeparableToySetReaches100) {
  const auto data = toy_set(400, 4);
  TrainOptions o;
  o.c_grid = {10, 1000};
  o.gamma_grid = {0.5};
  int calls = 0;
  const CvResult cv = cross_validate(data, 5, o, [&](int done, int total) {
    ++calls;
    EXPECT_EQ(total, 5);
    EXPECT_EQ(done, calls);
  });
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(cv.folds, 5);
  EXPECT_DOUBLE_EQ(cv.accuracy.mean, 1.0);
  EXPECT_DOUBLE_EQ(cv.precision.mean, 1.0);
  EXPECT_DOUBLE_EQ(cv.recall.mean, 1.0);
  EXPECT_EQ(cv.accuracy.std, 0.0);
}

TEST(GraspSvm, RandomLabelsGiveChanceAccuracy) {
  // The same toy set with labels shuffled: CV must not find signal (guards leakage).
  auto data = toy_set(400, 5);
  std::mt19937_64 rng(9);
  for (auto& r : data) r.label = (rng() & 1) ? 1 : -1;
  TrainOptions o;
  o.c_grid = {1, 100};
  o.gamma_grid = {0.5, 4};
  const CvResult cv = cross_validate(data, 5, o);
  EXPECT_LT(cv.accuracy.mean, 0.62);
  EXPECT_GT(cv.accuracy.mean, 0.38);
}

TEST(GraspSvm, StratifiedFoldsKeepTheClassRatio) {
  auto data = toy_set(200, 6);
  const auto folds = stratified_folds(data, 10, 1);
  std::array<int, 10> pos{}, all{};
  int total_pos = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    all[folds[i]]++;
    pos[folds[i]] += data[i].label == 1;
    total_pos += data[i].label == 1;
  }
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(all[k], 20, 1);
    EXPECT_NEAR(pos[k], total_pos / 10.0, 1.0);
  }
}

TEST(GraspSvm, BadTrainingDataAndModelFilesAreClearErrors) {
  auto one_class = toy_set(40, 7);
  for (auto& r : one_class) r.label = 1;
  std::string msg = test::error_of<InputError>([&] { (void)SvmModel::train(one_class, TrainOptions{}); });
  EXPECT_NE(msg.find("need at least 3 good and 3 bad labels, got 40 good and 0 bad"), std::string::npos) << msg;
  msg = test::error_of<InputError>([&] { (void)cross_validate(toy_set(8, 8), 10, TrainOptions{}); });
  EXPECT_NE(msg.find("cross-validation: need at least 10"), std::string::npos) << msg;
  TrainOptions bad;
  bad.features = "nine";
  msg = test::error_of<InputError>([&] { (void)SvmModel::train(toy_set(40, 9), bad); });
  EXPECT_NE(msg.find("unknown feature set \"nine\""), std::string::npos) << msg;

  const SvmModel m = SvmModel::fit(toy_set(60, 10), "paper9", 10, 0.5, true);
  const std::string good = m.to_json();
  auto model_msg = [](const std::string& text) {
    return test::error_of<InputError>([&] { (void)SvmModel::parse(text, "m.model"); });
  };
  EXPECT_NE(model_msg("").find("m.model"), std::string::npos);
  EXPECT_NE(model_msg("{not json").find("m.model: not JSON"), std::string::npos);
  EXPECT_NE(model_msg("[1,2]").find("m.model"), std::string::npos);
  std::string wrong = good;
  wrong.replace(wrong.find("jig-svm/1"), 9, "jig-svm/9");
  EXPECT_NE(model_msg(wrong).find("expected \"jig-svm/1\""), std::string::npos) << model_msg(wrong);
  auto j = nlohmann::json::parse(good);
  j["scale_min"].erase(0);
  EXPECT_NE(model_msg(j.dump()).find("scale_min: expected 9 numbers, got 8"), std::string::npos) << model_msg(j.dump());
  j = nlohmann::json::parse(good);
  j["sv"][0][3] = "x";
  EXPECT_NE(model_msg(j.dump()).find("sv[0][3]"), std::string::npos) << model_msg(j.dump());
  j = nlohmann::json::parse(good);
  j.erase("rho");
  EXPECT_NE(model_msg(j.dump()).find("rho"), std::string::npos) << model_msg(j.dump());
  j = nlohmann::json::parse(good);
  j["gamma"] = -1;
  EXPECT_NE(model_msg(j.dump()).find("gamma"), std::string::npos) << model_msg(j.dump());
  j = nlohmann::json::parse(good);
  j["coef"] = nlohmann::json::array();
  EXPECT_NE(model_msg(j.dump()).find("coef: expected"), std::string::npos) << model_msg(j.dump());
  // Truncated file.
  EXPECT_NE(model_msg(good.substr(0, good.size() / 2)).find("m.model: not JSON"), std::string::npos);
}

// ---- poly2: the quadratic form against libsvm's own predictor ------------------
// Labels of the pen/cap and screwdriver scenes (real grasp geometry).
std::vector<LabelledGrasp> scene_labels(int per_scene) {
  std::vector<LabelledGrasp> all;
  for (const char* f : {"pen_cap.json", "screwdriver_sheath.json"}) {
    LabelOptions o;
    o.per_scene = per_scene;
    const auto rows = label_scene(read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / f), o);
    all.insert(all.end(), rows.begin(), rows.end());
  }
  return all;
}

TEST(GraspSvm, FastDecisionEqualsLibsvmPredictOnRandomFeatureVectors) {
  const auto data = scene_labels(150);
  for (const std::string set : {"paper9", "ext"})
    for (const std::string kernel : {"poly2", "rbf"}) {
      const SvmModel m = SvmModel::fit(data, set, 100, 0.5, true, kernel);
      EXPECT_EQ(m.kernel(), kernel);
      EXPECT_EQ(m.quadratic_form() != nullptr, kernel == "poly2");
      std::mt19937_64 rng(77);
      std::uniform_real_distribution<double> u(-1.5, 1.5);
      const std::size_t d = feature_count(set);
      int disagree = 0;
      double worst = 0;
      for (int k = 0; k < 4000; ++k) {
        // Half: raw features of random grasps (seeded), half: uniform vectors beyond the training range.
        std::vector<double> f;
        if (k % 2 == 0) {
          Grasp3 g;
          for (int c = 0; c < 3; ++c) g.p[c] = {100 * u(rng), 100 * u(rng)}, g.n[c] = unit_at(std::numbers::pi * u(rng));
          f = grasp_features(g, set);
        } else {
          for (std::size_t i = 0; i < d; ++i) f.push_back(u(rng));
        }
        const double ref = m.libsvm_decision_of_features(f), fast = m.decision_of_features(f);
        worst = std::max(worst, std::abs(ref - fast) / (1 + std::abs(ref)));
        disagree += (ref > 0) != (fast > 0) && std::abs(ref) > 1e-9;
      }
      EXPECT_LT(worst, 1e-9) << set << " " << kernel;
      EXPECT_EQ(disagree, 0) << set << " " << kernel;
      // decision(g) is the same function of the grasp.
      for (std::size_t r = 0; r < data.size(); r += 13)
        EXPECT_NEAR(m.decision(data[r].grasp), m.libsvm_decision_of_features(grasp_features(data[r].grasp, set)),
                    1e-9 * (1 + std::abs(m.decision(data[r].grasp))));
      const std::string msg = test::error_of<InputError>([&] { (void)m.decision_of_features(std::vector<double>(d + 1, 0.0)); });
      EXPECT_NE(msg.find(fmt::format("{} features given, the model has {}", d + 1, d)), std::string::npos) << msg;
    }
}

// decisions_of_features on 2,000 seeded rows (feature vectors around the
// training data and far outside it), rbf and poly2: libsvm's own predictor per
// row within 1e-9 of the term scale, and each row's value the same whatever
// the batch it is in (alone, in the whole, in a shuffled block of 37); a
// wrong number of values names the counts.
TEST(GraspSvm, BatchDecisionsEqualLibsvmAndDoNotDependOnTheBatch) {
  const auto data = scene_labels(60);
  for (const char* kernel : {"rbf", "poly2"}) {
    const SvmModel m = SvmModel::fit(data, "paper9", 10, std::string(kernel) == "rbf" ? 2.0 : 0.1, true, kernel);
    std::mt19937_64 rng(77);
    const std::size_t n = 2000, d = 9;
    std::vector<double> rows(n * d);
    for (std::size_t r = 0; r < n; ++r) {
      const auto f = grasp_features(data[r % data.size()].grasp, "paper9");
      const double spread = r % 4 == 0 ? 3.0 : 0.2;
      for (std::size_t i = 0; i < d; ++i)
        rows[r * d + i] = f[i] + spread * (static_cast<double>(rng() % 2001) / 1000.0 - 1.0);
    }
    std::vector<double> all(n);
    m.decisions_of_features(rows, all);
    for (std::size_t r = 0; r < n; ++r) {
      const std::span<const double> f(rows.data() + r * d, d);
      const double ref = m.libsvm_decision_of_features(f);
      ASSERT_NEAR(all[r], ref, 1e-9 * std::max(1.0, std::abs(ref))) << kernel << " row " << r;
      double one = 0;
      m.decisions_of_features(f, std::span<double>(&one, 1));
      ASSERT_EQ(one, all[r]) << kernel << " row " << r;
    }
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<double> block(37 * d), out(37);
    for (std::size_t k = 0; k < 37; ++k)
      std::copy_n(rows.begin() + static_cast<std::ptrdiff_t>(perm[k] * d), d, block.begin() + static_cast<std::ptrdiff_t>(k * d));
    m.decisions_of_features(block, out);
    for (std::size_t k = 0; k < 37; ++k) ASSERT_EQ(out[k], all[perm[k]]) << kernel;
    std::vector<double> two(2);
    const std::string e = test::error_of<InputError>([&] { m.decisions_of_features(std::span<const double>(rows.data(), 10), two); });
    EXPECT_NE(e.find("10 feature values given for 2 rows of 9"), std::string::npos) << e;
  }
}

TEST(GraspSvm, Poly2SaveLoadRoundTripAndFormatErrors) {
  const auto data = scene_labels(100);
  const SvmModel m = SvmModel::fit(data, "paper9", 10, 0.5, true, "poly2");
  m.save(tmp("poly.model"));
  const auto j = nlohmann::json::parse(read_file(tmp("poly.model")));
  EXPECT_EQ(j["format"], "jig-svm/2");
  EXPECT_EQ(j["kernel"], "poly");
  EXPECT_EQ(j["degree"], 2);
  const SvmModel l = SvmModel::load(tmp("poly.model"));
  EXPECT_EQ(l.kernel(), "poly2");
  EXPECT_EQ(l.support_vectors(), m.support_vectors());
  for (const auto& r : data) {
    EXPECT_EQ(l.decision(r.grasp), m.decision(r.grasp));  // bit-identical
    EXPECT_EQ(l.probability(r.grasp), m.probability(r.grasp));
  }
  // Platt's P(good) rises with the decision value (its 0.5 point need not be at 0).
  std::vector<std::pair<double, double>> dp;
  for (const auto& r : data) dp.emplace_back(m.decision(r.grasp), m.probability(r.grasp));
  std::sort(dp.begin(), dp.end());
  for (std::size_t i = 1; i < dp.size(); ++i) EXPECT_LE(dp[i - 1].second, dp[i].second + 1e-15);
  EXPECT_LT(dp.front().second, 0.5);
  EXPECT_GT(dp.back().second, 0.5);
  // An RBF model is still written as jig-svm/1.
  EXPECT_EQ(nlohmann::json::parse(SvmModel::fit(data, "paper9", 10, 0.5, false).to_json())["format"], "jig-svm/1");
  auto model_msg = [](const std::string& text) {
    return test::error_of<InputError>([&] { (void)SvmModel::parse(text, "p.model"); });
  };
  auto bad = j;
  bad["format"] = "jig-svm/1";
  EXPECT_NE(model_msg(bad.dump()).find("jig-svm/1 has only \"rbf\""), std::string::npos) << model_msg(bad.dump());
  bad = j;
  bad["degree"] = 3;
  EXPECT_NE(model_msg(bad.dump()).find("degree: only degree 2"), std::string::npos) << model_msg(bad.dump());
  bad = j;
  bad.erase("coef0");
  EXPECT_NE(model_msg(bad.dump()).find("coef0"), std::string::npos) << model_msg(bad.dump());
  bad = j;
  bad["kernel"] = "sigmoid";
  EXPECT_NE(model_msg(bad.dump()).find("expected \"rbf\" or \"poly\", got \"sigmoid\""), std::string::npos);
  TrainOptions o;
  o.kernel = "cubic";
  EXPECT_NE(test::error_of<InputError>([&] { (void)SvmModel::train(data, o); }).find("unknown kernel \"cubic\""),
            std::string::npos);
}

// The fast path computes the features of grasp_features (one set of formulas,
// feature_formulas.hpp), only with shared reciprocals: equal within a few ulps
// on thousands of seeded random grasps, every feature of every set.
TEST(GraspRanker, FastPathFeaturesEqualGraspFeaturesOnRandomGrasps) {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> u(0, 1);
  for (const std::string set : {"paper9", "ext", "ext2"}) {
    const std::size_t d = feature_count(set);
    double worst = 0;
    std::size_t worst_feature = 0;
    for (int k = 0; k < 5000; ++k) {
      Grasp3 g;
      // Points in a 200 mm square (some runs: a 1 mm square, a near-degenerate scale), unit normals.
      const double scale = k % 10 == 0 ? 1.0 : 200.0;
      for (int c = 0; c < 3; ++c) g.p[c] = {scale * u(rng), scale * u(rng)}, g.n[c] = unit_at(2 * std::numbers::pi * u(rng));
      const auto ref = grasp_features(g, set);
      const auto fast = detail::fast_path_features(g, set);
      ASSERT_EQ(ref.size(), d);
      ASSERT_EQ(fast.size(), d);
      for (std::size_t i = 0; i < d; ++i) {
        const double e = std::abs(fast[i] - ref[i]) / (1 + std::abs(ref[i]));
        if (e > worst) worst = e, worst_feature = i;
      }
    }
    // Relative to 1 + |feature| (most are in [-1, 1]; the support's offset and
    // position along the finger axis are in units of the finger distance): 1e-12 is some 10^4 ulps.
    EXPECT_LT(worst, 1e-12) << set << ": worst feature " << worst_feature;
  }
  EXPECT_THROW((void)detail::fast_path_features(Grasp3{}, "fancy"), InputError);
}

TEST(GraspRanker, FastSvmRankingEqualsTheModelOnEveryCandidate) {
  const auto data = scene_labels(150);
  for (const std::string kernel : {"poly2", "rbf"})
    for (const std::string set : {"paper9", "ext", "ext2"}) {
      const auto path = tmp("fast_" + kernel + set + ".model");
      SvmModel::fit(data, set, 100, 0.5, true, kernel).save(path);
      const SvmModel m = SvmModel::load(path);
      const auto ranker = make_ranker("svm:" + path.string());
      for (const char* f : {"pen_cap.json", "screwdriver_sheath.json"}) {
        const GraspProblem g = GraspProblem::from_scene(read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / f));
        for (int role = 0; role < 2; ++role) {
          auto c = g.candidates(static_cast<Role>(role));
          ASSERT_GT(c.size(), 100u) << f;
          // Enumerator order (runs of one finger pair) and a shuffled order (runs broken).
          std::vector<Triple> shuffled = c;
          std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937_64(5));
          for (const auto* order : {&c, &shuffled}) {
            const auto p = ranker->score(g, static_cast<Role>(role), *order);
            ASSERT_EQ(p.size(), order->size());
            double worst = 0;
            for (std::size_t i = 0; i < p.size(); ++i)
              worst = std::max(worst, std::abs(p[i] - m.probability(g.grasp(static_cast<Role>(role), (*order)[i]))));
            EXPECT_LT(worst, 1e-9) << kernel << " " << set << " " << f << " role " << role;
          }
        }
      }
    }
}

// ---- best-first ranking (RankedOrder) -----------------------------------------
// A ranker of given scores (triple.s indexes them).
class TableRanker final : public Ranker {
 public:
  explicit TableRanker(std::vector<double> s) : s_(std::move(s)) {}
  std::vector<double> score(const GraspProblem&, Role, std::span<const Triple> t) const override {
    std::vector<double> out;
    for (const Triple& x : t) out.push_back(s_.at(x.s));
    return out;
  }
  std::string name() const override { return "table"; }

 private:
  std::vector<double> s_;
};

// 3,000 seeded cases (sizes 0..2,000; scores with many ties, few ties, none;
// -0.0 against 0.0): the order taken one at a time is the full stable sort's.
TEST(RankedOrder, EqualsTheFullStableSortOnRandomCases) {
  const GraspProblem g = GraspProblem::from_scene(read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / "pen_cap.json"));
  std::mt19937_64 rng(20261217);
  for (int c = 0; c < 3000; ++c) {
    const std::size_t n = c < 40 ? static_cast<std::size_t>(c) : rng() % 2000;
    const std::uint64_t levels = c % 3 == 0 ? 3 : c % 3 == 1 ? 50 : std::uint64_t{1} << 40;
    std::vector<double> s(n);
    for (double& x : s) {
      x = static_cast<double>(rng() % levels) / static_cast<double>(levels) - 0.5;
      if (x == 0 && rng() % 2) x = -0.0;
    }
    std::vector<Triple> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i].s = static_cast<std::uint32_t>(i);
    const auto ref = rank_order_brute(s);
    RankedOrder o(TableRanker(s), g, Role::fingers_on_a, t);
    EXPECT_EQ(o.scored(), n);
    const std::size_t take = c % 2 ? n : std::min<std::size_t>(n, 5);  // half the cases: the first few only
    for (std::size_t k = 0; k < take; ++k) {
      ASSERT_FALSE(o.done());
      const auto it = o.next();
      ASSERT_TRUE(it.has_value());
      ASSERT_EQ(it->index, ref[k]) << "case " << c << " rank " << k;
      ASSERT_EQ(it->score, s[ref[k]]);
    }
    if (take == n) {
      EXPECT_TRUE(o.done());
      EXPECT_FALSE(o.next().has_value());
    }
  }
}

// On the real candidates with the svm ranker: the same order as the stable sort of score().
TEST(RankedOrder, SvmRankerOrderEqualsTheFullSortOnCandidates) {
  const auto data = scene_labels(100);
  const auto path = tmp("order_rbf.model");
  SvmModel::fit(data, "paper9", 10, 2.0, true, "rbf").save(path);
  const auto ranker = make_ranker("svm:" + path.string());
  const GraspProblem g = GraspProblem::from_scene(read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / "pen_cap.json"));
  for (const Role role : kRoles) {
    const auto c = g.candidates(role);
    const auto ref = rank_order_brute(ranker->score(g, role, c));
    RankedOrder o(*ranker, g, role, c, RankOptions::exact());
    EXPECT_TRUE(o.exact());
    EXPECT_EQ(o.scored(), c.size());
    for (std::size_t k = 0; k < c.size(); ++k) ASSERT_EQ(o.next()->index, ref[k]) << "rank " << k;
    EXPECT_TRUE(o.done());
  }
}

// A ranker of given scores and surrogate values (triple.s indexes both).
class TableSurrogateRanker final : public Ranker {
 public:
  TableSurrogateRanker(std::vector<double> s, std::vector<double> q) : s_(std::move(s)), q_(std::move(q)) {}
  std::vector<double> score(const GraspProblem&, Role, std::span<const Triple> t) const override {
    std::vector<double> out;
    for (const Triple& x : t) out.push_back(s_.at(x.s));
    return out;
  }
  std::vector<double> surrogate(const GraspProblem&, Role, std::span<const Triple> t) const override {
    std::vector<double> out;
    for (const Triple& x : t) out.push_back(q_.at(x.s));
    return out;
  }
  std::string name() const override { return "table+surrogate"; }

 private:
  std::vector<double> s_, q_;
};

// 3,000 seeded cases (sizes 0..1,500, blocks 1..n+2, scores and surrogates with
// many ties, few, none; the surrogate unrelated to, or a noisy copy of, the
// score): the block order is a permutation, equals rank_order_blocks_brute,
// equals rank_order_brute when the block covers every triple, and its first is
// the best score (lowest index on ties) among the surrogate's top `block`,
// found by a direct scan; scored() counts the blocks opened.
TEST(RankedOrder, BlockOrderOnRandomCases) {
  const GraspProblem g = GraspProblem::from_scene(read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / "pen_cap.json"));
  std::mt19937_64 rng(20261223);
  for (int c = 0; c < 3000; ++c) {
    const std::size_t n = c < 30 ? static_cast<std::size_t>(c) : rng() % 1500;
    const std::size_t block = c % 5 == 0 ? n + rng() % 3 : 1 + rng() % std::max<std::size_t>(1, n < 80 ? n : 80);
    const std::uint64_t levels = c % 3 == 0 ? 3 : c % 3 == 1 ? 40 : std::uint64_t{1} << 40;
    std::vector<double> s(n), q(n);
    for (std::size_t i = 0; i < n; ++i) {
      s[i] = static_cast<double>(rng() % levels) / static_cast<double>(levels);
      const double noise = static_cast<double>(rng() % levels) / static_cast<double>(levels);
      q[i] = c % 2 ? noise : s[i] + 0.3 * noise;
    }
    std::vector<Triple> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i].s = static_cast<std::uint32_t>(i);
    const auto ref = rank_order_blocks_brute(s, q, block);
    if (block >= n) {
      EXPECT_EQ(ref, rank_order_brute(s)) << "case " << c;
    }
    const TableSurrogateRanker ranker(s, q);
    RankedOrder o(ranker, g, Role::fingers_on_a, t, RankOptions{block});
    EXPECT_EQ(o.exact(), block >= n || n == 0) << "case " << c;
    EXPECT_EQ(o.scored(), o.exact() ? n : 0u) << "case " << c;
    std::vector<std::size_t> got;
    while (!o.done()) {
      const auto it = o.next();
      ASSERT_TRUE(it.has_value());
      ASSERT_EQ(it->score, s[it->index]);
      got.push_back(it->index);
      if (got.size() == 1 && n > 0) {
        // The direct scan: the surrogate's top `block` (surrogate descending, index ascending), then their best score.
        std::vector<std::size_t> by_q(n);
        std::iota(by_q.begin(), by_q.end(), 0);
        std::sort(by_q.begin(), by_q.end(), [&](std::size_t x, std::size_t y) { return q[x] != q[y] ? q[x] > q[y] : x < y; });
        std::size_t best = by_q[0];
        for (std::size_t k = 0; k < (block == 0 ? n : std::min(block, n)); ++k) {
          const std::size_t i = by_q[k];
          if (s[i] > s[best] || (s[i] == s[best] && i < best)) best = i;
        }
        ASSERT_EQ(it->index, best) << "case " << c;
        if (!o.exact()) {
          EXPECT_EQ(o.scored(), std::min(block, n)) << "case " << c;
        }
      }
    }
    EXPECT_FALSE(o.next().has_value());
    EXPECT_EQ(o.scored(), n) << "case " << c;
    ASSERT_EQ(got, ref) << "case " << c;
    std::vector<std::size_t> sorted = got;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i) << "case " << c;  // a permutation
  }
}

// The svm ranker with an rbf model on the real candidates: its surrogate is
// -A (Platt) times SvmModel::surrogate_form() on the features (the reference
// evaluates the form on grasp_features, the fast path on the samples); the
// surrogate orders the candidates like the RBF decision overall (Spearman rank
// correlation over each role's candidates above 0.25; 0.48-0.76 measured with
// this model, while a fit wrong in sign or layout gives ~0 or below; it is
// weighted to the top, so the overall correlation is not its aim); the default order is rank_order_blocks_brute's
// for that surrogate; with a block >= n it is the exact order. A poly2
// model's surrogate form is its own quadratic form, and its ranker has no
// surrogate (it is already as cheap).
TEST(RankedOrder, RbfSurrogateOrderOnCandidates) {
  const auto data = scene_labels(100);
  const auto path = tmp("surrogate_rbf.model");
  SvmModel::fit(data, "paper9", 10, 2.0, true, "rbf").save(path);
  const SvmModel m = SvmModel::load(path);
  const auto ranker = make_ranker("svm:" + path.string());
  const SvmModel::QuadraticForm& q = m.surrogate_form();
  ASSERT_EQ(q.d, 9u);
  auto rank_of = [](const std::vector<double>& v) {
    const auto o = rank_order_brute(v);
    std::vector<double> r(v.size());
    for (std::size_t k = 0; k < o.size(); ++k) r[o[k]] = static_cast<double>(k);
    return r;
  };
  for (const char* f : {"pen_cap.json", "screwdriver_sheath.json"}) {
    const GraspProblem g = GraspProblem::from_scene(read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / f));
    for (const Role role : kRoles) {
      const auto c = g.candidates(role);
      ASSERT_GT(c.size(), 1000u) << f;
      const auto sur = ranker->surrogate(g, role, c);
      const auto sc = ranker->score(g, role, c);
      ASSERT_EQ(sur.size(), c.size());
      std::vector<double> dec(c.size());
      double worst = 0;
      for (std::size_t i = 0; i < c.size(); ++i) {
        const auto x = grasp_features(g.grasp(role, c[i]), "paper9");
        double v = q.c;
        for (std::size_t a = 0; a < 9; ++a) {
          double r = q.b[a];
          for (std::size_t b = 0; b < 9; ++b) r += q.a[a * 9 + b] * x[b];
          v += r * x[a];
        }
        const double want = -m.platt().a * v;
        worst = std::max(worst, std::abs(sur[i] - want) / std::max(1.0, std::abs(want)));
        dec[i] = m.decision(g.grasp(role, c[i]));
      }
      EXPECT_LT(worst, 1e-9) << f;
      const auto rs = rank_of(sur), rd = rank_of(dec);
      double d2 = 0;
      for (std::size_t i = 0; i < c.size(); ++i) d2 += (rs[i] - rd[i]) * (rs[i] - rd[i]);
      const double nn = static_cast<double>(c.size());
      const double spearman = 1 - 6 * d2 / (nn * (nn * nn - 1));
      EXPECT_GT(spearman, 0.25) << f << " role " << static_cast<int>(role);
      for (const std::size_t block : {std::size_t{1}, std::size_t{64}, std::size_t{500}, c.size()}) {
        const auto ref = rank_order_blocks_brute(sc, sur, block);
        RankedOrder o(*ranker, g, role, c, RankOptions{block});
        EXPECT_EQ(o.exact(), block >= c.size());
        for (std::size_t k = 0; k < c.size(); ++k) {
          const auto it = o.next();
          ASSERT_EQ(it->index, ref[k]) << f << " block " << block << " rank " << k;
          ASSERT_EQ(it->score, sc[it->index]);
          if (k == 0 && block < c.size()) {
            EXPECT_EQ(o.scored(), block);
          }
        }
        EXPECT_TRUE(o.done());
      }
      RankedOrder def(*ranker, g, role, c);
      EXPECT_EQ(def.next()->index, rank_order_blocks_brute(sc, sur, RankOptions{}.block)[0]);
      EXPECT_EQ(def.scored(), RankOptions{}.block);
    }
  }
  const auto ppath = tmp("surrogate_poly2.model");
  SvmModel::fit(data, "paper9", 10, 0.1, true, "poly2").save(ppath);
  const SvmModel pm = SvmModel::load(ppath);
  ASSERT_NE(pm.quadratic_form(), nullptr);
  EXPECT_EQ(pm.surrogate_form().a, pm.quadratic_form()->a);
  EXPECT_EQ(pm.surrogate_form().b, pm.quadratic_form()->b);
  EXPECT_EQ(pm.surrogate_form().c, pm.quadratic_form()->c);
  const GraspProblem g = GraspProblem::from_scene(read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / "pen_cap.json"));
  const auto c = g.candidates(Role::fingers_on_a);
  const auto pr = make_ranker("svm:" + ppath.string());
  EXPECT_TRUE(pr->surrogate(g, Role::fingers_on_a, c).empty());
  EXPECT_TRUE(make_ranker("quality")->surrogate(g, Role::fingers_on_a, c).empty());
  RankedOrder po(*pr, g, Role::fingers_on_a, c);
  EXPECT_TRUE(po.exact());
}

// ---- rankers -----------------------------------------------------------------
TEST(GraspRanker, QualityRandomAndSvm) {
  Scene s = test::pair_scene(test::rect(0, 0, 60, 10), test::rect(0, 0, 30, 14), {50, -2, 0});
  const GraspProblem g = GraspProblem::from_scene(s, GraspOptions{{2.0, true, 0.0}});
  const auto c = g.candidates(Role::fingers_on_b);
  ASSERT_FALSE(c.empty());
  const auto q = make_ranker("quality")->score(g, Role::fingers_on_b, c);
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(q[i], g.epsilon(Role::fingers_on_b, c[i]));
  const auto r1 = make_ranker("random", 5)->score(g, Role::fingers_on_b, c), r2 = make_ranker("random", 5)->score(g, Role::fingers_on_b, c);
  const auto r3 = make_ranker("random", 6)->score(g, Role::fingers_on_b, c);
  EXPECT_EQ(r1, r2);
  EXPECT_NE(r1, r3);
  for (double v : r1) EXPECT_TRUE(v >= 0 && v < 1);
  SvmModel::fit(toy_set(100, 11), "paper9", 10, 0.5, true).save(tmp("rank.model"));
  const auto svm = make_ranker("svm:" + tmp("rank.model").string());
  EXPECT_EQ(svm->name(), "svm:" + tmp("rank.model").string());
  const auto p = svm->score(g, Role::fingers_on_b, c);
  const SvmModel m = SvmModel::load(tmp("rank.model"));
  for (std::size_t i = 0; i < c.size(); i += 7) EXPECT_NEAR(p[i], m.probability(g.grasp(Role::fingers_on_b, c[i])), 1e-12);
  EXPECT_NE(test::error_of<InputError>([] { (void)make_ranker("best"); }).find("unknown ranker \"best\""), std::string::npos);
  EXPECT_NE(test::error_of<InputError>([] { (void)make_ranker("svm:"); }).find("needs a model file"), std::string::npos);
  SvmModel::fit(toy_set(100, 11), "paper9", 10, 0.5, false).save(tmp("noprob.model"));
  EXPECT_NE(test::error_of<InputError>([] { (void)make_ranker("svm:" + tmp("noprob.model").string()); })
                .find("no probability estimates"),
            std::string::npos);
}

// ---- labelling ---------------------------------------------------------------
TEST(GraspLabelling, BalancedAndGoodMeansClosed) {
  const Scene s = read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / "pen_cap.json");
  LabelOptions o;
  o.per_scene = 200;
  LabelStats st;
  const auto rows = label_scene(s, o, &st);
  EXPECT_EQ(st.good, 100u);
  EXPECT_EQ(st.bad, 100u);
  ASSERT_EQ(rows.size(), 200u);
  for (const auto& r : rows) {
    const std::array<PointContact, 3> c{PointContact{r.grasp.p[0], r.grasp.n[0], s.gripper.friction},
                                        PointContact{r.grasp.p[1], r.grasp.n[1], s.gripper.friction},
                                        PointContact{r.grasp.p[2], r.grasp.n[2], s.support_friction}};
    if (r.label == 1) {
      EXPECT_TRUE(force_closed(c));
    }
  }
  // Same seed, same rows; noise changes features, not labels.
  const auto again = label_scene(s, o);
  ASSERT_EQ(again.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(again[i].grasp.p[2], rows[i].grasp.p[2]);
  o.noise_sigma = 0.3;
  const auto noisy = label_scene(s, o);
  ASSERT_EQ(noisy.size(), rows.size());
  double moved = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(noisy[i].label, rows[i].label);
    moved += (noisy[i].grasp.p[0] - rows[i].grasp.p[0]).norm();
  }
  EXPECT_GT(moved / static_cast<double>(rows.size()), 0.05);
  EXPECT_LT(moved / static_cast<double>(rows.size()), 1.5);
}

TEST(GraspLabelling, SimplifiedNoisyContourRecoversStraightEdges) {
  // Rectangles: with tiny jitter, simplifying to 0.05 mm gives back the edges,
  // so every measured normal is an axis direction and every point lies on the
  // clean boundary; labels are those of the clean run.
  Scene s = test::pair_scene(test::rect(0, 0, 60, 10), test::rect(0, 0, 30, 14), {50, -2, 0});
  LabelOptions o;
  o.per_scene = 60;
  const auto clean = label_scene(s, o);
  o.noise_sigma = 1e-4;
  const auto raw = label_scene(s, o);
  o.simplify_tolerance = 0.05;
  const auto simple = label_scene(s, o);
  ASSERT_EQ(simple.size(), clean.size());
  ASSERT_FALSE(clean.empty());
  double raw_err = 0, simple_err = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    EXPECT_EQ(simple[i].label, clean[i].label);
    for (int c = 0; c < 3; ++c) {
      raw_err = std::max(raw_err, (raw[i].grasp.n[c] - clean[i].grasp.n[c]).norm());
      simple_err = std::max(simple_err, (simple[i].grasp.n[c] - clean[i].grasp.n[c]).norm());
      EXPECT_LT((simple[i].grasp.p[c] - clean[i].grasp.p[c]).norm(), 1e-3);
    }
  }
  EXPECT_LT(simple_err, 1e-3);
  EXPECT_GT(raw_err, simple_err);
  // Camera-like noise: simplification makes normals closer to the clean ones on average.
  o.noise_sigma = 0.3;
  o.simplify_tolerance = 0;
  const auto noisy = label_scene(s, o);
  o.simplify_tolerance = 1.0;
  const auto noisy_simple = label_scene(s, o);
  double e_raw = 0, e_simple = 0;
  for (std::size_t i = 0; i < clean.size(); ++i)
    for (int c = 0; c < 3; ++c)
      e_raw += (noisy[i].grasp.n[c] - clean[i].grasp.n[c]).norm(),
          e_simple += (noisy_simple[i].grasp.n[c] - clean[i].grasp.n[c]).norm();
  EXPECT_LT(e_simple, 0.5 * e_raw);
}

TEST(GraspLabelling, MeasuredOutlinesReplaceTheContour) {
  const Scene s = read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / "pen_cap.json");
  LabelOptions o;
  o.per_scene = 80;
  const auto clean = label_scene(s, o);
  // Measured = the clean outlines: same triples, same labels, same points.
  o.measured = assembled_outlines(s);
  const auto same = label_scene(s, o);
  ASSERT_EQ(same.size(), clean.size());
  for (std::size_t i = 0; i < clean.size(); ++i) {
    EXPECT_EQ(same[i].label, clean[i].label);
    for (int c = 0; c < 3; ++c) EXPECT_LT((same[i].grasp.p[c] - clean[i].grasp.p[c]).norm(), 1e-9) << i;
  }
  // Measured = b shifted by 0.2 mm along x: b's contacts move by at most that, a's stay.
  auto shifted = assembled_outlines(s);
  for (auto& v : shifted[1]) v.x += 0.2;
  o.measured = shifted;
  const auto moved = label_scene(s, o);
  ASSERT_EQ(moved.size(), clean.size());
  double most = 0;
  for (std::size_t i = 0; i < clean.size(); ++i)
    for (int c = 0; c < 3; ++c) most = std::max(most, (moved[i].grasp.p[c] - clean[i].grasp.p[c]).norm());
  EXPECT_GT(most, 0.05);
  EXPECT_LT(most, 0.2 + 1e-9);
  // Bad combinations are input errors naming the problem.
  o.noise_sigma = 0.3;
  EXPECT_NE(test::error_of<InputError>([&] { (void)label_scene(s, o); }).find("measured outlines and contour noise are exclusive"),
            std::string::npos);
  o.noise_sigma = 0;
  o.measured[1] = {{0, 0}, {1, 0}};
  EXPECT_NE(test::error_of<InputError>([&] { (void)label_scene(s, o); }).find("measured outline of object 1 has 2 points"),
            std::string::npos);
}

TEST(GraspLabelling, ScenesFromRealOutlines) {
  std::vector<std::vector<Vec2d>> outlines;
  std::vector<std::string> names;
  real_outlines(test::shared_datasets(), outlines, names);
  if (outlines.empty()) GTEST_SKIP() << "real datasets not found at " << test::shared_datasets() << ": skipped";
  EXPECT_GT(outlines.size(), 100u);
  const auto scenes = scenes_from_outlines(outlines, names, 8, 3);
  ASSERT_EQ(scenes.size(), 8u);
  const auto again = scenes_from_outlines(outlines, names, 8, 3);
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    EXPECT_EQ(scenes[i].goal.a, again[i].goal.a);
    EXPECT_EQ(*scenes[i].goal.relative, *again[i].goal.relative);
    EXPECT_NE(scenes[i].goal.a, scenes[i].goal.b);
    // Assemblable, and the round trip through the scene file format works.
    const Scene back = parse_scene(scene_to_json(scenes[i]), "gen.json");
    const GraspProblem g = GraspProblem::from_scene(back, GraspOptions{{2.0, false, 0.0}});
    EXPECT_GT(g.samples(0).size(), 10u);
  }
}

}  // namespace
}  // namespace jig::grasp
