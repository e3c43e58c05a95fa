// The dof subcommands. Each takes the arguments after its name and returns the exit status;
// it throws UsageError (status 2) or RuntimeError (status 1), which main() reports as
// "dof SUB: error: MESSAGE" on one line of stderr.
#pragma once

#include <span>
#include <string>

namespace dofcli {

using Command = int (*)(std::span<const std::string> args);

struct Subcommand {
  const char* name;
  const char* summary;
  Command run;
};

int run_apply(std::span<const std::string> args);
int run_kernel(std::span<const std::string> args);
int run_example(std::span<const std::string> args);
int run_convert(std::span<const std::string> args);
int run_render(std::span<const std::string> args);
int run_truth(std::span<const std::string> args);
int run_eval(std::span<const std::string> args);
int run_gl_info(std::span<const std::string> args);

}  // namespace dofcli
