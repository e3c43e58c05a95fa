// Command-line flags for the dof subcommands: a declared table per subcommand, parsed from
// "--flag value" or "--flag=value", with help generated from the same table.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace dofcli {

// Bad command line: exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The command line was fine but the work failed (files, data): exit status 1.
struct RuntimeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Flag {
  std::string name;      // without the leading "--"
  std::string value;     // placeholder naming the value and its unit ("MM"); empty: a switch
  std::string fallback;  // the default as help shows it; empty: required or no default
  std::string help;
  std::string group = {};  // help heading; a new heading starts where it changes
};

class Args {
 public:
  explicit Args(std::vector<Flag> flags) : flags_(std::move(flags)) {}

  // Throws UsageError on an unknown flag, a missing value, a value given to a switch or a
  // stray positional argument. "--help" or "-h" anywhere sets help_requested() and nothing else.
  void parse(std::span<const std::string> argv);
  bool help_requested() const { return help_; }

  bool has(const std::string& name) const;              // given on the command line
  std::string text(const std::string& name) const;      // the value given, else the default
  std::string required(const std::string& name) const;  // UsageError when not given
  float number(const std::string& name) const;          // finite float, UsageError otherwise
  int integer(const std::string& name) const;

  // "usage" line, description, then every flag with its placeholder, help and default.
  std::string help(const std::string& usage, const std::string& description) const;

 private:
  const Flag* find(const std::string& name) const;
  const Flag& declared(const std::string& name) const;
  std::vector<Flag> flags_;
  std::vector<std::pair<std::string, std::string>> given_;  // name, value ("" for switches)
  bool help_ = false;
};

// "%g"-style shortest form for defaults in help text: 50, 0.5, 2.
std::string format_number(double v);

}  // namespace dofcli
