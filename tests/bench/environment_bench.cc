// Speed of the environment's per-tick queries: the terrain's height (goal <= 20 ns) and
// full point query on the synthetic DEM (tests/data/terrain/, resampled at 25 m over a
// 6 km radius) and on flat ground; the segment test for a round's 1 ms step high above
// the ground, near it, and a 2 km line of sight; and one vehicle's wind step (goal <= 50
// ns with turbulence on) at low, transition and high altitude, with turbulence off, and
// in calm air (and low, with every vehicle changing speed and height each tick). Each
// iteration is one query or one vehicle's tick, cycling through a pool of 4096 prepared
// inputs (64 vehicles for the wind). Run on demand (results go to docs/PERFORMANCE.md):
//   build/release/bin/sortie_environment_bench
#include <benchmark/benchmark.h>

#include <GeographicLib/UTMUPS.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <vector>

#include "shared/environment/dem/dem_loader.h"
#include "shared/environment/terrain.h"
#include "shared/environment/wind.h"

namespace {

using namespace sortie;
using environment::Terrain;
using math::Vec3;

constexpr std::size_t kPoolSize = 4096;  // a power of two, cycled through

struct Segment {
  Vec3 a, b;
};

Terrain LoadSynthetic() {
  // The DEM's centre, UTM 11N (640000, 4000000): see tests/data/terrain/README.md.
  double lat = 0.0, lon = 0.0;
  GeographicLib::UTMUPS::Reverse(11, true, 640000.0, 4000000.0, lat, lon);
  const auto origin = geodesy::RangeOrigin::Make({lat, lon, 200.0});
  environment::DemOptions options;
  options.grid_spacing_m = 25.0;
  options.radius_m = 6000.0;
  auto t = environment::LoadDemTerrain(
      std::filesystem::path(SORTIE_TERRAIN_DATA_DIR) / "synthetic-utm11.tif", *origin, options, {},
      "synthetic");
  if (!t) {
    std::fprintf(stderr, "cannot load the synthetic DEM: %s\n", t.error().message.c_str());
    std::exit(1);
  }
  return std::move(*t);
}

std::vector<Vec3> Points(std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> coordinate(-5900.0, 5900.0);
  std::vector<Vec3> points(kPoolSize);
  for (Vec3& p : points) p = Vec3(coordinate(random), coordinate(random), 0.0);
  return points;
}

// A round's 1 ms step (1.1 m, diving at 10 deg) starting `clearance_m` above the ground.
std::vector<Segment> RoundSteps(const Terrain& t, double clearance_lo_m, double clearance_hi_m,
                                double length_m) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> coordinate(-5500.0, 5500.0),
      clearance(clearance_lo_m, clearance_hi_m), heading(0.0, 6.283185307179586);
  std::vector<Segment> pool(kPoolSize);
  for (Segment& s : pool) {
    const double n = coordinate(random), e = coordinate(random), psi = heading(random);
    s.a = Vec3(n, e, -(t.HeightAt(n, e) + clearance(random)));
    s.b = s.a + length_m * Vec3(0.985 * std::cos(psi), 0.985 * std::sin(psi), 0.174);
  }
  return pool;
}

void HeightAt(benchmark::State& state, const Terrain& t) {
  const std::vector<Vec3> points = Points(1);
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3& p = points[i++ & (kPoolSize - 1)];
    benchmark::DoNotOptimize(t.HeightAt(p.x(), p.y()));
  }
}

void At(benchmark::State& state, const Terrain& t) {
  const std::vector<Vec3> points = Points(2);
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3& p = points[i++ & (kPoolSize - 1)];
    benchmark::DoNotOptimize(t.At(p.x(), p.y()));
  }
}

void SegmentHit(benchmark::State& state, const Terrain& t, const std::vector<Segment>& pool) {
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const Segment& s = pool[i++ & (kPoolSize - 1)];
    const auto hit = t.SegmentHit(s.a, s.b);
    hits += hit.has_value();
    benchmark::DoNotOptimize(hit);
  }
  state.counters["hit_fraction"] =
      static_cast<double>(hits) / static_cast<double>(state.iterations());
}

// One vehicle's wind step per iteration, cycling through a range's worth of vehicles (64)
// whose heights lie in [lo, hi] m above the terrain, at 60..300 m/s, in assorted attitudes.
void StepWind(benchmark::State& state, const environment::WeatherConfig& weather, double lo_m,
              double hi_m, bool manoeuvring = false) {
  const auto model = environment::WindModel::Make(weather);
  std::mt19937_64 random(4);
  std::uniform_real_distribution<double> height(lo_m, hi_m), speed(60.0, 300.0), angle(-3.0, 3.0);
  constexpr std::size_t kVehicles = 64;
  std::vector<environment::WindInput> inputs(kVehicles);
  std::vector<environment::TurbulenceState> states(kVehicles);
  for (std::size_t k = 0; k < kVehicles; ++k) {
    inputs[k].height_agl_m = height(random);
    inputs[k].airspeed_mps = speed(random);
    inputs[k].q_ned_from_body = math::Quat(Eigen::AngleAxisd(angle(random), Vec3::UnitZ()) *
                                           Eigen::AngleAxisd(0.3 * angle(random), Vec3::UnitY()) *
                                           Eigen::AngleAxisd(angle(random), Vec3::UnitX()));
    states[k] = environment::MakeTurbulenceState(2024, k);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & (kVehicles - 1);
    if (manoeuvring) {
      // Every vehicle accelerating at 5 m/s^2 and climbing or descending at 20 m/s,
      // which moves it through the filter table's buckets.
      environment::WindInput& in = inputs[k];
      in.airspeed_mps = in.airspeed_mps < 300.0 ? in.airspeed_mps + 0.005 : 60.0;
      in.height_agl_m = in.height_agl_m < hi_m ? in.height_agl_m + 0.02 : lo_m;
    }
    benchmark::DoNotOptimize(environment::StepWind(*model, inputs[k], states[k]));
  }
}

environment::WeatherConfig Weather(double wind_kts, environment::TurbulenceSeverity severity) {
  environment::WeatherConfig w;
  w.wind_speed_mps = wind_kts * 1852.0 / 3600.0;
  w.wind_from_rad = 4.0;
  w.turbulence = severity;
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  const Terrain dem = LoadSynthetic();
  const Terrain flat = *Terrain::Flat(200.0);
  const std::vector<Segment> high_steps =
      RoundSteps(dem, 1500.0, 3000.0, 1.1);  // above the highest ground
  const std::vector<Segment> low_steps = RoundSteps(dem, -0.3, 3.0, 1.1);  // some meet the ground
  const std::vector<Segment> sight_lines = RoundSteps(dem, 20.0, 300.0, 2000.0);

  benchmark::RegisterBenchmark("BM_HeightAt/dem", [&](benchmark::State& s) { HeightAt(s, dem); });
  benchmark::RegisterBenchmark("BM_HeightAt/flat", [&](benchmark::State& s) { HeightAt(s, flat); });
  benchmark::RegisterBenchmark("BM_At/dem", [&](benchmark::State& s) { At(s, dem); });
  benchmark::RegisterBenchmark("BM_SegmentHit/round_step_high",
                               [&](benchmark::State& s) { SegmentHit(s, dem, high_steps); });
  benchmark::RegisterBenchmark("BM_SegmentHit/round_step_low",
                               [&](benchmark::State& s) { SegmentHit(s, dem, low_steps); });
  benchmark::RegisterBenchmark("BM_SegmentHit/sight_line_2km",
                               [&](benchmark::State& s) { SegmentHit(s, dem, sight_lines); });
  using environment::TurbulenceSeverity;
  benchmark::RegisterBenchmark("BM_StepWind/moderate_low_3_300m", [](benchmark::State& s) {
    StepWind(s, Weather(15.0, TurbulenceSeverity::kModerate), 3.0, 300.0);
  });
  benchmark::RegisterBenchmark(
      "BM_StepWind/moderate_low_3_300m_manoeuvring", [](benchmark::State& s) {
        StepWind(s, Weather(15.0, TurbulenceSeverity::kModerate), 3.0, 300.0, /*manoeuvring=*/true);
      });
  benchmark::RegisterBenchmark("BM_StepWind/moderate_transition_305_610m", [](benchmark::State& s) {
    StepWind(s, Weather(15.0, TurbulenceSeverity::kModerate), 305.0, 609.0);
  });
  benchmark::RegisterBenchmark("BM_StepWind/moderate_high_610_12000m", [](benchmark::State& s) {
    StepWind(s, Weather(15.0, TurbulenceSeverity::kModerate), 610.0, 12000.0);
  });
  benchmark::RegisterBenchmark("BM_StepWind/turbulence_off", [](benchmark::State& s) {
    StepWind(s, Weather(15.0, TurbulenceSeverity::kNone), 3.0, 12000.0);
  });
  benchmark::RegisterBenchmark("BM_StepWind/calm", [](benchmark::State& s) {
    StepWind(s, Weather(0.0, TurbulenceSeverity::kNone), 3.0, 12000.0);
  });
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
