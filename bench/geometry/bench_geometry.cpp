// translate_until_contact and the overlap test, indexed vs brute force, on two
// random star polygons of N vertices each (seeded). Run:
//   build/release/bench/geometry/bench_geometry --benchmark_out=bench/results/geometry.json
#include <benchmark/benchmark.h>

#include <random>

#include "jig/geometry/contact.hpp"
#include "jig/geometry/predicates.hpp"
#include "jig/corpus/random_polygon.hpp"

namespace jig {
namespace {

// Two star polygons 100 mm apart; the first slides towards the second along a
// slightly tilted direction. `smooth` selects low-frequency radial noise
// (realistic outlines) instead of per-vertex spikes.
struct Pair {
  Polygon moving, obstacle;
  Vector direction;
};

Pair make_pair(int n, bool smooth) {
  std::mt19937_64 rng(1000 + n);
  StarPolygonOptions o;
  o.radius = 40;
  o.jitter = smooth ? 0.3 : 0.2;
  o.smooth = smooth;
  Pair p{Polygon::from_points(random_star_polygon(rng, n, o)), {}, Vector(1, 0.1)};
  o.center = {100, 5};
  p.obstacle = Polygon::from_points(random_star_polygon(rng, n, o));
  return p;
}

template <bool Indexed, bool Smooth>
void BM_Translate(benchmark::State& state) {
  const Pair p = make_pair(static_cast<int>(state.range(0)), Smooth);
  const std::vector<Polygon> obstacles{p.obstacle};
  for (auto _ : state) {
    const ContactResult r = Indexed ? translate_until_contact(p.moving, obstacles, p.direction)
                                    : translate_until_contact_brute(p.moving, obstacles, p.direction);
    if (r.status != ContactStatus::contact) state.SkipWithError("expected a contact");
    benchmark::DoNotOptimize(r);
  }
  state.SetComplexityN(state.range(0));
}

// Overlap test of two polygons placed so that their boundaries meet at a
// few points (the second slid into contact with the first, then a bit further).
template <int Kind>
void BM_Overlap(benchmark::State& state) {
  const Pair p = make_pair(static_cast<int>(state.range(0)), true);
  const std::vector<Polygon> obstacles{p.obstacle};
  const ContactResult r = translate_until_contact(p.moving, obstacles, p.direction);
  const Polygon placed = p.moving.translated((r.t + FT(0.5)) * p.direction);
  for (auto _ : state) {
    bool o = false;
    if constexpr (Kind == 0) o = interiors_overlap(placed, p.obstacle);
    else if constexpr (Kind == 1) o = interiors_overlap_brute(placed, p.obstacle);
    else o = interiors_overlap_boolean(placed, p.obstacle);
    if (!o) state.SkipWithError("expected an overlap");
    benchmark::DoNotOptimize(o);
  }
  state.SetComplexityN(state.range(0));
}

void TranslateUntilContact(benchmark::State& s) { BM_Translate<true, true>(s); }
void TranslateUntilContactBrute(benchmark::State& s) { BM_Translate<false, true>(s); }
void TranslateUntilContactSpiky(benchmark::State& s) { BM_Translate<true, false>(s); }
void TranslateUntilContactSpikyBrute(benchmark::State& s) { BM_Translate<false, false>(s); }
void Overlap(benchmark::State& s) { BM_Overlap<0>(s); }
void OverlapBrute(benchmark::State& s) { BM_Overlap<1>(s); }
void OverlapBoolean(benchmark::State& s) { BM_Overlap<2>(s); }

}  // namespace
}  // namespace jig

using namespace jig;
#define JIG_SIZES ->RangeMultiplier(4)->Range(64, 4096)->Unit(benchmark::kMillisecond)
BENCHMARK(TranslateUntilContact) JIG_SIZES->Complexity(benchmark::oNLogN);
BENCHMARK(TranslateUntilContactBrute) JIG_SIZES->Complexity(benchmark::oNSquared);
BENCHMARK(TranslateUntilContactSpiky) JIG_SIZES->Complexity(benchmark::oNLogN);
BENCHMARK(TranslateUntilContactSpikyBrute) JIG_SIZES->Complexity(benchmark::oNSquared);
BENCHMARK(Overlap) JIG_SIZES->Complexity(benchmark::oNLogN);
BENCHMARK(OverlapBrute) JIG_SIZES->Complexity(benchmark::oNSquared);
BENCHMARK(OverlapBoolean) JIG_SIZES->Complexity(benchmark::oNLogN);
BENCHMARK_MAIN();
