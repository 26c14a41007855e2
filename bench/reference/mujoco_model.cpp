#include "mujoco_model.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <system_error>

namespace goalbench::reference::detail {

LoadedModel load_model(const std::filesystem::path& file, const std::filesystem::path& reference_dir, const Fail& fail) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    fail("model file does not exist (reference folder '" + reference_dir.string() + "')");
  LoadedModel loaded;
  std::array<char, 1024> error{};
  loaded.model.reset(mj_loadXML(file.c_str(), nullptr, error.data(), static_cast<int>(error.size())));
  if (!loaded.model) {
    std::string text = error.data();
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    fail("MuJoCo could not load the model: " + (text.empty() ? std::string("(no error text)") : text));
  }
  loaded.data.reset(mj_makeData(loaded.model.get()));
  if (!loaded.data) fail("mj_makeData failed");
  return loaded;
}

int require_id(const mjModel* model, mjtObj type, const char* name, const char* kind, const Fail& fail) {
  const int id = mj_name2id(model, type, name);
  if (id < 0) fail(std::string("the model has no ") + kind + " named '" + name + "'");
  return id;
}

Eigen::Vector3d site_position(const mjData* data, int site) {
  return Eigen::Map<const Eigen::Vector3d>(data->site_xpos + 3 * site);
}

namespace {

template <class T>
void copy_out(std::vector<mjtNum>& dst, const T* src, int n) {
  dst.assign(src, src + n);
}
void copy_in(mjtNum* dst, const std::vector<mjtNum>& src) { std::copy(src.begin(), src.end(), dst); }

}  // namespace

void SavedState::save(const mjModel* m, const mjData* d) {
  time = d->time;
  copy_out(qpos, d->qpos, m->nq);
  copy_out(qvel, d->qvel, m->nv);
  copy_out(act, d->act, m->na);
  copy_out(ctrl, d->ctrl, m->nu);
  copy_out(mocap_pos, d->mocap_pos, 3 * m->nmocap);
  copy_out(mocap_quat, d->mocap_quat, 4 * m->nmocap);
  copy_out(qacc_warmstart, d->qacc_warmstart, m->nv);
  copy_out(qfrc_applied, d->qfrc_applied, m->nv);
  copy_out(xfrc_applied, d->xfrc_applied, 6 * m->nbody);
}

void SavedState::restore(mjData* d) const {
  d->time = time;
  copy_in(d->qpos, qpos);
  copy_in(d->qvel, qvel);
  copy_in(d->act, act);
  copy_in(d->ctrl, ctrl);
  copy_in(d->mocap_pos, mocap_pos);
  copy_in(d->mocap_quat, mocap_quat);
  copy_in(d->qacc_warmstart, qacc_warmstart);
  copy_in(d->qfrc_applied, qfrc_applied);
  copy_in(d->xfrc_applied, xfrc_applied);
}

}  // namespace goalbench::reference::detail
