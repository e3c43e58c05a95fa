// make_scenes: writes the project's glTF 2.0 scenes (.glb) and checks them by reloading.
// Run at build time by the `scenes` target; nothing it writes is committed.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scenes.h"
#include "verify.h"

namespace {

void print_help() {
  std::printf(
      "usage: make_scenes [--out DIR] [SCENE...]\n"
      "       make_scenes --verify FILE.glb...\n"
      "\n"
      "Writes the project's glTF 2.0 binary scenes (SCENE.glb) into DIR (default: the\n"
      "current directory), each reloaded and checked after writing. With no SCENE, writes\n"
      "all of them. Output is deterministic: the same bytes on every run.\n"
      "\n"
      "  --out DIR      where to write the .glb files (created if missing)\n"
      "  --verify FILE  reload each FILE with tinygltf and check it; writes nothing\n"
      "  --list         print the scene names\n"
      "  --help         this text\n"
      "\n"
      "Scenes:\n");
  for (const scenes::SceneEntry& s : scenes::all_scenes()) {
    std::printf("  %-9s %s\n", std::string(s.name).c_str(), std::string(s.description).c_str());
  }
}

// Prints the problems; returns whether the file passed.
bool report_problems(const std::string& path, const scenes::VerifyReport& report) {
  for (const std::string& p : report.problems)
    std::fprintf(stderr, "%s: %s\n", path.c_str(), p.c_str());
  return report.ok();
}

int verify_files(const std::vector<std::string>& files) {
  int failures = 0;
  for (const std::string& f : files) {
    const scenes::VerifyReport r = scenes::verify_glb(f);
    if (!report_problems(f, r)) {
      ++failures;
      continue;
    }
    std::printf("%s: ok, %zu triangles, %zu primitives, %zu materials, %zu textures, %zu lights\n",
                f.c_str(), r.triangles, r.primitives, r.materials, r.textures, r.lights);
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir = ".";
  std::vector<std::string> names, verify;
  bool verify_mode = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      print_help();
      return 0;
    } else if (arg == "--list") {
      for (const scenes::SceneEntry& s : scenes::all_scenes())
        std::printf("%s\n", std::string(s.name).c_str());
      return 0;
    } else if (arg == "--out") {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "make_scenes: --out needs a directory\n");
        return 2;
      }
      out_dir = argv[++i];
    } else if (arg == "--verify") {
      verify_mode = true;
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "make_scenes: unknown option %s (try --help)\n", argv[i]);
      return 2;
    } else if (verify_mode) {
      verify.emplace_back(arg);
    } else {
      names.emplace_back(arg);
    }
  }
  if (verify_mode) {
    if (verify.empty()) {
      std::fprintf(stderr, "make_scenes: --verify needs at least one file\n");
      return 2;
    }
    return verify_files(verify);
  }

  std::vector<const scenes::SceneEntry*> selected;
  for (const scenes::SceneEntry& s : scenes::all_scenes()) {
    if (names.empty()) selected.push_back(&s);
  }
  for (const std::string& n : names) {
    const scenes::SceneEntry* found = nullptr;
    for (const scenes::SceneEntry& s : scenes::all_scenes()) {
      if (s.name == n) found = &s;
    }
    if (!found) {
      std::fprintf(stderr, "make_scenes: no scene named %s (try --list)\n", n.c_str());
      return 2;
    }
    selected.push_back(found);
  }

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "make_scenes: cannot create %s: %s\n", out_dir.c_str(),
                 ec.message().c_str());
    return 1;
  }
  int failures = 0;
  for (const scenes::SceneEntry* s : selected) {
    const auto start = std::chrono::steady_clock::now();
    scenes::GltfBuilder builder{std::string(s->name)};
    s->build(builder);
    const std::string path =
        (std::filesystem::path(out_dir) / (std::string(s->name) + ".glb")).string();
    std::string error;
    if (!builder.write_glb(path, &error)) {
      std::fprintf(stderr, "make_scenes: %s: %s\n", path.c_str(), error.c_str());
      ++failures;
      continue;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const scenes::VerifyReport check = scenes::verify_glb(path);
    if (!report_problems(path, check)) {
      ++failures;
      continue;
    }
    const scenes::SceneStats& st = builder.stats();
    std::printf(
        "%-12s %7zu triangles, %2zu materials, %2zu textures, %2zu lights, %6.0f KiB, %.2f s\n",
        (std::string(s->name) + ".glb").c_str(), st.triangles, st.materials, st.textures, st.lights,
        static_cast<double>(std::filesystem::file_size(path)) / 1024.0, seconds);
  }
  return failures == 0 ? 0 : 1;
}
