// dof: depth of field on colour + depth images, git-style subcommands.
// Exit status: 0 success, 1 runtime failure (files, data), 2 usage error.
#include <array>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "postfx/methods.h"

namespace {

using dofcli::Subcommand;

constexpr std::array<Subcommand, 8> kSubcommands = {{
    {"render", "render a glTF scene on the CPU: linear colour + depth (metres) EXR for apply",
     dofcli::run_render},
    {"truth", "the thin-lens ground truth of a glTF scene (accumulated over the aperture)",
     dofcli::run_truth},
    {"eval", "time and score every method and preset against the ground truth; CSV, JSON, SVG",
     dofcli::run_eval},
    {"apply", "depth of field on a colour image + depth map, writes EXR or tone-mapped PNG/JPEG",
     dofcli::run_apply},
    {"kernel", "print the circular kernel's weights and measured quality as CSV",
     dofcli::run_kernel},
    {"example", "ray-cast the project's example frame: linear colour EXR + depth EXR (metres)",
     dofcli::run_example},
    {"convert", "convert an image: EXR stays linear, PNG/JPEG/TIFF is tone-mapped and sRGB",
     dofcli::run_convert},
    {"gl-info", "the GL path's context (headless EGL): GL_RENDERER, GL_VERSION, or why none",
     dofcli::run_gl_info},
}};

void print_help(std::FILE* to) {
  std::fprintf(to,
               "usage: dof SUBCOMMAND [flags]   (dof SUBCOMMAND --help for its flags)\n\n"
               "Real-time depth of field (%s) on any linear HDR colour + depth pair.\n\n"
               "Subcommands:\n",
               postfx::method_names().c_str());
  for (const Subcommand& s : kSubcommands) std::fprintf(to, "  %-9s %s\n", s.name, s.summary);
  std::fprintf(to, "  %-9s %s\n", "help", "this list, or `dof help SUBCOMMAND` for its flags");
  std::fprintf(to, "\nExit status: 0 success, 1 runtime failure (files, data), 2 usage error.\n");
}

// Errors are one line: any newline inside a library's message becomes "; ".
std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (std::size_t p; (p = s.find('\n')) != std::string::npos;) s.replace(p, 1, "; ");
  return s;
}

int report(const std::string& who, const std::string& message, int status) {
  std::fprintf(stderr, "%s: error: %s\n", who.c_str(), one_line(message).c_str());
  return status;
}

const Subcommand* find_subcommand(const std::string& name) {
  for (const Subcommand& s : kSubcommands)
    if (name == s.name) return &s;
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    print_help(stderr);
    return 2;
  }
  std::string name = args[0];
  if (name == "--help" || name == "-h") {
    print_help(stdout);
    return 0;
  }
  if (name == "help") {
    if (args.size() == 1) {
      print_help(stdout);
      return 0;
    }
    name = args[1];  // dof help SUB == dof SUB --help
    args = {name, "--help"};
  }
  const Subcommand* sub = find_subcommand(name);
  if (!sub) return report("dof", "unknown subcommand '" + name + "' (see dof --help)", 2);
  const std::string who = std::string("dof ") + sub->name;
  try {
    return sub->run(std::span<const std::string>(args).subspan(1));
  } catch (const dofcli::UsageError& e) {
    return report(who, std::string(e.what()) + " (see " + who + " --help)", 2);
  } catch (const dofcli::RuntimeError& e) {
    return report(who, e.what(), 1);
  } catch (const std::bad_alloc&) {
    return report(who, "out of memory", 1);
  } catch (const std::exception& e) {
    return report(who, e.what(), 1);
  }
}
