// Architectural pieces and props shared by the scenes: classical columns, arch bays,
// balusters, cloth banners, potted plants, pedestals.
#pragma once

#include <cstdint>

#include "mesh.h"

namespace scenes {

// A column standing on y = 0: square plinth, moulded base, a shaft of radius `radius` with a
// slight entasis, a capital (astragal, echinus) and a square abacus; `height` overall.
// UVs: u around (twice), v up in metres times uv_per_metre; the boxes use world UVs.
MeshData make_column(float height, float radius, int segments, float uv_per_metre);

// Half-width of a column's abacus (and plinth) for a shaft of radius r.
inline float column_abacus_half_width(float radius) {
  return 1.45f * radius;
}

// A wall pierced by a semicircular arch, in a local frame: x in [-width/2, width/2],
// y from spring_y (the springing line, where the arch starts) to top_y, z in
// [-thickness/2, thickness/2]. The arch of radius `radius` is centred at (0, spring_y). Emits
// the two faces (normals +Z and -Z) and the intrados (the curved underside); the ends, the
// top and the strips under the springing are left out because neighbours cover them.
MeshData make_arch_bay(float width, float spring_y, float top_y, float radius, float thickness,
                       int arc_segments, float uv_per_metre);

// A turned baluster of the given height on y = 0 (vase profile).
MeshData make_baluster(float height, int segments);

// A hanging cloth: top edge from `top_left` along `across` (its length is the width),
// hanging `length` metres straight down, the front facing `front` (unit, horizontal).
// Billows towards the front and ripples a little; cells_u x cells_v quads. UV (0,0) at the top
// left, (1,1) at the bottom right. Normals recomputed from the displaced surface.
MeshData make_banner(const glm::vec3& top_left, const glm::vec3& across, float length,
                     const glm::vec3& front, int cells_u, int cells_v, std::uint64_t seed);

// A terracotta pot standing on y = 0 with a soil disc inside (separate meshes, as they have
// different materials). radius: at the rim.
MeshData make_pot(float radius, float height, int segments);
MeshData make_soil(float radius, float y, int segments);

// A clump of bent leaf strips rising from (0, base_y, 0): each leaf is a quad strip textured
// with the whole leaf image (u across, v from tip 0 to stem 1), arching out and drooping.
MeshData make_leaves(int count, float leaf_length, float leaf_width, float base_y,
                     std::uint64_t seed);

// A round stone pedestal (a short column with mouldings) on y = 0, its top at `height`.
MeshData make_pedestal(float height, float radius, int segments);

}  // namespace scenes
