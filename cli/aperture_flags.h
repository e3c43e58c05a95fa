// The aperture-shape flags that dof apply, dof truth and dof render share, named as Blender
// names its camera's: --aperture-blades, --aperture-rotation, --aperture-ratio.
#pragma once

#include <string>
#include <vector>

#include "args.h"
#include "base/lens.h"

namespace dofcli {

std::vector<Flag> aperture_flags(const std::string& group);
// The shape the flags ask for; UsageError on a value out of range.
base::Aperture parse_aperture(const Args& args);
// "round", "6 blades at 15 deg", "round, ratio 1.5": for what a command prints.
std::string describe_aperture(const base::Aperture& a);

}  // namespace dofcli
