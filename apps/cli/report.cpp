// goalbench report: the figure grid, the tables and index.html of sweeps (drawn by scripts/report.py).
#include "commands.hpp"

#include <filesystem>

namespace goalbench::cli {

int run_report(const ReportOptions& o, std::ostream& out, std::ostream&) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec || !fs::is_directory(o.out_dir)) throw std::runtime_error("cannot create the report folder '" + o.out_dir + "'");
  std::vector<std::string> options = {"--reach", std::to_string(o.reach)};
  if (!o.title.empty()) options.insert(options.end(), {"--title", o.title});
  if (!o.table_steps.empty()) options.insert(options.end(), {"--at", join_steps(o.table_steps)});
  std::string source;
  for (const std::string& d : o.dirs)
    if (fs::exists(fs::path(d) / "sweep.json")) {
      if (!source.empty()) source += ", ";
      source += d + "/sweep.json";
    }
  if (!source.empty()) options.insert(options.end(), {"--source", source});
  out << run_report_script(o.out_dir, o.dirs, options);
  out << "wrote " << o.out_dir << "/index.html, grid.png, grid.svg, summary.md, summary.csv, comparisons.md, "
      << "comparisons.csv\n";
  return 0;
}

}  // namespace goalbench::cli
