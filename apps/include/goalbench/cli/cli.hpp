// The `goalbench` command line, callable in-process (the executable is a thin main around it).
#pragma once

#include <ostream>

namespace goalbench::cli {

// Parses argv (argv[0] is the program name) and runs the chosen command, writing its output to
// `out` and diagnostics to `err`. Never throws. Returns the exit code: 0 on success (and for
// --help), 2 for a usage error (bad or missing options), 1 for a runtime error (an unknown task
// id, an unreadable or malformed file, a failure while running). Every error is reported as one
// line "goalbench: error: ..." on `err`.
int run_cli(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace goalbench::cli
