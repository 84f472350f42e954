// Per-query cost of the safety-zone distances. Every benchmark cycles through the same 4096
// pre-generated pose pairs (fixed seed; a quarter each general, same heading abreast, opposite
// heading abreast, and overlapping), one query per iteration, so the times are comparable.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "tractor_coop_core/safety/CircleZone.hpp"
#include "tractor_coop_core/safety/FclDistance.hpp"
#include "tractor_coop_core/safety/RectangleZone.hpp"

using namespace tractor_coop;

namespace {

constexpr std::size_t kPairs = 4096;  // power of two: the index wraps with a mask
const TractorFootprint kRt1{2.3, 3.0, 2.7};
const TractorFootprint kRt2{2.3, 3.3, 2.4};

struct Pairs {
  std::vector<Pose2> a, b;
  std::vector<RectangleZone> za, zb;
};

const Pairs& pairs() {
  static const Pairs p = [] {
    Pairs out;
    std::mt19937_64 rng(4096);
    std::uniform_real_distribution<double> pos(-20.0, 20.0), yaw(-M_PI, M_PI), lon(-10.0, 10.0), lat(1.5, 7.0),
        near(-3.0, 3.0);
    for (std::size_t i = 0; i < kPairs; ++i) {
      const Pose2 a{pos(rng), pos(rng), yaw(rng)};
      Pose2 b;
      switch (i % 4) {
        case 0:
          b = {pos(rng), pos(rng), yaw(rng)};
          break;
        case 1:
        case 2: {
          const Eigen::Vector2d p = a.toMap({lon(rng), lat(rng)});
          b = {p.x(), p.y(), a.yaw + (i % 4 == 2 ? M_PI : 0.0)};
          break;
        }
        default:
          b = {a.x + near(rng), a.y + near(rng), yaw(rng)};
      }
      out.a.push_back(a);
      out.b.push_back(b);
      out.za.push_back(RectangleZone::fromPose(a, kRt1));
      out.zb.push_back(RectangleZone::fromPose(b, kRt2));
    }
    return out;
  }();
  return p;
}

void BM_RectDistance_Analytic(benchmark::State& state) {
  const Pairs& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rectangleZoneDistance(p.a[i], kRt1, p.b[i], kRt2));
    i = (i + 1) & (kPairs - 1);
  }
}
BENCHMARK(BM_RectDistance_Analytic);

void BM_RectDistance_AnalyticFromCorners(benchmark::State& state) {
  const Pairs& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rectangleDistance(p.za[i], p.zb[i]));
    i = (i + 1) & (kPairs - 1);
  }
}
BENCHMARK(BM_RectDistance_AnalyticFromCorners);

void BM_RectIntersect(benchmark::State& state) {
  const Pairs& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rectanglesIntersect(p.za[i], p.zb[i]));
    i = (i + 1) & (kPairs - 1);
  }
}
BENCHMARK(BM_RectIntersect);

void BM_RectDistance_Fcl(benchmark::State& state) {
  const Pairs& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fclRectangleDistance(p.a[i], kRt1, p.b[i], kRt2));
    i = (i + 1) & (kPairs - 1);
  }
}
BENCHMARK(BM_RectDistance_Fcl);

void BM_RectDistance_FclLibccd(benchmark::State& state) {
  const Pairs& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fclRectangleDistance(p.a[i], kRt1, p.b[i], kRt2, FclSolver::Libccd));
    i = (i + 1) & (kPairs - 1);
  }
}
BENCHMARK(BM_RectDistance_FclLibccd);

void BM_CircleDistance(benchmark::State& state) {
  const Pairs& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(circleZoneDistance(p.a[i], kRt1, p.b[i], kRt2));
    i = (i + 1) & (kPairs - 1);
  }
}
BENCHMARK(BM_CircleDistance);

}  // namespace

BENCHMARK_MAIN();
