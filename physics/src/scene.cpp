#include "goalbench/physics/scene.hpp"

#include <cmath>
#include <stdexcept>

namespace goalbench::physics {

const char* to_string(ShapeType type) {
  switch (type) {
    case ShapeType::Box: return "box";
    case ShapeType::Sphere: return "sphere";
    case ShapeType::Capsule: return "capsule";
    case ShapeType::Cylinder: return "cylinder";
    case ShapeType::Ellipsoid: return "ellipsoid";
    case ShapeType::Plane: return "plane";
    case ShapeType::Mesh: return "mesh";
  }
  return "?";
}

const char* to_string(JointType type) {
  switch (type) {
    case JointType::Fixed: return "fixed";
    case JointType::Revolute: return "revolute";
    case JointType::Prismatic: return "prismatic";
  }
  return "?";
}

int Articulation::link_index(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  return -1;
}

int Articulation::require_link(const std::string& link_name) const {
  const int i = link_index(link_name);
  if (i < 0) throw std::invalid_argument("articulation '" + name + "' has no link '" + link_name + "'");
  return i;
}

int Articulation::joint_index(const std::string& joint_name) const {
  for (std::size_t i = 1; i < links.size(); ++i)
    if (links[i].joint.name == joint_name) return static_cast<int>(i);
  return -1;
}

int Scene::body_index(const std::string& name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  return -1;
}

int Scene::articulation_index(const std::string& name) const {
  for (std::size_t i = 0; i < articulations.size(); ++i)
    if (articulations[i].name == name) return static_cast<int>(i);
  return -1;
}

ContactSoftness mix(const ContactSoftness& a, const ContactSoftness& b) {
  return {(a.time_constant + b.time_constant) / 2, (a.damping_ratio + b.damping_ratio) / 2,
          (a.impedance_min + b.impedance_min) / 2, (a.impedance_max + b.impedance_max) / 2, (a.width + b.width) / 2,
          (a.midpoint + b.midpoint) / 2, (a.power + b.power) / 2};
}

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("scene: " + where + ": " + what);
}

void validate_shapes(const std::vector<Shape>& shapes, const std::string& owner, bool allow_plane) {
  for (const Shape& s : shapes) {
    const std::string where = owner + " shape '" + s.name + "' (" + to_string(s.type) + ")";
    const int used = s.type == ShapeType::Sphere ? 1
                     : (s.type == ShapeType::Capsule || s.type == ShapeType::Cylinder || s.type == ShapeType::Plane) ? 2
                                                                                                                     : 3;
    if (!s.size.head(used).allFinite() || (s.size.head(used).array() <= 0.0).any())
      fail(where, "sizes must be positive");
    if (s.material.contact_dims != 3 && s.material.contact_dims != 4 && s.material.contact_dims != 6)
      fail(where, "contact_dims must be 3, 4 or 6 (MuJoCo's condim; 1 is not supported)");
    const ContactSoftness& c = s.material.softness;
    if (!(c.time_constant > 0 && std::isfinite(c.time_constant)) || !(c.damping_ratio > 0 && std::isfinite(c.damping_ratio)))
      fail(where, "contact softness: time constant and damping ratio must be positive");
    if (!(c.impedance_min > 0 && c.impedance_min < 1) || !(c.impedance_max > 0 && c.impedance_max < 1))
      fail(where, "contact softness: impedances must lie in (0, 1)");
    if (!(c.width >= 0 && std::isfinite(c.width))) fail(where, "contact softness: width must be >= 0");
    if (!(c.midpoint > 0 && c.midpoint < 1) || !(c.power >= 1 && std::isfinite(c.power)))
      fail(where, "contact softness: midpoint must lie in (0, 1) and power be >= 1");
    if (s.type == ShapeType::Mesh && (!s.mesh || s.mesh->vertices.empty()))
      fail(where, "mesh has no vertices");
    if (s.type == ShapeType::Plane && !allow_plane)
      fail(where, "a plane can only belong to a static body");
  }
}

void validate_inertial(const Inertial& in, const std::string& owner, bool moving) {
  if (!std::isfinite(in.mass) || in.mass < 0) fail(owner, "mass must be finite and >= 0");
  if (moving && in.mass <= 0) fail(owner, "a moving link or body needs a positive mass");
  if (!in.inertia.allFinite() || !in.com.allFinite()) fail(owner, "inertial must be finite");
}

void validate_softness(const Softness& s, const std::string& where) {
  if (!(s.time_constant > 0) || !(s.damping_ratio > 0)) fail(where, "time constant and damping ratio must be positive");
  if (!(s.impedance > 0 && s.impedance < 1)) fail(where, "impedance must lie in (0, 1)");
}

}  // namespace

void Scene::validate() const {
  if (!(timestep > 0) || !std::isfinite(timestep)) fail("timestep", "must be positive");
  for (const Articulation& a : articulations) {
    const std::string art = "articulation '" + a.name + "'";
    if (a.links.empty()) fail(art, "has no links");
    for (std::size_t i = 0; i < a.links.size(); ++i) {
      const Link& l = a.links[i];
      const std::string where = art + " link '" + l.name + "'";
      if (i == 0 && l.parent != -1) fail(where, "the root link must come first");
      if (i > 0 && (l.parent < 0 || l.parent >= static_cast<int>(i)))
        fail(where, "parent must come before the link");
      // Massless links are allowed: fixed ones merge into their parent; the backend checks the rest.
      validate_inertial(l.inertial, where, false);
      if (i > 0 && l.joint.type != JointType::Fixed && l.joint.axis.norm() < 1e-9)
        fail(where, "joint '" + l.joint.name + "' has a zero axis");
      if (l.joint.limits && (*l.joint.limits)[0] > (*l.joint.limits)[1])
        fail(where, "joint '" + l.joint.name + "' has lower limit > upper limit");
      if (l.joint.limits) validate_softness(l.joint.limit_softness, where + " joint '" + l.joint.name + "' limit");
      if (!(l.joint.damping >= 0) || !(l.joint.armature >= 0) || !(l.joint.friction_loss >= 0))
        fail(where, "joint '" + l.joint.name + "' damping, armature and friction loss must be >= 0");
      validate_shapes(l.collision, where, false);
    }
  }
  for (const Body& b : bodies) {
    const std::string where = "body '" + b.name + "'";
    validate_inertial(b.inertial, where, !b.is_static);
    validate_shapes(b.collision, where, b.is_static);
  }
  auto check_joint = [&](int art, int link, const std::string& where) {
    if (art < 0 || art >= static_cast<int>(articulations.size())) fail(where, "no such articulation");
    const auto& links = articulations[art].links;
    if (link <= 0 || link >= static_cast<int>(links.size())) fail(where, "no such joint");
  };
  for (const PositionServo& s : servos) {
    const std::string where = "servo '" + s.name + "'";
    check_joint(s.articulation, s.link, where);
    if (articulations[s.articulation].links[s.link].joint.type == JointType::Fixed)
      fail(where, "drives a fixed joint");
    if (s.kp < 0 || s.kv < 0) fail(where, "gains must be >= 0");
  }
  for (const TargetWeld& w : welds) {
    const std::string where = "weld '" + w.name + "'";
    if (w.articulation < 0 || w.articulation >= static_cast<int>(articulations.size()))
      fail(where, "no such articulation");
    if (w.link < 0 || w.link >= static_cast<int>(articulations[w.articulation].links.size()))
      fail(where, "no such link");
    validate_softness(w.softness, where);
  }
  for (const CollisionPair& p : collision_pairs) {
    const std::string where = "collision pair";
    if (p.articulation < 0 || p.articulation >= static_cast<int>(articulations.size())) fail(where, "no such articulation");
    const auto& links = articulations[p.articulation].links;
    for (int link : {p.link_a, p.link_b})
      if (link < 0 || link >= static_cast<int>(links.size())) fail(where, "no such link");
    const std::string named = where + " '" + links[p.link_a].name + "'-'" + links[p.link_b].name + "'";
    if (p.link_a == p.link_b) fail(named, "pairs a link with itself");
    if (links[p.link_a].collision.empty() || links[p.link_b].collision.empty()) fail(named, "a link has no collision shape");
  }
  for (const FixedTendon& t : tendons) {
    const std::string where = "tendon '" + t.name + "'";
    if (t.terms.empty()) fail(where, "has no joints");
    for (const FixedTendon::Term& term : t.terms) {
      check_joint(t.articulation, term.link, where);
      if (articulations[t.articulation].links[term.link].joint.type == JointType::Fixed)
        fail(where, "spans a fixed joint");
      if (!std::isfinite(term.coef)) fail(where, "coefficients must be finite");
    }
    if (!(t.range[0] <= t.range[1])) fail(where, "range lower bound must not exceed the upper");
    validate_softness(t.softness, where);
  }
}

}  // namespace goalbench::physics
