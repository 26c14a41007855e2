// Runs the goalbench command line in-process and captures what it prints.
#pragma once

#include "goalbench/cli/cli.hpp"

#include <sstream>
#include <string>
#include <vector>

namespace goalbench::cli::testing {

struct Result {
  int code = -1;
  std::string out, err;
};

inline Result run(std::vector<std::string> args) {
  args.insert(args.begin(), "goalbench");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::ostringstream out, err;
  Result r;
  r.code = run_cli(static_cast<int>(args.size()), argv.data(), out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

}  // namespace goalbench::cli::testing
