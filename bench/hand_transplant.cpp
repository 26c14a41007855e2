// One step from another backend's state (issue 22, item 4): how far the hand and its object part
// in a single control step when both start from the same state with the same action.
//
// A `goalbench rollout --trace` file of a HandManipulate task holds, per step, the action and the
// observation after it, and the observation is the whole state (qpos and qvel of the 24 joints,
// the object's free-joint velocity and pose; docs/tasks.md). For every pair of consecutive rows
// (t, t + 1) this puts the chosen backend's env in row t's state, applies row t + 1's action, and
// compares what it gives with row t + 1. Replaying a trace on the backend that wrote it gives
// (nearly) zero error (the check that the transplant is whole); replaying the reference's trace on
// Bullet gives the one-step difference of the physics under the same load.
//
//   goalbench rollout --task HandManipulateEgg-v0 --policy RUN --episodes 50 --backend reference --trace ref.csv
//   goalbench_hand_transplant --task HandManipulateEgg-v0 --trace ref.csv --backend bullet
#include "../tasks/hand/hand.hpp"
#include "goalbench/tasks/registry.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {
using goalbench::physics::FrameRef;
using goalbench::physics::Pose;
using goalbench::physics::Quat;
using goalbench::physics::Twist;
using goalbench::physics::Vec3;
using goalbench::tasks::hand::HandEnv;
using Joints = Eigen::Matrix<double, HandEnv::kJoints, 1>;

struct Row {
  int episode = 0, t = 0;
  std::vector<double> action, obs;
};

std::vector<Row> read_trace(const std::string& path, int action_dim, int obs_dim) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);
  std::map<std::string, int> column;
  {
    std::stringstream header(line);
    std::string name;
    for (int k = 0; std::getline(header, name, ','); ++k) column[name] = k;
  }
  const auto at = [&](const std::string& name) {
    const auto it = column.find(name);
    if (it == column.end()) throw std::runtime_error(path + ": no column '" + name + "' (a rollout --trace of this task?)");
    return it->second;
  };
  // (Appending, not "a" + std::to_string(i): GCC 12 warns falsely on that, -Wrestrict.)
  const auto numbered = [&](char prefix, int i) {
    std::string name(1, prefix);
    name += std::to_string(i);
    return at(name);
  };
  std::vector<int> a, o;
  for (int i = 0; i < action_dim; ++i) a.push_back(numbered('a', i));
  for (int i = 0; i < obs_dim; ++i) o.push_back(numbered('o', i));
  const int episode = at("episode"), t = at("t");
  std::vector<Row> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    std::vector<double> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(std::stod(cell));
    if (static_cast<int>(cells.size()) < static_cast<int>(column.size()))
      throw std::runtime_error(path + ":" + std::to_string(n) + ": " + std::to_string(cells.size()) + " cells, the header has " +
                               std::to_string(column.size()));
    Row r;
    r.episode = static_cast<int>(cells[episode]);
    r.t = static_cast<int>(cells[t]);
    for (int k : a) r.action.push_back(cells[k]);
    for (int k : o) r.obs.push_back(cells[k]);
    rows.push_back(std::move(r));
  }
  return rows;
}

struct Mean {
  double sum = 0;
  long n = 0;
  void add(double v) { sum += v, ++n; }
  double value() const { return n ? sum / n : 0.0; }
};

}  // namespace

int main(int argc, char** argv) {
  std::string task, trace, backend = "bullet";
  long max_pairs = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--task") task = value();
    else if (arg == "--trace") trace = value();
    else if (arg == "--backend") backend = value();
    else if (arg == "--max-pairs") max_pairs = std::stol(value());
    else {
      std::cerr << "usage: goalbench_hand_transplant --task HandManipulate... --trace FILE [--backend bullet] [--max-pairs N]\n";
      return 2;
    }
  }
  if (task.empty() || trace.empty()) {
    std::cerr << "goalbench_hand_transplant: --task and --trace are required\n";
    return 2;
  }
  try {
    goalbench::tasks::EnvOptions options;
    options.backend = backend;
    options.terminate_on_success = false;  // every transplant steps, successful or not
    auto env = goalbench::tasks::make_env(task, options);
    auto* hand = dynamic_cast<goalbench::tasks::hand::HandManipulateEnv*>(env.get());
    if (!hand) throw std::invalid_argument(task + " is not a HandManipulate task on a physics backend");
    const auto& spec = env->spec();
    auto& world = env->world();
    int object = -1;
    for (std::size_t b = 0; b < world.scene().bodies.size(); ++b)
      if (world.scene().bodies[b].name == "object") object = static_cast<int>(b);
    if (object < 0) throw std::runtime_error(task + ": no body named 'object'");
    const std::vector<Row> rows = read_trace(trace, spec.action_dim, spec.observation_dim);
    constexpr int J = HandEnv::kJoints;
    // Observation: qpos 0..23, qvel 24..47, object linear velocity (world) 48..50, angular (body)
    // 51..53, position 54..56, quaternion (w, x, y, z) 57..60.
    const auto put = [&](const std::vector<double>& o) {
      hand->set_joint_state(Eigen::Map<const Joints>(o.data()), Eigen::Map<const Joints>(o.data() + J));
      const Quat q(o[57], o[58], o[59], o[60]);
      Twist twist;
      twist.linear = Vec3(o[48], o[49], o[50]);
      twist.angular = q.normalized() * Vec3(o[51], o[52], o[53]);
      world.set_body_state(object, Pose{Vec3(o[54], o[55], o[56]), q.normalized()}, twist);
    };
    Mean qpos, qvel, pos, lin, ang, own_qvel, own_lin, own_ang, overlap;
    std::vector<double> overlaps;
    struct Split {
      long n = 0;
      Vec3 bias = Vec3::Zero();
      double angular = 0, own_angular = 0;
    };
    std::map<std::string, Split> by_touch;
    Vec3 change_trace = Vec3::Zero(), change_here = Vec3::Zero();
    Joints qvel_by_joint = Joints::Zero();
    long pairs = 0;
    env->reset(0);
    for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
      const Row& from = rows[k];
      const Row& to = rows[k + 1];
      if (to.episode != from.episode || to.t != from.t + 1) continue;
      if (max_pairs >= 0 && pairs >= max_pairs) break;
      if (pairs % 40 == 0) env->reset(static_cast<std::uint64_t>(pairs));  // keeps the episode away from its step limit
      put(from.obs);
      // In the state as given: the object's deepest overlap with anything (MuJoCo's contacts are
      // soft and rest overlapped, which Bullet pushes apart), and what it touches, by part of the
      // hand (the link name's first two letters: pa(lm), ff, mf, rf, lf, th; fo(rearm), wr(ist)),
      // to split the errors by it.
      double deepest = 0;
      std::string touching;
      for (const auto& c : world.contacts()) {
        const bool on_a = c.a == FrameRef::of_body(object), on_b = c.b == FrameRef::of_body(object);
        if (!(on_a || on_b)) continue;
        deepest = std::min(deepest, c.distance);
        if (c.distance > 0) continue;
        const FrameRef other = on_a ? c.b : c.a;
        std::string part = other.kind == FrameRef::Kind::Link
                               ? world.scene().articulations[other.owner].links[other.link].name.substr(0, 2)
                               : world.scene().bodies[other.owner].name.substr(0, 2);
        if (touching.find(part) == std::string::npos) touching += (touching.empty() ? "" : "+") + part;
      }
      overlap.add(-deepest);
      overlaps.push_back(-deepest);
      if (touching.empty()) touching = "(nothing)";
      const auto result = env->step(Eigen::Map<const Eigen::VectorXd>(to.action.data(), spec.action_dim));
      const Eigen::VectorXd& o = result.observation.observation;
      for (int i = 0; i < J; ++i) {
        qpos.add(std::abs(o[i] - to.obs[i]));
        const double dv = std::abs(o[J + i] - to.obs[J + i]);
        qvel.add(dv);
        qvel_by_joint[i] += dv;
        own_qvel.add(std::abs(to.obs[J + i] - from.obs[J + i]));
      }
      const Vec3 lin_here(o[48], o[49], o[50]), lin_to(to.obs[48], to.obs[49], to.obs[50]), lin_from(from.obs[48], from.obs[49], from.obs[50]);
      const Vec3 ang_here(o[51], o[52], o[53]), ang_to(to.obs[51], to.obs[52], to.obs[53]), ang_from(from.obs[51], from.obs[52], from.obs[53]);
      pos.add((Vec3(o[54], o[55], o[56]) - Vec3(to.obs[54], to.obs[55], to.obs[56])).norm());
      lin.add((lin_here - lin_to).norm());
      ang.add((ang_here - ang_to).norm());
      own_lin.add((lin_to - lin_from).norm());
      own_ang.add((ang_to - ang_from).norm());
      change_trace += lin_to - lin_from;
      change_here += lin_here - lin_from;
      Split& split = by_touch[touching];
      ++split.n;
      split.bias += lin_here - lin_to;
      split.angular += (ang_here - ang_to).norm();
      split.own_angular += (ang_to - ang_from).norm();
      ++pairs;
    }
    if (pairs == 0) throw std::runtime_error(trace + ": no consecutive rows of one episode");
    int worst = 0;
    qvel_by_joint.maxCoeff(&worst);
    std::printf("%s on %s from %s: %ld one-step transplants\n", task.c_str(), backend.c_str(), trace.c_str(), pairs);
    std::printf("  %-34s %14s %18s\n", "", "mean |error|", "trace's own change");
    std::printf("  %-34s %14.5f\n", "joint angle (rad)", qpos.value());
    std::printf("  %-34s %14.4f %18.4f   (largest: joint %d, %.4f)\n", "joint velocity (rad/s)", qvel.value(), own_qvel.value(),
                worst, qvel_by_joint[worst] / pairs);
    std::printf("  %-34s %14.3f\n", "object position (mm)", 1000 * pos.value());
    std::printf("  %-34s %14.4f %18.4f\n", "object linear velocity (m/s)", lin.value(), own_lin.value());
    std::printf("  %-34s %14.3f %18.3f\n", "object angular velocity (rad/s)", ang.value(), own_ang.value());
    std::sort(overlaps.begin(), overlaps.end());
    std::printf("  object's deepest overlap in the given state: mean %.3f mm, median %.3f, 90th percentile %.3f, max %.3f\n",
                1000 * overlap.value(), 1000 * overlaps[overlaps.size() / 2], 1000 * overlaps[overlaps.size() * 9 / 10],
                1000 * overlaps.back());
    std::printf("  object velocity change per step, mean: trace (%+.4f, %+.4f, %+.4f), here (%+.4f, %+.4f, %+.4f) m/s\n",
                change_trace.x() / pairs, change_trace.y() / pairs, change_trace.z() / pairs, change_here.x() / pairs,
                change_here.y() / pairs, change_here.z() / pairs);
    std::vector<std::pair<long, std::string>> order;
    for (const auto& [name, split] : by_touch) order.emplace_back(-split.n, name);
    std::sort(order.begin(), order.end());
    std::printf("  by what the object touches (the 8 most frequent): share, object velocity bias here - trace (m/s), angular error / own change (rad/s)\n");
    for (std::size_t k = 0; k < order.size() && k < 8; ++k) {
      const Split& split = by_touch[order[k].second];
      std::printf("    %-22s %5.3f  (%+.4f, %+.4f, %+.4f)  %.3f / %.3f\n", order[k].second.c_str(), double(split.n) / pairs,
                  split.bias.x() / split.n, split.bias.y() / split.n, split.bias.z() / split.n, split.angular / split.n,
                  split.own_angular / split.n);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "goalbench_hand_transplant: " << e.what() << '\n';
    return 1;
  }
}
