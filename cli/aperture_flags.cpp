#include "aperture_flags.h"

#include <cmath>

namespace dofcli {

std::vector<Flag> aperture_flags(const std::string& group) {
  return {
      {"aperture-blades", "N", "0",
       "aperture shape: 0 a circle, 3..16 a regular polygon of N blades (Blender's blades)", group},
      {"aperture-rotation", "DEG", "0",
       "the polygon turned counter-clockwise; at 0 a flat side faces right: a far highlight's "
       "disc shows the aperture upright, a near one's turned 180 deg",
       group},
      {"aperture-ratio", "R", "1",
       "anamorphic: the aperture squeezed horizontally by R (Blender's aperture ratio), 1..4",
       group},
  };
}

base::Aperture parse_aperture(const Args& args) {
  base::Aperture a;
  a.blades = args.integer("aperture-blades");
  if (a.blades != 0 && (a.blades < 3 || a.blades > 16))
    throw UsageError("--aperture-blades must be 0 (a circle) or 3..16");
  a.rotation_deg = args.number("aperture-rotation");
  if (!std::isfinite(a.rotation_deg)) throw UsageError("--aperture-rotation must be finite");
  a.ratio = args.number("aperture-ratio");
  if (!(a.ratio >= 1.0f && a.ratio <= 4.0f)) throw UsageError("--aperture-ratio must be 1..4");
  return a;
}

std::string describe_aperture(const base::Aperture& a) {
  std::string out = a.blades == 0 ? "round" : std::to_string(a.blades) + " blades";
  if (a.blades != 0 && a.rotation_deg != 0.0f)
    out += " at " + format_number(a.rotation_deg) + " deg";
  if (a.ratio != 1.0f) out += ", ratio " + format_number(a.ratio);
  return out;
}

}  // namespace dofcli
