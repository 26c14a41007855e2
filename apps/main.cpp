// goalbench: the command line. All the work is in goalbench_cli (run_cli).
#include "goalbench/cli/cli.hpp"

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  try {
    const int code = goalbench::cli::run_cli(argc, argv, std::cout, std::cerr);
    std::cout.flush();
    return code;
  } catch (const std::exception& e) {
    std::cerr << "goalbench: error: " << e.what() << '\n';
  } catch (...) {
    std::cerr << "goalbench: error: unknown exception\n";
  }
  return 1;
}
