#include "mjcf.hpp"

#include <Eigen/Eigenvalues>

#include <cstdio>
#include <map>
#include <tuple>
#include <set>
#include <sstream>
#include <stdexcept>

namespace goalbench::physics {
namespace mujoco_detail {
namespace {

// Numbers round-trip exactly (17 significant digits).
std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
std::string nums(std::initializer_list<double> xs) {
  std::string out;
  for (double x : xs) {
    if (!out.empty()) out += ' ';
    out += num(x);
  }
  return out;
}
std::string vec(const Vec3& v) { return nums({v.x(), v.y(), v.z()}); }
std::string quat(const Quat& q) {
  const Quat n = q.normalized();
  return nums({n.w(), n.x(), n.y(), n.z()});
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string attr(const char* name, const std::string& value) { return std::string(" ") + name + "=\"" + value + "\""; }

std::string pose_attrs(const Pose& p) { return attr("pos", vec(p.position)) + attr("quat", quat(p.orientation)); }

std::string softness_ref(const Softness& s) { return nums({s.time_constant, s.damping_ratio}); }
std::string softness_imp(const Softness& s) { return nums({s.impedance, s.impedance, 0.001}); }

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("mujoco: " + where + ": " + what);
}

class Writer {
 public:
  explicit Writer(const Scene& scene) : scene_(scene) {}

  CompiledMjcf run();

 private:
  std::string unique(const std::string& wanted) {
    std::string name = wanted;
    for (int i = 2; !used_.insert(name).second; ++i) name = wanted + "#" + std::to_string(i);
    return name;
  }
  std::string inertial(const Inertial& in) const;
  std::string mesh_asset(const Shape& s, const std::string& where);
  void geoms(std::ostringstream& out, const std::vector<Shape>& shapes, const std::string& owner,
             const std::string& body, const FrameRef& frame, const std::string& collision_bits,
             const std::string& indent, std::ostringstream* planes = nullptr, const Pose* body_pose = nullptr);
  void articulation_body(std::ostringstream& out, int k, int link, const std::vector<std::vector<int>>& children,
                         const std::string& bits, const std::string& indent);
  double welded_mass(const Articulation& a, int link, const std::vector<std::vector<int>>& children) const;

  const Scene& scene_;
  CompiledMjcf result_;
  std::set<std::string> used_;
  std::ostringstream assets_;
  std::map<std::tuple<const Mesh*, double, double, double>, std::string> mesh_assets_;
  std::set<std::string> has_world_planes_;  // static bodies whose planes are in the worldbody
  std::map<std::string, ContactSoftness> geom_softness_;  // for explicit pairs, which MuJoCo does not mix
};

std::string softness_attrs(const ContactSoftness& c) {
  return attr("solref", nums({c.time_constant, c.damping_ratio})) +
         attr("solimp", nums({c.impedance_min, c.impedance_max, c.width, c.midpoint, c.power}));
}

std::string Writer::inertial(const Inertial& in) const {
  if (in.mass <= 0) return "";
  Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (in.inertia + in.inertia.transpose()));
  Mat3 axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  const Vec3 moments = eig.eigenvalues().cwiseMax(1e-10);
  return "<inertial" + attr("pos", vec(in.com)) + attr("quat", quat(Quat(axes))) + attr("mass", num(in.mass)) +
         attr("diaginertia", vec(moments)) + "/>";
}

// The name of the <mesh> asset of a shape's mesh at its scale, written on first use: shapes that
// share a mesh and a scale share MuJoCo's hull too.
std::string Writer::mesh_asset(const Shape& s, const std::string& where) {
  if (!s.mesh || s.mesh->vertices.size() < 4) fail(where, "a mesh needs at least 4 vertices");
  const auto key = std::make_tuple(s.mesh.get(), s.size.x(), s.size.y(), s.size.z());
  auto [it, fresh] = mesh_assets_.try_emplace(key, "mesh" + std::to_string(mesh_assets_.size()));
  if (!fresh) return it->second;
  std::vector<Vec3> vertices;
  vertices.reserve(s.mesh->vertices.size());
  for (const Vec3& v : s.mesh->vertices) vertices.push_back(v.cwiseProduct(s.size));
  // qhull (MuJoCo's hull) refuses a flat point set with a page of diagnostics: say it plainly.
  Vec3 mean = Vec3::Zero();
  for (const Vec3& v : vertices) mean += v;
  mean /= static_cast<double>(vertices.size());
  Mat3 spread = Mat3::Zero();
  for (const Vec3& v : vertices) spread += (v - mean) * (v - mean).transpose();
  const Vec3 extent = Eigen::SelfAdjointEigenSolver<Mat3>(spread).eigenvalues();
  if (!(extent[0] > 1e-12 * extent[2]))
    fail(where, "mesh '" + s.mesh->source + "' is flat: MuJoCo collides meshes as 3-D convex hulls");
  assets_ << "    <mesh name=\"" << it->second << "\" vertex=\"";
  for (std::size_t i = 0; i < vertices.size(); ++i) assets_ << (i ? " " : "") << vec(vertices[i]);
  assets_ << "\"";
  if (!s.mesh->triangles.empty()) {
    assets_ << " face=\"";
    for (std::size_t i = 0; i < s.mesh->triangles.size(); ++i) {
      const auto& t = s.mesh->triangles[i];
      assets_ << (i ? " " : "") << t[0] << ' ' << t[1] << ' ' << t[2];
    }
    assets_ << "\"";
  }
  assets_ << "/>\n";
  return it->second;
}

// planes (if given): where a static body's planes go, placed with body_pose. MuJoCo 2.2.2 doubles
// the contacts of a plane that sits in a child body of the world, so planes live in the worldbody.
void Writer::geoms(std::ostringstream& out, const std::vector<Shape>& shapes, const std::string& owner,
                   const std::string& body, const FrameRef& frame, const std::string& bits,
                   const std::string& indent, std::ostringstream* planes, const Pose* body_pose) {
  int index = 0;
  for (const Shape& s : shapes) {
    ++index;
    if (!s.collides) continue;  // drawn only: the renderer draws from the description
    const std::string where = owner + " shape '" + s.name + "'";
    if (s.material.restitution > 0)
      fail(where, "restitution is not supported by the mujoco backend (MuJoCo contacts are soft)");
    std::string type, size;
    switch (s.type) {
      case ShapeType::Box: type = "box"; size = vec(s.size); break;
      case ShapeType::Sphere: type = "sphere"; size = num(s.size.x()); break;
      case ShapeType::Capsule: type = "capsule"; size = nums({s.size.x(), s.size.y()}); break;
      case ShapeType::Cylinder: type = "cylinder"; size = nums({s.size.x(), s.size.y()}); break;
      case ShapeType::Ellipsoid: type = "ellipsoid"; size = vec(s.size); break;
      case ShapeType::Plane: type = "plane"; size = nums({s.size.x(), s.size.y(), 1.0}); break;
      case ShapeType::Mesh: type = "mesh"; break;
    }
    std::string mesh_attr;
    if (s.type == ShapeType::Mesh) mesh_attr = attr("mesh", mesh_asset(s, where));
    const std::string name = unique(body + "/" + (s.name.empty() ? "geom" + std::to_string(index) : s.name));
    result_.geoms.emplace_back(name, frame);
    const bool in_world = planes && s.type == ShapeType::Plane;
    if (in_world) has_world_planes_.insert(body);
    (in_world ? *planes : out) << (in_world ? "    " : indent) << "<geom" << attr("name", escape(name))
        << attr("type", type) << (size.empty() ? "" : attr("size", size)) << mesh_attr
        << pose_attrs(in_world ? *body_pose * s.local : s.local)
        << attr("rgba", nums({s.rgba[0], s.rgba[1], s.rgba[2], s.rgba[3]}))
        << attr("friction", nums({s.material.sliding_friction, s.material.torsional_friction,
                                  s.material.rolling_friction}))
        << attr("condim", std::to_string(s.material.contact_dims)) << softness_attrs(s.material.softness) << bits
        << "/>\n";
    geom_softness_[name] = s.material.softness;
  }
}

// Mass of a link and of its descendants welded to it (jointless children).
double Writer::welded_mass(const Articulation& a, int link, const std::vector<std::vector<int>>& children) const {
  double m = a.links[link].inertial.mass;
  for (int c : children[link])
    if (a.links[c].joint.type == JointType::Fixed) m += welded_mass(a, c, children);
  return m;
}

void Writer::articulation_body(std::ostringstream& out, int k, int i, const std::vector<std::vector<int>>& children,
                               const std::string& bits, const std::string& indent) {
  const Articulation& a = scene_.articulations[k];
  const Link& l = a.links[i];
  const std::string where = "articulation '" + a.name + "' link '" + l.name + "'";
  const std::string name = result_.link_bodies[k][i];
  const bool root = i == 0;
  const bool moves = root ? !a.fixed_base : l.joint.type != JointType::Fixed;
  if (moves && welded_mass(a, i, children) <= 0) fail(where, "a moving link needs a positive mass");
  out << indent << "<body" << attr("name", escape(name)) << pose_attrs(root ? a.base_pose : l.joint.origin) << ">\n";
  const std::string in = indent + "  ";
  if (root && !a.fixed_base) {
    out << in << "<freejoint" << attr("name", escape(result_.root_joints[k])) << "/>\n";
  } else if (!root && l.joint.type != JointType::Fixed) {
    const Joint& j = l.joint;
    out << in << "<joint" << attr("name", escape(result_.link_joints[k][i]))
        << attr("type", j.type == JointType::Revolute ? "hinge" : "slide") << attr("pos", "0 0 0")
        << attr("axis", vec(j.axis.normalized())) << attr("ref", "0") << attr("damping", num(j.damping))
        << attr("armature", num(j.armature)) << attr("frictionloss", num(j.friction_loss));
    if (j.limits)
      out << attr("range", nums({(*j.limits)[0], (*j.limits)[1]})) << attr("solreflimit", softness_ref(j.limit_softness))
          << attr("solimplimit", softness_imp(j.limit_softness));
    out << "/>\n";
  }
  const std::string inert = inertial(l.inertial);
  if (!inert.empty()) out << in << inert << "\n";
  geoms(out, l.collision, where, name, FrameRef::of_link(k, i), bits, in);
  for (int c : children[i]) articulation_body(out, k, c, children, bits, in);
  out << indent << "</body>\n";
}

CompiledMjcf Writer::run() {
  const Scene& s = scene_;
  std::ostringstream world;
  // Collision bits: articulation k without self-collision gets its own type bit and an affinity for
  // every bit but that one, so (ct1 & ca2) || (ct2 & ca1) fails only within it; the rest collide with all.
  constexpr unsigned kAll = 0x7fffffffu;
  const std::string everything = attr("contype", "1") + attr("conaffinity", std::to_string(kAll));
  int own_bits = 0;

  result_.link_bodies.resize(s.articulations.size());
  result_.link_joints.resize(s.articulations.size());
  result_.root_joints.resize(s.articulations.size());
  for (std::size_t k = 0; k < s.articulations.size(); ++k) {
    const Articulation& a = s.articulations[k];
    const std::string prefix = "a" + std::to_string(k) + "/";
    for (const Link& l : a.links) {
      const std::string body = unique(prefix + l.name);
      result_.link_bodies[k].push_back(body);
      result_.link_joints[k].push_back(&l != &a.links[0] && l.joint.type != JointType::Fixed ? body : "");
    }
    if (!a.fixed_base) result_.root_joints[k] = result_.link_bodies[k][0];
  }
  for (std::size_t k = 0; k < s.articulations.size(); ++k) {
    const Articulation& a = s.articulations[k];
    std::vector<std::vector<int>> children(a.links.size());
    for (std::size_t i = 1; i < a.links.size(); ++i) children[a.links[i].parent].push_back(static_cast<int>(i));
    std::string bits = everything;
    if (!a.self_collision) {
      if (own_bits >= 30)
        fail("articulation '" + a.name + "'", "more than 30 articulations without self-collision (one contype bit each)");
      const unsigned bit = 1u << (own_bits + 1);
      ++own_bits;
      bits = attr("contype", std::to_string(bit)) + attr("conaffinity", std::to_string(kAll & ~bit));
    }
    articulation_body(world, static_cast<int>(k), 0, children, bits, "    ");
  }

  std::ostringstream planes;
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    const Body& body = s.bodies[b];
    const std::string where = "body '" + body.name + "'";
    const std::string name = unique("b" + std::to_string(b) + "/" + body.name);
    result_.bodies.push_back(name);
    result_.body_joints.push_back(body.is_static ? "" : name);
    world << "    <body" << attr("name", escape(name)) << pose_attrs(body.pose) << ">\n";
    if (!body.is_static) {
      if (body.inertial.mass <= 0) fail(where, "a moving body needs a positive mass");
      if (body.angular_damping != body.linear_damping)
        fail(where, "linear_damping " + num(body.linear_damping) + " and angular_damping " + num(body.angular_damping) +
                        " differ: MuJoCo's free joint has one damping for all six dofs");
      world << "      <joint" << attr("name", escape(name)) << attr("type", "free")
            << attr("damping", num(body.linear_damping)) << "/>\n";
      world << "      " << inertial(body.inertial) << "\n";
    }
    geoms(world, body.collision, where, name, FrameRef::of_body(static_cast<int>(b)), everything, "      ",
          body.is_static ? &planes : nullptr, &body.pose);
    world << "    </body>\n";
  }

  std::ostringstream equality;
  for (std::size_t w = 0; w < s.welds.size(); ++w) {
    const TargetWeld& weld = s.welds[w];
    const std::string target = unique("weld" + std::to_string(w) + "/target");
    result_.weld_targets.push_back(target);
    world << "    <body" << attr("name", escape(target)) << attr("mocap", "true") << pose_attrs(weld.initial_target)
          << "/>\n";
    // relpose: body2 (the link) in body1's (the target's) frame when the weld holds. Always written:
    // omitted, MuJoCo 2.2 takes the pose at qpos0.
    const Pose rel = weld.link_offset.inverse();
    equality << "    <weld" << attr("name", "weld" + std::to_string(w)) << attr("body1", escape(target))
             << attr("body2", escape(result_.link_bodies.at(weld.articulation).at(weld.link)))
             << attr("relpose", vec(rel.position) + " " + quat(rel.orientation))
             << attr("solref", softness_ref(weld.softness)) << attr("solimp", softness_imp(weld.softness)) << "/>\n";
  }

  auto body_of = [&](const FrameRef& f) -> const std::string& {
    if (f.kind == FrameRef::Kind::Body) return result_.bodies.at(f.owner);
    return result_.link_bodies.at(f.owner).at(f.link);
  };
  std::ostringstream contact;
  // A static body's planes sit in the world body: exclude that too (it holds nothing but planes).
  auto bodies_of = [&](const FrameRef& f) {
    std::vector<std::string> names{body_of(f)};
    if (has_world_planes_.count(names[0])) names.push_back("world");
    return names;
  };
  for (const ContactExclusion& e : s.contact_exclusions)
    for (const std::string& a : bodies_of(e.a))
      for (const std::string& b : bodies_of(e.b))
        if (a != b) contact << "    <exclude" << attr("body1", escape(a)) << attr("body2", escape(b)) << "/>\n";

  // Explicit pairs bypass contype/conaffinity, so they collide within an articulation.
  for (const CollisionPair& p : s.collision_pairs) {
    const FrameRef a = FrameRef::of_link(p.articulation, p.link_a), b = FrameRef::of_link(p.articulation, p.link_b);
    const auto& links = s.articulations[p.articulation].links;
    Material m;  // the pair's contact: the larger of the two links' values, as MuJoCo combines
    m.sliding_friction = m.torsional_friction = m.rolling_friction = 0;
    m.contact_dims = 1;
    for (const Link* l : {&links[p.link_a], &links[p.link_b]})
      for (const Shape& shape : l->collision) {
        m.sliding_friction = std::max(m.sliding_friction, shape.material.sliding_friction);
        m.torsional_friction = std::max(m.torsional_friction, shape.material.torsional_friction);
        m.rolling_friction = std::max(m.rolling_friction, shape.material.rolling_friction);
        m.contact_dims = std::max(m.contact_dims, shape.material.contact_dims);
      }
    if (p.frictionless) m.contact_dims = 1;
    for (const auto& [name_a, owner_a] : result_.geoms) {
      if (!(owner_a == a)) continue;
      for (const auto& [name_b, owner_b] : result_.geoms) {
        if (!(owner_b == b)) continue;
        contact << "    <pair" << attr("geom1", escape(name_a)) << attr("geom2", escape(name_b))
                << attr("condim", std::to_string(m.contact_dims))
                << attr("friction", nums({m.sliding_friction, m.sliding_friction, m.torsional_friction,
                                          m.rolling_friction, m.rolling_friction}))
                << softness_attrs(mix(geom_softness_.at(name_a), geom_softness_.at(name_b))) << "/>\n";
      }
    }
  }

  std::ostringstream actuators;
  for (std::size_t i = 0; i < s.servos.size(); ++i) {
    const PositionServo& servo = s.servos[i];
    const std::string name = "servo" + std::to_string(i);
    result_.servos.push_back(name);
    actuators << "    <general" << attr("name", name)
              << attr("joint", escape(result_.link_joints.at(servo.articulation).at(servo.link)))
              << attr("gaintype", "fixed") << attr("biastype", "affine") << attr("gainprm", num(servo.kp))
              << attr("biasprm", nums({0.0, -servo.kp, -servo.kv}))
              << attr("ctrlrange", nums({servo.control_range[0], servo.control_range[1]})) << attr("ctrllimited", "true");
    if (servo.force_range)
      actuators << attr("forcerange", nums({(*servo.force_range)[0], (*servo.force_range)[1]}))
                << attr("forcelimited", "true");
    actuators << "/>\n";
  }

  std::ostringstream tendons;
  for (const FixedTendon& t : s.tendons) {
    tendons << "    <fixed" << attr("name", escape(unique("tendon/" + t.name))) << attr("limited", "true")
            << attr("range", nums({t.range[0], t.range[1]})) << attr("solreflimit", softness_ref(t.softness))
            << attr("solimplimit", softness_imp(t.softness)) << ">\n";
    for (const FixedTendon::Term& term : t.terms)
      tendons << "      <joint" << attr("joint", escape(result_.link_joints.at(t.articulation).at(term.link)))
              << attr("coef", num(term.coef)) << "/>\n";
    tendons << "    </fixed>\n";
  }

  std::ostringstream xml;
  xml << "<mujoco model=\"goalbench\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>\n"
      << "  <option" << attr("timestep", num(s.timestep)) << attr("gravity", vec(s.gravity))
      << attr("cone", s.friction_cone == FrictionCone::Elliptic ? "elliptic" : "pyramidal") << "/>\n";
  if (!mesh_assets_.empty()) xml << "  <asset>\n" << assets_.str() << "  </asset>\n";
  // No <size>: 2.2.2's fixed buffers of 100 contacts and 500 constraint rows, as the reference models
  // use (mjData's stack grows with njmax squared: 4000 rows would cost 640 MB and 70 ms per world).
  xml << "  <worldbody>\n" << planes.str() << world.str() << "  </worldbody>\n";
  if (!contact.str().empty()) xml << "  <contact>\n" << contact.str() << "  </contact>\n";
  if (!s.welds.empty()) xml << "  <equality>\n" << equality.str() << "  </equality>\n";
  if (!s.tendons.empty()) xml << "  <tendon>\n" << tendons.str() << "  </tendon>\n";
  if (!s.servos.empty()) xml << "  <actuator>\n" << actuators.str() << "  </actuator>\n";
  xml << "</mujoco>\n";
  result_.xml = xml.str();
  return std::move(result_);
}

}  // namespace

CompiledMjcf compile_mjcf(const Scene& scene) { return Writer(scene).run(); }

}  // namespace mujoco_detail

std::string scene_to_mjcf(const Scene& scene) { return mujoco_detail::compile_mjcf(scene).xml; }

}  // namespace goalbench::physics
