// Fuzz target: the dof command-line flag parser (dofcli::Args) on a flag table like the
// subcommands' (switches, valued flags, defaults), then every accessor; arguments are the
// input split at newlines. UsageError is the expected answer to a bad command line.
#include <cstdint>
#include <string>
#include <vector>

#include "args.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> argv(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      argv.emplace_back();
    } else {
      argv.back() += static_cast<char>(data[i]);
    }
  }
  dofcli::Args args({{"color", "FILE", "", "colour", "Input"},
                     {"depth", "FILE[:CHANNEL]", "", "depth", "Input"},
                     {"focal-length", "MM", "50", "lens", "Lens"},
                     {"width", "PX", "1280", "width", "Image"},
                     {"half", "", "", "half floats", "Output"},
                     {"method", "NAME", "circular", "method", "Blur"}});
  try {
    args.parse(argv);
    if (args.help_requested()) (void)args.help("usage: dof fuzz", "fuzzing");
    for (const char* name : {"color", "depth", "method"}) (void)args.text(name);
    try {
      (void)args.number("focal-length");
    } catch (const dofcli::UsageError&) {
    }
    try {
      (void)args.integer("width");
    } catch (const dofcli::UsageError&) {
    }
    (void)args.has("half");
    (void)args.required("color");
  } catch (const dofcli::UsageError&) {
  }
  return 0;
}
