// `jig train LABELS.csv -o MODEL [--folds 10] [--json]` (../shared/spec/cli.md):
// stratified k-fold cross-validation of the SVM grasp ranker (grid search of C
// and gamma inside each training part), then the model trained on all labels.
#include <fmt/core.h>

#include <unistd.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "arg_checks.hpp"
#include "command.hpp"
#include "ui.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/error.hpp"
#include "jig/grasp/svm.hpp"

namespace {
struct TrainArgs {
  std::string labels;
  std::string out;
  int folds = 10;
  bool json = false;
  jig::grasp::TrainOptions opt;
  std::vector<double> gamma_grid;
};

const bool registered = jig::app::add_command(
    "train", "Trains the SVM grasp ranker and reports k-fold cross-validation",
    [](CLI::App& sub) -> jig::app::Runner {
      auto a = std::make_shared<TrainArgs>();
      sub.add_option("LABELS", a->labels, "Labelled grasps CSV (spec section 8)")->required();
      sub.add_option("-o,--output", a->out, "Model file to write (jig-svm/1)")->required();
      sub.add_option("--folds", a->folds, "Cross-validation folds")->check(CLI::Range(2, 1000));
      sub.add_flag("--json", a->json, "Print the cross-validation result as JSON on stdout");
      sub.add_option("--features", a->opt.features, "Feature set: paper9, ext or ext2")
          ->check(CLI::IsMember({"paper9", "ext", "ext2"}));
      sub.add_option("--kernel", a->opt.kernel, "SVM kernel: rbf or poly2 (a quadratic form: fast ranking)")
          ->check(CLI::IsMember({"rbf", "poly2"}));
      sub.add_option("--c-grid", a->opt.c_grid, "C values of the grid search (comma-separated)")
          ->delimiter(',')
          ->check(jig::app::finite_above(0, 1e12));
      sub.add_option("--gamma-grid", a->gamma_grid, "gamma values of the grid search (comma-separated; default per kernel)")
          ->delimiter(',')
          ->check(jig::app::finite_above(0, 1e12));
      sub.add_option("--seed", a->opt.seed, "Fold assignment seed")->check(jig::app::decimal_digits());
      return [a]() {
        if (a->json && jig::is_stdio(a->out)) throw jig::InputError("-o - and --json both write stdout: give -o a file");
        jig::check_writable(a->out);  // before the cross-validation (a typo costs nothing)
        if (!a->gamma_grid.empty()) a->opt.gamma_grid = a->opt.poly_gamma_grid = a->gamma_grid;
        const auto data = jig::grasp::read_labels(a->labels);
        std::size_t good = 0;
        for (const auto& r : data) good += r.label == 1;
        jig::app::info("{}: {} labels ({} good, {} bad), features {}, kernel {}\n", jig::display_name(a->labels), data.size(), good,
                   data.size() - good, a->opt.features, a->opt.kernel);
        // The labels decide what training can do (both classes, enough per fold): name the file.
        const auto about_labels = [&](auto&& f) {
          try {
            return f();
          } catch (const jig::InputError& e) {
            throw jig::InputError(fmt::format("{}: {}", a->labels, e.what()));
          }
        };
        jig::app::Progress bar("folds");  // redrawn on a terminal, plain lines elsewhere
        const auto cv = about_labels([&] {
          return jig::grasp::cross_validate(data, a->folds, a->opt, [&bar](int done, int total) {
            bar.update(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
          });
        });
        bar.finish();
        jig::app::info("{}-fold CV: accuracy {:.2f}% +/- {:.2f}, precision {:.2f}% +/- {:.2f}, recall {:.2f}% +/- {:.2f}\n",
                   cv.folds, 100 * cv.accuracy.mean, 100 * cv.accuracy.std, 100 * cv.precision.mean,
                   100 * cv.precision.std, 100 * cv.recall.mean, 100 * cv.recall.std);
        const auto model = about_labels([&] { return jig::grasp::SvmModel::train(data, a->opt); });
        model.save(a->out);
        jig::app::info("{}: C = {:g}, gamma = {:g}, {} support vectors\n", jig::display_name(a->out, true), model.c(), model.gamma(),
                   model.support_vectors());
        if (a->json) {
          auto ms = [](const jig::grasp::MeanStd& m) { return nlohmann::json{{"mean", m.mean}, {"std", m.std}}; };
          nlohmann::json folds = nlohmann::json::array();
          for (const auto& f : cv.per_fold)
            folds.push_back({{"accuracy", f.accuracy}, {"precision", f.precision}, {"recall", f.recall}, {"C", f.c},
                             {"gamma", f.gamma}, {"test_size", f.test_size}});
          const nlohmann::json j{{"folds", cv.folds},         {"accuracy", ms(cv.accuracy)},
                                 {"precision", ms(cv.precision)}, {"recall", ms(cv.recall)},
                                 {"features", a->opt.features},   {"kernel", a->opt.kernel},
                                 {"labels", data.size()},
                                 {"c_grid", a->opt.c_grid},
                                 {"gamma_grid", a->opt.kernel == "poly2" ? a->opt.poly_gamma_grid : a->opt.gamma_grid},
                                 {"per_fold", folds}};
          fmt::print("{}\n", j.dump());
        }
        return 0;
      };
    });
}  // namespace
