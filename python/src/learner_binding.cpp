// Policies (scripted, random, zero, trained), the training options' table and the command line, for
// goalbench.train / goalbench.load_policy (goalbench/_learner.py).
#include "arrays.hpp"

#include "goalbench/cli/cli.hpp"
#include "goalbench/curriculum/curriculum.hpp"
#include "goalbench/learner/replay_buffer.hpp"
#include "goalbench/learner/trainer.hpp"
#include "goalbench/tasks/registry.hpp"

#include <pybind11/stl.h>

#include <iostream>
#include <sstream>
#include <streambuf>

namespace goalbench::python {
namespace {

// A policy and the spec of the task it acts on.
struct PyPolicy {
  std::unique_ptr<tasks::Policy> policy;
  tasks::TaskSpec spec;

  // obs: {"observation", "achieved_goal", "desired_goal"}, one (1-D) or a batch (2-D, one per row).
  py::array_t<double> act(const py::dict& obs) {
    const auto field = [&](const char* key) -> DoubleArray {
      if (!obs.contains(key)) throw py::key_error(spec.id + ": the observation has no '" + key + "'");
      return as_double_array(obs[key], spec.id + ": " + key);
    };
    const DoubleArray o = field("observation"), ag = field("achieved_goal"), dg = field("desired_goal");
    const bool batch = o.ndim() == 2;
    const py::ssize_t rows = batch ? o.shape(0) : 1;
    const auto check = [&](const DoubleArray& x, const char* key, int dim) {
      if (x.ndim() != (batch ? 2 : 1) || x.shape(x.ndim() - 1) != dim || (batch && x.shape(0) != rows))
        throw py::value_error(spec.id + ": " + key + " has shape " + shape_text(x) + ", expected (" +
                              (batch ? std::to_string(rows) + ", " : "") + std::to_string(dim) + (batch ? ")" : ",)"));
    };
    check(o, "observation", spec.observation_dim);
    check(ag, "achieved_goal", spec.goal_dim);
    check(dg, "desired_goal", spec.goal_dim);
    py::array_t<double> out = batch ? py::array_t<double>({rows, static_cast<py::ssize_t>(spec.action_dim)})
                                    : py::array_t<double>(spec.action_dim);
    double* actions = out.mutable_data();
    const int od = spec.observation_dim, gd = spec.goal_dim;
    for (py::ssize_t r = 0; r < rows; ++r) {
      tasks::Observation at{Eigen::Map<const Eigen::VectorXd>(o.data() + r * od, od),
                            Eigen::Map<const Eigen::VectorXd>(ag.data() + r * gd, gd),
                            Eigen::Map<const Eigen::VectorXd>(dg.data() + r * gd, gd)};
      const Eigen::VectorXd a = policy->act(at);
      std::copy(a.data(), a.data() + spec.action_dim, actions + r * spec.action_dim);
    }
    return out;
  }
};

// A stream that writes to std::cerr as it goes (training's progress) and keeps a copy (the error).
class TeeBuffer final : public std::streambuf {
 public:
  explicit TeeBuffer(bool echo) : echo_(echo) {}
  std::string text() const { return copy_; }

 protected:
  int overflow(int c) override {
    if (c == EOF) return 0;
    copy_.push_back(static_cast<char>(c));
    if (echo_) std::cerr.put(static_cast<char>(c));
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    copy_.append(s, static_cast<std::size_t>(n));
    if (echo_) std::cerr.write(s, n);
    return n;
  }
  int sync() override {
    if (echo_) std::cerr.flush();
    return 0;
  }

 private:
  bool echo_;
  std::string copy_;
};

const char* kind_name(learner::OptionKind kind) {
  using K = learner::OptionKind;
  switch (kind) {
    case K::Bool: return "bool";
    case K::Int: return "int";
    case K::Int64: return "int64";
    case K::UInt64: return "uint64";
    case K::Double: return "float";
    case K::String: return "str";
    case K::IntList: return "int_list";
    case K::OptionalBool: return "optional_bool";
    case K::OptionalDouble: return "optional_float";
    case K::Enum: return "enum";
    case K::Json: return "json";
  }
  return "json";
}

// The rows of an option table that the command line has flags for, with their defaults.
template <typename S>
void describe(const learner::OptionTable<S>& table, nlohmann::json& rows) {
  const S defaults{};
  for (const learner::Option<S>& o : table.options()) {
    if (o.flags.empty()) continue;
    nlohmann::json flags = nlohmann::json::array();
    for (std::size_t at = 0; at < o.flags.size();) {
      const std::size_t end = std::min(o.flags.find(',', at), o.flags.size());
      flags.push_back(o.flags.substr(at, end - at));
      at = end + 1;
    }
    rows.push_back({{"name", o.name},
                    {"flags", flags},
                    {"kind", kind_name(o.kind)},
                    {"help", o.help},
                    {"choices", o.choices},
                    {"requirement", o.requirement()},
                    {"default", o.get(defaults)}});
  }
}

}  // namespace

void bind_learner(py::module_& m) {
  py::class_<PyPolicy>(m, "Policy", "A policy: act(obs) -> action in [-1, 1]^action_dim")
      .def_property_readonly("task_id", [](const PyPolicy& p) { return p.spec.id; })
      .def("reset", [](PyPolicy& p, std::uint64_t seed) { p.policy->reset(seed); }, py::arg("seed"))
      .def("act", &PyPolicy::act, py::arg("obs"));

  m.def(
      "make_policy",
      [](const std::string& name, const std::string& id) {
        const tasks::TaskSpec& spec = tasks::task_spec(id);
        std::unique_ptr<tasks::Policy> policy;
        if (name == "scripted")
          policy = tasks::make_scripted_policy(id);
        else if (name == "random")
          policy = tasks::make_random_policy(spec.action_dim);
        else if (name == "zero")
          policy = tasks::make_zero_policy(spec.action_dim);
        else
          throw py::value_error("unknown policy '" + name + "' (known: scripted, random, zero)");
        return PyPolicy{std::move(policy), spec};
      },
      py::arg("name"), py::arg("id"));
  m.def(
      "load_policy",
      [](const std::string& run_dir) {
        const tasks::TaskSpec& spec = tasks::task_spec(learner::read_run_config(run_dir).task);
        return PyPolicy{learner::load_policy(run_dir, spec), spec};
      },
      py::arg("run_dir"));

  m.def(
      "trajectory_energy",
      [](const py::handle& achieved_goals, double dt, double clip) {
        const DoubleArray a = as_double_array(achieved_goals, "trajectory_energy: achieved_goals");
        if (a.ndim() != 2 || a.shape(0) < 1)
          throw py::value_error("trajectory_energy: achieved_goals has shape " + shape_text(a) +
                                ", it takes (steps + 1, goal_dim)");
        if (!(dt > 0) || !(clip >= 0)) throw py::value_error("trajectory_energy: dt must be > 0 and clip >= 0");
        const Eigen::Map<const learner::RowMatrix> goals(a.data(), a.shape(0), a.shape(1));
        try {
          return learner::trajectory_energy(goals, dt, clip);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(std::string("trajectory_energy: ") + e.what());
        }
      },
      py::arg("achieved_goals"), py::arg("dt"), py::arg("clip") = 0.5,
      "Energy-based replay's priority of an episode (learner/replay_buffer.hpp): the energy its "
      "achieved goals, (steps + 1) x goal_dim with a position first, gained at each step, clipped to [0, clip]");
  m.def(
      "train_option_table",
      [] {
        nlohmann::json rows = nlohmann::json::array();
        describe(learner::train_option_table(), rows);
        describe(curriculum::curriculum_option_table(), rows);
        return rows.dump();
      },
      "The options of 'goalbench train' that have flags (JSON: name, flags, kind, help, choices, default)");

  m.def(
      "run_cli",
      [](const std::vector<std::string>& args, bool echo_err) {
        std::vector<std::string> argv_text{"goalbench"};
        argv_text.insert(argv_text.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (std::string& a : argv_text) argv.push_back(a.data());
        argv.push_back(nullptr);
        std::ostringstream out;
        TeeBuffer err_buffer(echo_err);
        std::ostream err(&err_buffer);
        int code = 0;
        {
          py::gil_scoped_release unlocked;
          code = cli::run_cli(static_cast<int>(argv_text.size()), argv.data(), out, err);
        }
        return py::make_tuple(code, out.str(), err_buffer.text());
      },
      py::arg("args"), py::arg("echo_err") = false,
      "Runs 'goalbench ARGS...' in process: (exit code, stdout, stderr)");
}

}  // namespace goalbench::python
