// Benchmarks of the software renderer: each project scene at 1280x720 and 1920x1080, lit,
// with 1 and 2 threads. Per frame: the time of each stage (set-up and binning, raster and
// G-buffer, light), triangles/s and pixels/s, and the triangles culled with their mesh's or
// cluster's box. Names: frame/<scene>/<W>x<H>/threads:<n>.
// Cost against work (README, "The renderer's cost against work"), 1 thread, one thing varied
// at a time: work/pixels/<W>x<H> (the atrium), work/lamps/<k> (the atrium lit by k of its
// lamps alone, 1280x720) and work/triangles/<n> (a lit plane filling the view, cut into n
// triangles, 1280x720).
// Scenes are read from BOKEH_SCENE_DIR (the build's assets folder) or --scene-dir=DIR.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/renderer.h"
#include "engine/scene.h"

#include <glm/glm.hpp>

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

// A plane filling a 1280x720 view 2 m away, cut into about n triangles (a grid of squares
// halved), lit by one directional light: the triangles change, the pixels do not.
LoadedScene plane_of_triangles(int n) {
  LoadedScene s;
  s.name = "plane";
  const int cells = std::max(1, static_cast<int>(std::lround(std::sqrt(n / 2.0))));
  engine::Mesh mesh;
  const float half_w = 2.0f * std::tan(0.4f) * (16.0f / 9.0f) * 1.05f;
  const float half_h = 2.0f * std::tan(0.4f) * 1.05f;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const float u = static_cast<float>(i) / cells, v = static_cast<float>(j) / cells;
      mesh.positions.emplace_back(-half_w + 2 * half_w * u, -half_h + 2 * half_h * v, -2.0f);
      mesh.normals.emplace_back(0.0f, 0.0f, 1.0f);
    }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i)
      mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j),
                                               at(i + 1, j + 1), at(i, j + 1)});
  s.scene.meshes.push_back(std::move(mesh));
  engine::Light sun;
  sun.type = engine::LightType::Directional;
  sun.direction = glm::normalize(glm::vec3(0.2f, -0.3f, -1.0f));
  s.scene.lights.push_back(sun);
  s.scene.camera = engine::Camera{};  // at the origin looking down -Z, 0.8 rad vertically
  return s;
}

// The atrium lit by k of its twelve lamps (point lights, 16 m range) alone.
LoadedScene with_lamps(const LoadedScene& atrium, int k) {
  LoadedScene s{atrium.name + "-lamps", atrium.scene};
  s.scene.lights.clear();
  for (const engine::Light& l : atrium.scene.lights)
    if (l.type == engine::LightType::Point && static_cast<int>(s.scene.lights.size()) < k)
      s.scene.lights.push_back(l);
  return s;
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
  // Cost against work: one thing varied at a time, 1 thread.
  std::vector<std::unique_ptr<LoadedScene>> work;
  const LoadedScene* atrium = nullptr;
  for (const auto& s : scenes)
    if (s->name == "atrium") atrium = s.get();
  const auto add_work = [&](const std::string& name, const LoadedScene* s, int w, int h) {
    benchmark::RegisterBenchmark(name.c_str(), frame_benchmark, s, w, h, 1)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.3);
  };
  if (atrium != nullptr) {
    for (const auto& [w, h] : {std::pair{640, 360}, std::pair{960, 540}, std::pair{1280, 720},
                               std::pair{1600, 900}, std::pair{1920, 1080}})
      add_work("work/pixels/" + std::to_string(w) + "x" + std::to_string(h), atrium, w, h);
    for (const int k : {0, 3, 6, 9, 12}) {
      work.push_back(std::make_unique<LoadedScene>(with_lamps(*atrium, k)));
      add_work("work/lamps/" + std::to_string(k), work.back().get(), 1280, 720);
    }
  }
  for (const int n : {2000, 20000, 80000, 200000, 500000}) {
    work.push_back(std::make_unique<LoadedScene>(plane_of_triangles(n)));
    add_work("work/triangles/" + std::to_string(n), work.back().get(), 1280, 720);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
