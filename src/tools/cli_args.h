// The command-line conventions every offline tool shares: `--name VALUE` options, `-h`/`--help`
// prints the usage on stdout (exit 0); a bad option prints "<tool>: <option>: <reason>" and the
// usage on stderr (exit 1); any other error prints "<tool>: <reason>" (exit 1).
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace humanoid_mldof {
namespace tools {

/// A command-line mistake: the tool prints the message and its usage, exit code 1.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Walks argv once. next() stops on -h/--help (the tool prints its usage and exits 0).
class Args {
 public:
  Args(int argc, char** argv) : argc_(argc), argv_(argv) {}

  /// Moves to the next argument; false when none is left.
  bool next();
  /// The current argument.
  const std::string& arg() const { return arg_; }
  bool is(const char* option) const { return arg_ == option; }
  /// True for an argument that is not an option (does not start with '-').
  bool positional() const { return arg_.empty() || arg_[0] != '-'; }

  /// The value after the current option (WHAT names it in the error when it is missing).
  std::string value(const char* what = "VALUE");
  /// The value as a number (strtod syntax, the whole string).
  double number(const char* what = "X");
  /// The value as a whole number in [lo, hi].
  long long integer(long long lo, long long hi, const char* what = "N");

  /// Throws the UsageError "<current option>: <message>".
  [[noreturn]] void fail(const std::string& message) const;
  /// Throws the UsageError for an option no tool branch took.
  [[noreturn]] void unknown() const;

 private:
  int argc_;
  char** argv_;
  int i_ = 0;
  std::string arg_;
};

/// Runs body(args) with the shared conventions above; returns the process exit code.
int runTool(const char* tool, const char* usage, int argc, char** argv,
            const std::function<int(Args&)>& body);

}  // namespace tools
}  // namespace humanoid_mldof
