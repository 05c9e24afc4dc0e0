#include "cli_args.h"

#include <cmath>
#include <cstdlib>
#include <iostream>

namespace humanoid_mldof {
namespace tools {

namespace {

// -h/--help: unwinds to runTool, which prints the usage on stdout.
struct HelpRequested {};

}  // namespace

bool Args::next() {
  if (++i_ >= argc_) return false;
  arg_ = argv_[i_];
  if (arg_ == "-h" || arg_ == "--help") throw HelpRequested{};
  return true;
}

std::string Args::value(const char* what) {
  if (i_ + 1 >= argc_) fail(std::string("missing value ") + what);
  return argv_[++i_];
}

double Args::number(const char* what) {
  const std::string v = value(what);
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0') fail("expected a number, got '" + v + "'");
  return d;
}

long long Args::integer(long long lo, long long hi, const char* what) {
  const std::string v = value(what);
  std::size_t used = 0;
  long long n = 0;
  try {
    n = std::stoll(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (v.empty() || used != v.size() || n < lo || n > hi)
    fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" +
         v + "'");
  return n;
}

void Args::fail(const std::string& message) const { throw UsageError(arg_ + ": " + message); }

void Args::unknown() const {
  throw UsageError(positional() ? "unexpected argument '" + arg_ + "'"
                                : "unknown option '" + arg_ + "'");
}

int runTool(const char* tool, const char* usage, int argc, char** argv,
            const std::function<int(Args&)>& body) {
  try {
    Args args(argc, argv);
    return body(args);
  } catch (const HelpRequested&) {
    std::cout << usage;
    return 0;
  } catch (const UsageError& e) {
    std::cerr << tool << ": " << e.what() << "\n" << usage;
    return 1;
  } catch (const std::exception& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tools
}  // namespace humanoid_mldof
