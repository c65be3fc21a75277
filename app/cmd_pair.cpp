// `jig pair SCENE [--top K] [--json] [-o SCENE] [--support ID] [--svg FILE] [--png FILE]`
// (../shared/spec/cli.md): proposes which two objects mate and their relative
// pose T_rel, ranked by score; `-o` writes the scene with the best as its goal.
// The scene may lack a goal (any goal it has is ignored). Exit 0 with at least
// one proposal, 1 when none is found, 2 on bad input.
#include <fmt/core.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "arg_checks.hpp"
#include "command.hpp"
#include "jig/core/error.hpp"
#include "jig/core/scene.hpp"
#include "jig/draw/png.hpp"
#include "jig/pair/figure.hpp"
#include "jig/pair/pair.hpp"

namespace {
struct PairArgs {
  std::string scene, out, support, svg, png;
  bool json = false, no_guess = false;
  std::size_t top = 5;
  double tolerance = jig::pair::PairOptions{}.contact_tolerance;
  double time_limit = jig::pair::PairOptions{}.time_limit_s;
};

const bool registered = jig::app::add_command(
    "pair", "Proposes which two objects go together and their relative pose (no human pairing)",
    [](CLI::App& sub) -> jig::app::Runner {
      auto a = std::make_shared<PairArgs>();
      sub.add_option("SCENE", a->scene, "Scene file (jig-scene/1; the goal may be missing, and is ignored)")->required();
      sub.add_option("--top", a->top, "Proposals to list, best first")->capture_default_str()->check(CLI::Range(1, 1000));
      sub.add_flag("--json", a->json,
                   R"(Print {"proposals": [{"a", "b", "relative": [x, y, theta], "overlap", "score", ...}]} on stdout)");
      sub.add_option("-o,--out", a->out, "Write the scene with the best proposal as its goal");
      sub.add_option("--support", a->support,
                     "The support (a fixed body, or an object made fixed); default: the scene's, or with no "
                     "fixed body the largest object; pairs are sought among the other objects");
      sub.add_option("--tolerance", a->tolerance, "Contact tolerance [mm] (noisy outlines from images: larger)")
          ->capture_default_str()
          ->check(jig::app::finite_in(1e-4, 10));
      sub.add_option("--time-limit", a->time_limit, "Matching time limit [s] (then proposals from what was searched)")
          ->capture_default_str()
          ->check(jig::app::finite_above(0, 1e7));
      sub.add_flag("--no-guess", a->no_guess, "Propose mates only (no insertion guesses from widths)");
      sub.add_option("--svg", a->svg, "Picture of the objects and the best proposals (SVG)");
      sub.add_option("--png", a->png, "The same picture as PNG");
      return [a]() {
        std::vector<std::string> warnings;
        const jig::Scene read = jig::pair::read_scene_for_pairing(a->scene, &warnings);
        for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
        // The support first (with no fixed body: the largest object), then pairs among the objects.
        const jig::Scene scene = [&] {
          try {
            return jig::pair::choose_support(read, a->support.empty() ? std::nullopt : std::optional<std::string>(a->support));
          } catch (const jig::InputError& e) {
            throw jig::InputError(fmt::format("{}: {}", a->scene, e.what()));
          }
        }();
        jig::pair::PairOptions opt;
        opt.top = a->top;
        opt.contact_tolerance = a->tolerance;
        opt.insertion_guesses = !a->no_guess;
        opt.time_limit_s = a->time_limit;
        const jig::pair::PairResult r = jig::pair::propose(scene.objects, opt);
        std::optional<jig::Scene> out;
        if (!a->out.empty() && !r.proposals.empty()) out = jig::pair::with_goal(scene, r.proposals.front());
        if (a->json) {
          nlohmann::json list = nlohmann::json::array();
          for (const auto& p : r.proposals)
            list.push_back({{"a", p.a},
                            {"b", p.b},
                            {"relative", {p.relative.tx, p.relative.ty, p.relative.theta}},
                            {"overlap", p.overlap},
                            {"score", p.score},
                            {"kind", jig::pair::to_string(p.kind)},
                            {"guess", p.kind == jig::pair::ProposalKind::insertion_guess},
                            {"contact", p.contact},
                            {"note", p.note}});
          const nlohmann::json j{{"proposals", list},
                                 {"stats",
                                  {{"objects", r.stats.objects},
                                   {"vertices", r.stats.vertices},
                                   {"hypotheses", r.stats.hypotheses},
                                   {"verified", r.stats.verified},
                                   {"timed_out", r.stats.timed_out},
                                   {"time_ms", r.stats.time_ms}}}};
          fmt::print("{}\n", j.dump());
        }
        fmt::print(stderr, "{}: {} objects, {} vertices: {} proposal{} ({} candidate poses, {} checked exactly, {:.0f} ms)\n",
                   a->scene, r.stats.objects, r.stats.vertices, r.proposals.size(), r.proposals.size() == 1 ? "" : "s",
                   r.stats.hypotheses, r.stats.verified, r.stats.time_ms);
        if (r.stats.timed_out)
          fmt::print(stderr, "warning: time limit of {} s reached: proposals from the object pairs searched so far\n", a->time_limit);
        for (std::size_t i = 0; i < r.proposals.size(); ++i) {
          const auto& p = r.proposals[i];
          fmt::print(stderr, "  {}. a={} b={} relative [{:.3f}, {:.3f}, {:.5f}] overlap {} score {:.3f}\n     {}\n", i + 1,
                     p.a, p.b, p.relative.tx, p.relative.ty, p.relative.theta, p.overlap, p.score, p.note);
        }
        if (!a->svg.empty() || !a->png.empty()) {
          const jig::draw::Canvas c = jig::pair::pair_figure(scene.objects, r.proposals, a->scene);
          if (!a->svg.empty()) jig::draw::write_svg(a->svg, c);
          if (!a->png.empty()) jig::draw::write_png(a->png, c);
        }
        if (r.proposals.empty()) {
          fmt::print(stderr, "no pair found{}\n", scene.objects.size() < 2 ? ": fewer than two objects" : "");
          return 1;
        }
        if (out) {
          jig::write_scene(a->out, *out);
          fmt::print(stderr, "wrote {} (goal: a={} b={}, support {})\n", a->out, out->goal.a, out->goal.b,
                     out->support.value_or("any fixed body"));
        }
        return 0;
      };
    });
}  // namespace
