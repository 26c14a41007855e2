// The Bullet backend's build of the description: articulations become btMultiBody trees (fixed
// links merged into their moving parent), bodies become btRigidBody, joint damping, limits,
// tendons and welds become solver rows (drive_constraints.hpp).
#include "bullet_world_impl.hpp"

#include <BulletCollision/CollisionShapes/btCompoundShape.h>

#include <cmath>
#include <stdexcept>

namespace goalbench::physics::bullet {
namespace {

// Revolute joints whose armature is large enough to carry their damping and dry friction
// explicitly (c dt / a <= 0.2).
bool folds_armature(const Joint& j, double dt) {
  // The tolerance keeps models written at the bound (the Shadow hand: c dt = 0.2 a) on one side.
  return j.type == JointType::Revolute && j.armature > 0 && j.damping * dt <= 0.2 * j.armature * (1 + 1e-9);
}


void BulletWorld::configure_object(btCollisionObject* o, const Material& m, FrameRef ref) {
  // Torsional and rolling friction act only with the contact dimensions that carry them; with the
  // max-combine, a contact gets them when either side has them (MuJoCo takes the larger condim).
  o->setFriction(m.sliding_friction);
  o->setSpinningFriction(m.contact_dims >= 4 ? m.torsional_friction : 0.0);
  o->setRollingFriction(m.contact_dims >= 6 ? m.rolling_friction : 0.0);
  o->setRestitution(m.restitution);
  o->setActivationState(DISABLE_DEACTIVATION);
  set_collider_frame(o, ref);
  o->setCollisionFlags(o->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);  // contact_added
  collider_softness_[o] = m.softness;
}

void BulletWorld::build_articulation(int index) {
  const Articulation& desc = scene_.articulations[index];
  ArticulationData a;
  const std::size_t n = desc.links.size();
  a.owner.assign(n, -1);
  a.in_owner.assign(n, Pose{});
  // Fixed links merge into the nearest moving ancestor (or the base).
  for (std::size_t i = 1; i < n; ++i) {
    const Link& l = desc.links[i];
    if (l.joint.type == JointType::Fixed) {
      a.owner[i] = a.owner[l.parent];
      a.in_owner[i] = a.in_owner[l.parent] * l.joint.origin;
    } else {
      a.owner[i] = static_cast<int>(a.moving.size());
      a.moving.push_back(static_cast<int>(i));
    }
  }
  const int num_links = static_cast<int>(a.moving.size());
  // The description link that owns Bullet link b - 1 (b = 0: the base), and its name in messages.
  auto owner_link = [&](int b) { return b == 0 ? 0 : a.moving[b - 1]; };
  auto owner_name = [&](int b) { return desc.name + " link '" + desc.links[owner_link(b)].name + "'"; };
  std::vector<Gathered> gathered(num_links + 1);
  for (std::size_t i = 0; i < n; ++i) {
    Gathered& g = gathered[a.owner[i] + 1];
    g.mass.add(desc.links[i].inertial, a.in_owner[i]);
    g.add_shapes(desc.links[i].collision, a.in_owner[i]);
  }
  // A revolute joint's armature a >= dt c / 0.2 keeps it out of the solver: its damping is a torque.
  // On a fixed base the tree factorisation adds a + dt c to the joint's own diagonal entry of the
  // joint-space inertia (after the body is built, below): MuJoCo's dof_armature, and its Euler
  // integrator's implicit damping, exactly. Bullet's own passes, which serve a floating base, know
  // neither: there a becomes inertia about the axis on the link, which the joint gains exactly but
  // every ancestor joint with a parallel axis gains too (and is coupled to it through), and the
  // damping stays explicit.
  const bool diagonal_armature = desc.fixed_base;
  for (std::size_t i = 1; i < n; ++i) {
    const Joint& j = desc.links[i].joint;
    if (diagonal_armature || !folds_armature(j, scene_.timestep)) continue;
    const Vec3 axis = j.axis.normalized();  // in the link's own frame, which a moving link owns
    gathered[a.owner[i] + 1].mass.inertia += j.armature * axis * axis.transpose();
  }

  a.principal.resize(num_links + 1);
  std::vector<Vec3> moments(num_links + 1, Vec3::Zero());
  for (int b = 0; b <= num_links; ++b) {
    if (b == 0 && desc.fixed_base) continue;  // a fixed base keeps its own frame and no mass
    if (gathered[b].mass.mass <= 0)
      throw std::invalid_argument("bullet: " + owner_name(b) + ": a moving link needs a positive mass");
    std::tie(a.principal[b], moments[b]) = gathered[b].mass.principal();
  }

  const double base_mass = desc.fixed_base ? 0.0 : gathered[0].mass.mass;
  a.body = std::make_unique<btMultiBody>(num_links, base_mass, bt(moments[0]), desc.fixed_base, false);
  a.body->setBaseWorldTransform(bt(desc.base_pose * a.principal[0]));
  for (int b = 1; b <= num_links; ++b) {
    const int li = a.moving[b - 1];
    const Link& l = desc.links[li];
    const int parent_bullet = a.owner[l.parent];
    const Pose& parent_principal = a.principal[parent_bullet + 1];
    const Pose& principal = a.principal[b];
    const Pose joint_in_parent = a.in_owner[l.parent] * l.joint.origin;  // in the parent owner's frame
    const Quat this_in_parent = parent_principal.orientation.conjugate() * joint_in_parent.orientation *
                                principal.orientation;
    const btQuaternion rot_parent_to_this = bt(this_in_parent.conjugate());
    const btVector3 axis = bt(principal.orientation.conjugate() * l.joint.axis.normalized());
    const btVector3 parent_com_to_pivot = bt(parent_principal.inverse().apply(joint_in_parent.position));
    const btVector3 pivot_to_com = bt(principal.orientation.conjugate() * principal.position);
    const double mass = gathered[b].mass.mass;
    if (l.joint.type == JointType::Revolute)
      a.body->setupRevolute(b - 1, mass, bt(moments[b]), parent_bullet, rot_parent_to_this, axis,
                            parent_com_to_pivot, pivot_to_com, true);
    else
      a.body->setupPrismatic(b - 1, mass, bt(moments[b]), parent_bullet, rot_parent_to_this, axis,
                             parent_com_to_pivot, pivot_to_com, true);
  }
  a.body->finalizeMultiDof();
  a.body->setHasSelfCollision(desc.self_collision);
  a.body->setCanSleep(false);
  a.body->setLinearDamping(0);
  a.body->setAngularDamping(0);
  a.body->setMaxCoordinateVelocity(1e3);
  a.body->setUseGyroTerm(true);
  world_->addMultiBody(a.body.get());
  if (diagonal_armature) {
    if (!TreeDynamics::applies(*a.body))
      throw std::logic_error("bullet: articulation '" + desc.name + "': its tree is not one the factorisation serves");
    std::vector<btScalar> diagonal(num_links, 0);
    bool any = false;
    for (int b = 1; b <= num_links; ++b) {
      const Joint& j = desc.links[a.moving[b - 1]].joint;
      if (!folds_armature(j, scene_.timestep)) continue;
      diagonal[b - 1] = static_cast<btScalar>(j.armature + scene_.timestep * j.damping);
      any = true;
    }
    if (any) world_->set_joint_diagonal(a.body.get(), std::move(diagonal));
  }

  for (int b = 0; b <= num_links; ++b) {
    btCollisionShape* shape = make_owner_shape(gathered[b], a.principal[b], owner_name(b));
    if (!shape) continue;
    auto collider = std::make_unique<btMultiBodyLinkCollider>(a.body.get(), b - 1);
    collider->setCollisionShape(shape);
    configure_object(collider.get(), gathered[b].material, FrameRef::of_link(index, owner_link(b)));
    const bool is_static = b == 0 && desc.fixed_base;
    const int group = is_static ? btBroadphaseProxy::StaticFilter : btBroadphaseProxy::DefaultFilter;
    const int mask = is_static ? btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter
                               : btBroadphaseProxy::AllFilter;
    if (is_static) collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    world_->addCollisionObject(collider.get(), group, mask);
    if (b == 0)
      a.body->setBaseCollider(collider.get());
    else
      a.body->getLink(b - 1).m_collider = collider.get();
    a.colliders.push_back(std::move(collider));
  }

  if (a.colliders.empty())
    throw std::invalid_argument("bullet: articulation '" + desc.name +
                                "': needs at least one collision shape (Bullet solves joint rows per collision island)");
  std::vector<JointDrivesConstraint::Joint> driven;
  for (int b = 1; b <= num_links; ++b) {
    const Joint& j = desc.links[a.moving[b - 1]].joint;
    if (folds_armature(j, scene_.timestep)) {
      if (j.damping > 0 || j.friction_loss > 0) {
        const MassProperties& own = gathered[b].mass;  // in the link frame, the joint at its origin
        const Vec3 axis = j.axis.normalized();
        const double inertia = axis.dot(own.inertia * axis) + own.mass * axis.cross(own.com).squaredNorm() +
                               (diagonal_armature ? j.armature : 0.0);
        explicit_passive_.push_back({index, b - 1, j.damping, j.friction_loss, inertia, diagonal_armature});
      }
      if (j.limits) driven.push_back({b - 1, 0.0, 0.0, 0.0, j.limits, j.limit_softness});
    } else if (j.damping > 0 || j.armature > 0 || j.friction_loss > 0 || j.limits) {
      driven.push_back({b - 1, j.damping, j.armature, j.friction_loss, j.limits, j.limit_softness});
    }
    a.body->setJointPos(b - 1, j.initial_position);
  }
  if (!driven.empty()) add_rows(a, std::make_unique<JointDrivesConstraint>(a.body.get(), std::move(driven)));
  std::vector<TendonLimitsConstraint::Tendon> tendons;
  for (const FixedTendon& t : scene_.tendons) {
    if (t.articulation != index) continue;
    TendonLimitsConstraint::Tendon tendon{{}, t.range, t.softness};
    for (const FixedTendon::Term& term : t.terms) tendon.terms.emplace_back(a.owner[term.link], term.coef);
    tendons.push_back(std::move(tendon));
  }
  if (!tendons.empty()) add_rows(a, std::make_unique<TendonLimitsConstraint>(a.body.get(), std::move(tendons)));
  articulations_.push_back(std::move(a));
  update_kinematics(index);
}

void BulletWorld::build_body(int index) {
  const Body& desc = scene_.bodies[index];
  Gathered g;
  g.add_shapes(desc.collision, Pose{});
  BodyData data;
  Vec3 moments = Vec3::Zero();
  double mass = 0;
  if (!desc.is_static) {
    g.mass.add(desc.inertial, Pose{});
    std::tie(data.principal, moments) = g.mass.principal();
    mass = g.mass.mass;
  }
  btCollisionShape* shape = make_owner_shape(g, data.principal, "body '" + desc.name + "'");
  if (!shape) {
    if (!desc.is_static) throw std::invalid_argument("bullet: body '" + desc.name + "': a moving body needs a collision shape");
    shapes_.push_back(std::make_unique<btCompoundShape>());  // a static marker: nothing to touch
    shape = shapes_.back().get();
  }
  btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, bt(moments));
  info.m_startWorldTransform = bt(desc.pose * data.principal);
  data.body = std::make_unique<btRigidBody>(info);
  configure_object(data.body.get(), g.material, FrameRef::of_body(index));
  if (!desc.is_static) {
    data.body->setDamping(0, 0);  // applied by step() as MuJoCo does (BodyData)
    data.body->setSleepingThresholds(0, 0);
    const double dt = scene_.timestep;
    data.damped = desc.linear_damping > 0 || desc.angular_damping > 0;
    data.keep_linear = mass / (mass + dt * desc.linear_damping);
    for (int k = 0; k < 3; ++k) data.keep_angular[k] = moments[k] / (moments[k] + dt * desc.angular_damping);
  }
  world_->addRigidBody(data.body.get());
  if (desc.collision.empty()) data.body->setCollisionFlags(data.body->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
  bodies_.push_back(std::move(data));
}

void BulletWorld::build_welds() {
  for (const TargetWeld& w : scene_.welds) {
    ArticulationData& a = articulations_[w.articulation];
    const int owner = a.owner[w.link];
    const Pose link_in_bullet = a.principal[owner + 1].inverse() * a.in_owner[w.link] * w.link_offset;
    auto weld = std::make_unique<SoftWeldConstraint>(a.body.get(), owner, bt(link_in_bullet.position),
                                                     bt(link_in_bullet.orientation), w.softness);
    welds_.push_back(weld.get());
    add_rows(a, std::move(weld));
    weld_targets_.push_back(w.initial_target);
    welds_.back()->set_target(bt(w.initial_target.position), bt(w.initial_target.orientation));
  }
}

// MuJoCo's body_invweight0 (engine_setconst.c) of a body on Bullet link `link` of articulation
// `index` (-1: the base) whose centre of mass is `com` in the link's frame: the means of the
// diagonals of J M^-1 J^T for its translation and its rotation, with every joint at 0 (the model's
// qpos0) and M with the joints' armature; 0 for a body that cannot move.
std::array<double, 2> BulletWorld::inverse_weight_at_zero(int index, int link, const btVector3& com) {
  ArticulationData& a = articulations_[index];
  btMultiBody* body = a.body.get();
  if (link < 0 && body->hasFixedBase()) return {0, 0};
  const int links = body->getNumLinks();
  const int width = body->getNumDofs() + 6;
  std::vector<btScalar> positions(links);
  for (int l = 0; l < links; ++l) {
    positions[l] = body->getJointPos(l);
    body->setJointPos(l, 0);
  }
  update_kinematics(index);
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  TreeDynamics tree;
  const bool factorised = TreeDynamics::applies(*body);
  if (factorised) {
    std::vector<btScalar> armature(links);
    for (int l = 0; l < links; ++l) armature[l] = btScalar(scene_.articulations[index].links[a.moving[l]].joint.armature);
    tree.factorise(*body, armature.data());
  } else {  // Bullet's own passes, whose articulated inertia carries the armature folded onto the links
    body->computeAccelerationsArticulatedBodyAlgorithmMultiDof(0, scratch_r, scratch_v, scratch_m, false, false, false);
  }
  const btTransform frame = link < 0 ? body->getBaseWorldTransform() : body->getLink(link).m_cachedWorldTransform;
  const btVector3 point = frame * com;
  std::vector<btScalar> jacobian(width), response(width);
  std::array<double, 2> trace{0, 0};
  for (int part = 0; part < 2; ++part)
    for (int axis = 0; axis < 3; ++axis) {
      btVector3 direction(0, 0, 0), zero(0, 0, 0);
      direction[axis] = 1;
      const btVector3& angular = part == 1 ? direction : zero;
      const btVector3& linear = part == 0 ? direction : zero;
      if (factorised) {
        tree.jacobian(link, point, angular, linear, jacobian.data());
        tree.solve(jacobian.data(), response.data());
      } else {
        body->fillConstraintJacobianMultiDof(link, point, angular, linear, jacobian.data(), scratch_r, scratch_v,
                                             scratch_m);
        body->calcAccelerationDeltasMultiDof(jacobian.data(), response.data(), scratch_r, scratch_v);
      }
      for (int i = 0; i < width; ++i) trace[part] += jacobian[i] * response[i] / 3;
    }
  for (int l = 0; l < links; ++l) body->setJointPos(l, positions[l]);  // (a pass with dt = 0 moves no velocity)
  update_kinematics(index);
  return trace;
}

// Every collider's body's translational weight, for MuJoCo's contact law: a free body's is 1/m, a
// static one's 0; Bullet's links are the moving owners of fixed links merged into them, so a merged
// link's geoms take their owner's.
void BulletWorld::find_inverse_weights() {
  if (scene_.contact_law != ContactLaw::MuJoCo) return;  // Bullet's law weighs nothing
  for (const BodyData& b : bodies_) collider_weight_[b.body.get()] = b.body->getInvMass();
  for (std::size_t index = 0; index < articulations_.size(); ++index)
    for (const auto& collider : articulations_[index].colliders)
      collider_weight_[collider.get()] =
          inverse_weight_at_zero(static_cast<int>(index), collider->m_link, btVector3(0, 0, 0))[0];
}

// Our solver rows: the world solves them, each physics step starts them, the articulation owns them.
void BulletWorld::add_rows(ArticulationData& a, std::unique_ptr<StepStartRows> rows) {
  world_->addMultiBodyConstraint(rows.get());
  step_start_rows_.push_back(rows.get());
  a.constraints.push_back(std::move(rows));
}

}  // namespace
}  // namespace goalbench::physics::bullet
