// The thin-lens ground truth behind a cache: dof truth and dof eval render the same truth for
// the same scene, camera, lens and size, so a second request (by either) is a file read.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/renderer.h"
#include "engine/thin_lens.h"

namespace dofcli {

// ~/.cache/bokeh/truth (or $XDG_CACHE_HOME/bokeh/truth).
std::filesystem::path default_truth_cache_dir();

// The FNV-1a hash of a scene file's bytes: part of every cache key, read once per scene.
std::uint64_t scene_file_hash(const std::string& path);

struct TruthRequest {
  std::uint64_t scene_hash;  // scene_file_hash() of the scene the renderer draws
  engine::Camera camera;
  engine::RenderSettings settings;  // width, height, shading, exposure count
  engine::ThinLensSettings lens;
};

// The cache file for a request (it may not exist yet).
std::filesystem::path truth_cache_file(const std::filesystem::path& dir, const TruthRequest& r);

// The truth from the cache when it is there (and use_cache), else rendered with `renderer`
// (which must draw the request's scene), with progress on stderr under `label`, and stored.
// *from_cache tells which. A cache that cannot be written is a warning, not an error.
engine::Frame cached_truth(engine::Renderer& renderer, const TruthRequest& request,
                           const std::filesystem::path& cache_dir, bool use_cache,
                           const std::string& label, bool* from_cache = nullptr);

// Whether the cache file for `r` exists, reads back whole and matches its stored checksum.
bool truth_cache_entry_intact(const std::filesystem::path& file, const TruthRequest& r);

// Copies through a temporary name next to `to`, so a reader never sees half a file.
void copy_atomically(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace dofcli
