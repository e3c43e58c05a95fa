// The Utah teapot, tessellated from Newell's 32 bicubic Bezier patches.
#pragma once

#include "mesh.h"

namespace scenes {

// Height of the teapot in the patch data's own units (bottom at 0, lid knob at 3.15).
inline constexpr float kTeapotDataHeight = 3.15f;

// The teapot standing on y = 0, +Y up, spout towards +X, handle towards -X, height `height`
// metres. Each patch becomes steps x steps quads; the collapsed triangles at the lid knob and
// the bottom centre are dropped. Normals come from the patch derivatives, so they are smooth
// across patch seams. UVs: the patch parameters (s, t) in [0, 1] per patch.
MeshData make_teapot(int steps, float height);

}  // namespace scenes
