// Benchmarks of the software renderer: each project scene at 1280x720 and 1920x1080, lit,
// with 1 and 2 threads. Per frame: the time of each stage (set-up and binning, raster and
// G-buffer, light), triangles/s and pixels/s, and the triangles culled with their mesh's or
// cluster's box. Names: frame/<scene>/<W>x<H>/threads:<n>.
// Scenes are read from BOKEH_SCENE_DIR (the build's assets folder) or --scene-dir=DIR.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/renderer.h"
#include "engine/scene.h"

#ifndef BOKEH_SCENE_DIR
#define BOKEH_SCENE_DIR "assets"
#endif

namespace {

struct LoadedScene {
  std::string name;
  engine::Scene scene;
};

void frame_benchmark(benchmark::State& state, const LoadedScene* s, int width, int height,
                     int threads) {
  engine::Renderer renderer(s->scene, threads);
  engine::RenderSettings settings;
  settings.width = width;
  settings.height = height;
  engine::Frame frame;
  const engine::Camera camera = s->scene.camera.value_or(engine::Camera{});
  renderer.render(camera, settings, frame);  // warm: tile buffers, bins, page faults
  double setup = 0, raster = 0, light = 0;
  for (auto _ : state) {
    renderer.render(camera, settings, frame);
    benchmark::DoNotOptimize(frame.red());
    setup += renderer.stats().setup_ms;
    raster += renderer.stats().raster_ms;
    light += renderer.stats().light_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["setup_ms"] = setup / n;
  state.counters["raster_ms"] = raster / n;
  state.counters["light_ms"] = light / n;
  state.counters["triangles"] = static_cast<double>(renderer.stats().triangles_in);
  state.counters["drawn_triangles"] = static_cast<double>(renderer.stats().triangles_setup);
  state.counters["box_culled"] = static_cast<double>(renderer.stats().triangles_box_culled);
  state.counters["Mtriangles/s"] = benchmark::Counter(
      static_cast<double>(renderer.stats().triangles_in) * n * 1e-6, benchmark::Counter::kIsRate);
  state.counters["MP/s"] = benchmark::Counter(static_cast<double>(width) * height * n * 1e-6,
                                              benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = BOKEH_SCENE_DIR;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--scene-dir=", 0) == 0)
      dir = a.substr(12);
    else
      rest.push_back(argv[i]);
  }
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());

  std::vector<std::unique_ptr<LoadedScene>> scenes;
  for (const char* name : {"teapots", "atrium", "bokeh", "fence"}) {
    const std::filesystem::path path = std::filesystem::path(dir) / (std::string(name) + ".glb");
    auto s = std::make_unique<LoadedScene>();
    s->name = name;
    try {
      s->scene = engine::load_gltf(path.string());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "engine_bench: skipping %s: %s\n", path.string().c_str(), e.what());
      continue;
    }
    scenes.push_back(std::move(s));
  }
  if (scenes.empty()) {
    std::fprintf(stderr, "engine_bench: no scenes found in %s (build the 'scenes' target)\n",
                 dir.c_str());
    return 1;
  }
  const int sizes[][2] = {{1280, 720}, {1920, 1080}};
  for (const auto& s : scenes)
    for (const auto& size : sizes)
      for (const int threads : {1, 2}) {
        const std::string bench_name = "frame/" + s->name + "/" + std::to_string(size[0]) + "x" +
                                       std::to_string(size[1]) +
                                       "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(bench_name.c_str(), frame_benchmark, s.get(), size[0], size[1],
                                     threads)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond)
            ->MinTime(0.5);
      }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
