// What libmujoco reports as a contact's depth against the shapes' true overlap (docs/backends.md,
// "Box on box"): a shape put into a box's top face or a plane by a known overlap, by a face, an
// edge, a corner and in random orientations, and the deepest contact's `dist` MuJoCo's collider
// gives for it. libmujoco 2.2.2's box-box collider reports half the overlap; every other pair here
// reports the overlap itself.
//
//   goalbench_mujoco_box_depth
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>

namespace {

// The deepest contact's dist (m) of `upper`, a free body at height z with orientation q, over
// `lower`, whose top is at z = 0.
double deepest_dist(const std::string& lower, const std::string& upper, double z, const std::array<double, 4>& q) {
  char xml[2048];
  std::snprintf(xml, sizeof xml,
                "<mujoco><worldbody>%s<body pos='0 0 %.17g' quat='%.17g %.17g %.17g %.17g'><freejoint/>%s</body>"
                "</worldbody></mujoco>",
                lower.c_str(), z, q[0], q[1], q[2], q[3], upper.c_str());
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const int size = static_cast<int>(std::strlen(xml));
  if (mj_makeEmptyFileVFS(&vfs, "probe.xml", size) != 0) throw std::runtime_error("cannot make the VFS file");
  std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, "probe.xml")], xml, static_cast<std::size_t>(size));
  char error[512] = "";
  mjModel* m = mj_loadXML("probe.xml", &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (m == nullptr) throw std::runtime_error(std::string("MuJoCo refused the probe model: ") + error);
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  double deepest = 0;
  for (int c = 0; c < d->ncon; ++c) deepest = std::fmin(deepest, d->contact[c].dist);
  mj_deleteData(d);
  mj_deleteModel(m);
  return deepest;
}

// The lowest point of a box of half sizes h turned by q, relative to its centre.
double lowest_corner(const std::array<double, 3>& h, const std::array<double, 4>& q) {
  double mat[9];
  mju_quat2Mat(mat, q.data());
  double low = 0;
  for (int c = 0; c < 8; ++c) {
    const double p[3] = {(c & 1 ? 1 : -1) * h[0], (c & 2 ? 1 : -1) * h[1], (c & 4 ? 1 : -1) * h[2]};
    double w[3];
    mju_mulMatVec(w, mat, p, 3, 3);
    low = std::fmin(low, w[2]);
  }
  return low;
}

}  // namespace

int main() {
  const std::string box = "<geom type='box' size='0.2 0.2 0.01' pos='0.003 0.007 -0.01'/>";
  const std::string plane = "<geom type='plane' size='1 1 1'/>";
  const std::array<double, 4> flat{1, 0, 0, 0};
  const double pi = std::acos(-1.0), overlap = 0.001;
  std::printf("libmujoco %s: the deepest contact's -dist over the true overlap (1 mm unless given)\n", mj_versionString());
  const auto row = [](const char* what, double dist, double by) { std::printf("  %-34s %.4f\n", what, -dist / by); };
  const std::array<double, 3> cube{0.025, 0.025, 0.025};
  const std::array<double, 4> edge{std::cos(pi / 8), std::sin(pi / 8), 0, 0};
  const std::string block = "<geom type='box' size='0.025 0.025 0.025'/>";
  row("sphere r 2.5 cm on a box", deepest_dist(box, "<geom type='sphere' size='0.025'/>", 0.025 - overlap, flat), overlap);
  row("capsule lying on a box",
      deepest_dist(box, "<geom type='capsule' size='0.01 0.02' quat='0.70710678118654757 0 0.70710678118654757 0'/>",
                   0.01 - overlap, flat),
      overlap);
  row("box flat on a plane", deepest_dist(plane, block, 0.025 - overlap, flat), overlap);
  row("box on its edge on a plane", deepest_dist(plane, block, -lowest_corner(cube, edge) - overlap, edge), overlap);
  row("box flat on a box", deepest_dist(box, block, 0.025 - overlap, flat), overlap);
  row("box on its edge on a box", deepest_dist(box, block, -lowest_corner(cube, edge) - overlap, edge), overlap);
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> depth(0.0002, 0.003);
  for (int k = 0; k < 8; ++k) {
    std::array<double, 4> q{normal(rng), normal(rng), normal(rng), normal(rng)};
    mju_normalize4(q.data());
    const std::array<double, 3> h{0.01 + 0.03 * std::fabs(normal(rng)), 0.01 + 0.02 * std::fabs(normal(rng)),
                                  0.005 + 0.02 * std::fabs(normal(rng))};
    const double by = depth(rng);
    char upper[128], what[64];
    std::snprintf(upper, sizeof upper, "<geom type='box' size='%.17g %.17g %.17g'/>", h[0], h[1], h[2]);
    std::snprintf(what, sizeof what, "box at random on a box (%.2f mm)", by * 1000);
    row(what, deepest_dist(box, upper, -lowest_corner(h, q) - by, q), by);
  }
  return 0;
}
