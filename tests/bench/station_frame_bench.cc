// Speed of the station's frame: the out-the-window scene at 1280x720 in SDL's offscreen
// context (llvmpipe here: no GPU), with N aircraft around the viewer and M tracers in
// flight, plus the F-16 HUD, under a clear sky or a cloud deck of K oktas 1 km above
// (base 2500 m, tops 3500 m; the viewer at 1500 m); glFinish ends each frame so that the renderer's work, not
// only its command submission, is timed. Run on demand (docs/PERFORMANCE.md), each
// configuration in its own process (in one process a configuration measured after
// another ran up to three times slower: llvmpipe keeps state from the first):
//   for f in /0/0/0/ /0/0/5/ /0/0/8/ /50/0/0/ /50/2000/0/ /200/2000/0/; do
//     build/release/bin/sortie_station_bench --benchmark_filter=$f; done
#include <benchmark/benchmark.h>

#include <epoxy/gl.h>
#include <imgui.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "client/station/camera.h"
#include "client/station/gl_window.h"
#include "client/station/hud.h"
#include "client/station/overlay.h"
#include "client/station/scene_renderer.h"
#include "shared/geometry/target_meshes.h"
#include "shared/math/rotation.h"

namespace {

using namespace sortie;
using namespace sortie::station;

struct Context {
  std::unique_ptr<GlWindow> window;
  std::unique_ptr<environment::Terrain> terrain;
  std::unique_ptr<SceneRenderer> renderer;
  std::unique_ptr<Overlay> overlay;
};

Context& Gl() {
  static Context c = [] {
    Context c;
    auto w = GlWindow::Open({1280, 720, true, false, "bench"});
    if (!w) {
      std::fprintf(stderr, "%s\n", w.error().message.c_str());
      std::exit(1);
    }
    c.window = std::move(*w);
    c.terrain = std::make_unique<environment::Terrain>(*environment::Terrain::Flat(0.0));
    c.renderer = std::move(*SceneRenderer::Create(*c.terrain));
    for (auto name : geometry::TargetMeshNames()) c.renderer->AddMesh(std::string(name), *geometry::LoadTargetMesh(name));
    c.overlay = std::move(*Overlay::Create(*c.window));
    std::fprintf(stderr, "renderer: %s\n", c.window->Renderer().c_str());
    return c;
  }();
  return c;
}

void BM_StationFrame(benchmark::State& bench) {
  Context& c = Gl();
  const int aircraft = static_cast<int>(bench.range(0)), tracers = static_cast<int>(bench.range(1));
  const int oktas = static_cast<int>(bench.range(2));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ViewTarget own;
  own.position_ned_m = math::Vec3(0.0, 0.0, -1500.0);
  own.q_ned_from_body = math::QuatFromEuler({0.3, 0.05, 0.2});
  own.velocity_ned_mps = own.q_ned_from_body * math::Vec3(200.0, 0.0, 0.0);
  SceneFrame frame;
  frame.camera = MakeCamera(View::kCockpit, own, ViewOptions{}, 60.0 * 3.14159265 / 180.0);
  frame.clouds = {oktas, 2500.0, 3500.0};
  // Aircraft ahead within 3 km (most in view), the tracers in streams ahead of them.
  for (int i = 0; i < aircraft; ++i)
    frame.objects.push_back({i % 2 ? "f16" : "c172", own.position_ned_m + math::Vec3(1500 + 1500 * unit(rng), 1500 * unit(rng), 300 * unit(rng)),
                             math::QuatFromEuler({unit(rng), 0.1 * unit(rng), 3 * unit(rng)}), {0.55f, 0.57f, 0.62f}});
  for (int i = 0; i < tracers; ++i) {
    const math::Vec3 p = own.position_ned_m + math::Vec3(800 + 2000 * (unit(rng) + 1), 800 * unit(rng), 200 * unit(rng));
    const math::Vec3 v = math::Vec3(1000.0, 30 * unit(rng), 10 * unit(rng));
    frame.lines.push_back({p - 0.015 * v, p, {1.0f, 0.85f, 0.35f}});
  }
  HudInfo hud;
  hud.flight.position_ned_m = own.position_ned_m;
  hud.flight.q_ned_from_body = own.q_ned_from_body;
  hud.flight.velocity_ned_mps = own.velocity_ned_mps;
  hud.flight.calibrated_airspeed_mps = 180.0;
  const auto draw_frame = [&] {
    c.renderer->Draw(frame, 1280, 720);
    ImDrawList& draw = c.overlay->Frame();
    DrawFighterHud(draw, c.overlay->Font(), frame.camera, hud, 1280, 720);
    c.overlay->Render();
    glFinish();
    c.window->Swap();
  };
  // llvmpipe compiles its shader variants on first use: not part of a frame's cost.
  for (int i = 0; i < 60; ++i) draw_frame();
  for (auto _ : bench) draw_frame();
  bench.counters["fps"] = benchmark::Counter(static_cast<double>(bench.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StationFrame)->Args({0, 0, 0})->Args({0, 0, 5})->Args({0, 0, 8})->Args({50, 0, 0})->Args({50, 0, 8})
    ->Args({50, 2000, 0})->Args({200, 2000, 0})->Unit(benchmark::kMillisecond)
    ->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
