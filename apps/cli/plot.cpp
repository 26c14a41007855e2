// goalbench plot: learning curves of run directories (drawn by scripts/plot_learning.py).
#include "commands.hpp"

#include <filesystem>

namespace goalbench::cli {

int run_plot(const PlotOptions& o, std::ostream& out, std::ostream&) {
  namespace fs = std::filesystem;
  for (const std::string& dir : o.run_dirs) {
    learner::read_run_config(dir);  // throws naming the file if it is not a run directory
    if (!fs::is_regular_file(fs::path(dir) / "metrics.csv"))
      throw std::runtime_error("'" + dir + "' has no metrics.csv (not a run directory of 'goalbench train')");
  }
  const fs::path output(o.out);
  if (output.extension() != ".png" && output.extension() != ".svg" && output.extension() != ".pdf")
    throw UsageError("--out '" + o.out + "' must end in .png, .svg or .pdf");
  if (!output.parent_path().empty() && !fs::is_directory(output.parent_path()))
    throw std::runtime_error("cannot write '" + o.out + "': no folder '" + output.parent_path().string() + "'");
  std::vector<std::string> options;
  if (!o.title.empty()) options = {"--title", o.title};
  if (!o.table_steps.empty()) options.insert(options.end(), {"--at", join_steps(o.table_steps)});
  if (o.reach) options.insert(options.end(), {"--reach", std::to_string(*o.reach)});
  out << run_plot_script("plot_learning.py", output, o.run_dirs, options);
  out << "wrote " << o.out << '\n';
  return 0;
}

}  // namespace goalbench::cli
