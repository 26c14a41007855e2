// The MuJoCo plumbing the references share: owning pointers, loading an MJCF file with errors
// that name it, name lookups, and the part of mjData that the next steps depend on.
#pragma once

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace goalbench::reference::detail {

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Reports a problem with the caller's context (the task, the file) and throws.
using Fail = std::function<void(const std::string& what)>;

struct LoadedModel {
  ModelPtr model;
  DataPtr data;
};
// Loads `file`; a missing file or MuJoCo's refusal goes to `fail` (with MuJoCo's error text).
LoadedModel load_model(const std::filesystem::path& file, const std::filesystem::path& reference_dir, const Fail& fail);

// Fills a reference's state with its task's parameters, model file, model and data. `State` has
// params, model_path, model, data and fail(what) (which names the task and the file, and throws).
template <class State, class Params>
void open_reference(State& s, const Params& params, const std::filesystem::path& reference_dir) {
  s.params = &params;
  s.model_path = reference_dir / params.model_file;
  LoadedModel loaded = load_model(s.model_path, reference_dir, [&s](const std::string& what) { s.fail(what); });
  s.model = std::move(loaded.model);
  s.data = std::move(loaded.data);
}

// The id of a named element; a missing name goes to `fail` ("the model has no site named ...").
int require_id(const mjModel* model, mjtObj type, const char* name, const char* kind, const Fail& fail);

Eigen::Vector3d site_position(const mjData* data, int site);

// Everything of mjData that the next steps depend on: mj_step reads qpos, qvel, act, ctrl,
// mocap, the applied forces and, for the solver's warm start, qacc_warmstart.
struct SavedState {
  double time = 0.0;
  std::vector<mjtNum> qpos, qvel, act, ctrl, mocap_pos, mocap_quat, qacc_warmstart, qfrc_applied, xfrc_applied;

  void save(const mjModel* model, const mjData* data);
  void restore(mjData* data) const;
};

// A reference's table of task parameters (each with an `id`): the ids, and one by id.
template <class Params>
std::vector<std::string> task_names(const std::vector<Params>& table) {
  std::vector<std::string> names;
  for (const Params& p : table) names.push_back(p.id);
  return names;
}

// Throws std::invalid_argument naming the task and listing the known ones.
template <class Params>
const Params& find_task(const std::vector<Params>& table, std::string_view task, const char* family) {
  for (const Params& p : table)
    if (p.id == task) return p;
  std::ostringstream msg;
  msg << "unknown " << family << " reference task '" << task << "' (known:";
  for (const Params& p : table) msg << ' ' << p.id;
  msg << ')';
  throw std::invalid_argument(msg.str());
}

}  // namespace goalbench::reference::detail
