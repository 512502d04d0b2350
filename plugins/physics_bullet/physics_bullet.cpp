// physics.bullet: the reference robot as a Bullet 3.24 btMultiBody (Featherstone), double
// precision (Debian's bullet-float64 libraries).
//
// One multibody: the body is its base, each leg a chain of revolute links on the model's
// axes. The zero configuration of each link is gaitlab's q = 0, so Bullet's joint positions
// are gaitlab's angles. Bullet takes a body's inertia as principal moments in the body's own
// frame, so each Bullet frame is its link's frame turned onto the link's principal axes
// (the identity where the inertia is diagonal already). Position servo: a PD at the physics rate,
// clamped to the actuator's peak torque and applied with addJointTorque (not btMultiBodyJointMotor,
// whose femur impulses were seen to stay zero on a hexapod), the same law as
// physics.ode. The sensed joint torque is that actuator torque plus the joint-limit constraint's
// impulse over the step. Viscous joint damping is applied as a torque; Bullet's own default link
// damping is switched off.
#include <btBulletDynamicsCommon.h>

#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "gaitlab/plugin/backend_support.hpp"
#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/kinematics.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

btVector3 bt(const Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
Vector3d eig(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}
btQuaternion bt(const Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}
Quaterniond eig(const btQuaternion& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

// Collision groups: the robot's parts collide with the terrain only.
constexpr int kTerrainGroup = 1;
constexpr int kRobotGroup = 2;

// Per-contact friction from the terrain's per-cell friction: Bullet calls this for every new
// contact point with the terrain, whose user pointer is its Heightfield.
bool terrain_friction_callback(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                               const btCollisionObjectWrapper* b, int, int) {
  for (const btCollisionObjectWrapper* w : {a, b}) {
    const auto* terrain =
        static_cast<const gaitlab::Heightfield*>(w->getCollisionObject()->getUserPointer());
    if (terrain != nullptr && w->getCollisionObject()->getUserIndex() == kTerrainGroup) {
      const btVector3 p = w == a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
      // The robot part's friction is its factor (a foot's foot_friction, 1 for the body).
      const btCollisionObjectWrapper* part = w == a ? b : a;
      cp.m_combinedFriction =
          terrain->friction(p.x(), p.y()) * part->getCollisionObject()->getFriction();
      cp.m_combinedRestitution = 0;
    }
  }
  return true;
}

class BulletBackend : public gaitlab::PhysicsBackend {
 public:
  explicit BulletBackend(const gaitlab::Params& p)
      : timestep_(p.real("timestep")),
        iterations_(static_cast<int>(p.integer("solver_iterations"))),
        erp_(p.real("erp")),
        contact_erp_(p.real("contact_erp")),
        cfm_(p.real("cfm")),
        two_directions_(p.text("friction_model") == "pyramid"),
        params_(p) {}

  ~BulletBackend() override {
    if (world_) {
      for (auto& c : limits_) {
        if (c) world_->removeMultiBodyConstraint(c.get());
      }
      if (multibody_ != nullptr) world_->removeMultiBody(multibody_.get());
      for (auto& c : colliders_) world_->removeCollisionObject(c.get());
      if (terrain_object_) world_->removeCollisionObject(terrain_object_.get());
    }
  }

  static constexpr std::uint32_t kCapabilities =
      gaitlab::kCapHeightfield | gaitlab::kCapTorqueMode | gaitlab::kCapPositionServo |
      gaitlab::kCapContactForceSplit | gaitlab::kCapJointTorqueSensing | gaitlab::kCapFixedBase |
      gaitlab::kCapFrictionBound | gaitlab::kCapSpeedLimit;
  double timestep() const override { return timestep_; }

  void build(const gaitlab::RobotModel& robot, const gaitlab::Heightfield& terrain,
             const gaitlab::WorldSetup& setup) override {
    if (world_) throw std::logic_error("physics.bullet: build() called twice");
    robot_ = &robot;
    terrain_ = &terrain;
    config_ = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    solver_ = std::make_unique<btMultiBodyConstraintSolver>();
    world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                        solver_.get(), config_.get());
    world_->setGravity(bt(setup.gravity));
    btContactSolverInfo& info = world_->getSolverInfo();
    info.m_numIterations = iterations_;
    info.m_erp = erp_;
    info.m_erp2 = contact_erp_;
    info.m_globalCfm = cfm_;
    info.m_restitution = 0;
    // Two friction directions make the lateral impulses a pyramid and report both.
    info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD |
                        (two_directions_ ? SOLVER_USE_2_FRICTION_DIRECTIONS : 0);
    gContactAddedCallback = &terrain_friction_callback;
    build_terrain(terrain);
    build_robot(robot, setup);
  }

  void apply(const gaitlab::JointCommand& command) override { command_ = command; }

  void step() override {
    multibody_->clearForcesAndTorques();
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      Joint& joint = joints_[j];
      const auto i = static_cast<Eigen::Index>(j);
      const int link = static_cast<int>(j);
      const double q = multibody_->getJointPos(link);
      const double rate = multibody_->getJointVel(link);
      const double asked =
          gaitlab::commanded_torque(command_, i, q, rate, joint.servo.kp, joint.servo.kd);
      // Within the peak and the speed limit (physics_backend.hpp), from the last step.
      joint.applied = gaitlab::speed_limited_torque(
          asked, rate, differences_.joint_accelerations()[i], joint.applied, joint.max_torque,
          joint.max_speed, timestep_, joint.least_inertia);
      multibody_->addJointTorque(link, joint.applied - joint.damping * rate);
    }
    // maxSubSteps 0: exactly one step of `timestep_`, no interpolation.
    world_->stepSimulation(timestep_, 0, timestep_);
    time_ += timestep_;
    // The limits' rows exist once the solver has run. Row 0 pushes the joint up from its lower
    // limit, row 1 down from its upper.
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      const auto& limit = limits_[j];
      joints_[j].limit_torque =
          limit ? (limit->getAppliedImpulse(0) - limit->getAppliedImpulse(1)) / timestep_ : 0.0;
    }
    collect_contacts();
    joint_rates(rates_);
    differences_.update(body_state(), rates_, timestep_);
  }

  void read(gaitlab::RobotState& state) const override {
    joint_rates(state.qd);
    gaitlab::fill_sensed_state(
        state, time_, body_state(), differences_, feet_, [this](std::size_t j) {
          return gaitlab::JointReading{multibody_->getJointPos(static_cast<int>(j)),
                                       joints_[j].applied + joints_[j].limit_torque};
        });
  }

 private:
  struct Joint {
    double max_torque = 0, max_speed = 0, damping = 0;
    double least_inertia = 0;  // kg m^2, the least the joint moves, as simulated
    gaitlab::ServoGains servo;
    double applied = 0;       // N m, actuator torque of the last step
    double limit_torque = 0;  // N m, the limit constraint's torque in the last step
  };

  void build_terrain(const gaitlab::Heightfield& t) {
    heights_ = t.heights();  // row-major, x fastest: Bullet's layout for up axis z
    auto shape = std::make_unique<btHeightfieldTerrainShape>(
        t.nx(), t.ny(), heights_.data(), t.min_height(), t.max_height(), 2, false);
    shape->setLocalScaling(btVector3(t.resolution(), t.resolution(), 1.0));
    terrain_object_ = std::make_unique<btCollisionObject>();
    terrain_object_->setCollisionShape(shape.get());
    // The shape is centred on its bounding box, heights included: move it to the grid.
    const Eigen::Vector2d centre = 0.5 * (t.extent_min() + t.extent_max());
    btTransform tr;
    tr.setIdentity();
    tr.setOrigin(btVector3(centre.x(), centre.y(), 0.5 * (t.min_height() + t.max_height())));
    terrain_object_->setWorldTransform(tr);
    terrain_object_->setFriction(1.0);
    terrain_object_->setRestitution(0.0);
    terrain_object_->setUserPointer(const_cast<gaitlab::Heightfield*>(&t));
    terrain_object_->setUserIndex(kTerrainGroup);
    terrain_object_->setCollisionFlags(terrain_object_->getCollisionFlags() |
                                       btCollisionObject::CF_STATIC_OBJECT |
                                       btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    world_->addCollisionObject(terrain_object_.get(), kTerrainGroup, kRobotGroup);
    shapes_.push_back(std::move(shape));
  }

  // `friction`: a factor on the terrain's coefficient (terrain_friction_callback).
  void add_collider(int link, std::unique_ptr<btCollisionShape> shape, const btTransform& world,
                    double friction) {
    auto collider = std::make_unique<btMultiBodyLinkCollider>(multibody_.get(), link);
    collider->setCollisionShape(shape.get());
    collider->setWorldTransform(world);
    collider->setFriction(friction);
    collider->setRestitution(0.0);
    collider->setUserIndex(kRobotGroup);
    collider->setCollisionFlags(collider->getCollisionFlags() |
                                btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    world_->addCollisionObject(collider.get(), kRobotGroup, kTerrainGroup);
    if (link < 0) {
      multibody_->setBaseCollider(collider.get());
    } else {
      multibody_->getLink(link).m_collider = collider.get();
    }
    shapes_.push_back(std::move(shape));
    colliders_.push_back(std::move(collider));
  }

  // The principal axes of an inertia (columns, a proper rotation) and its moments.
  static std::pair<Matrix3d, Vector3d> principal(const Matrix3d& inertia) {
    if (inertia.isDiagonal(0.0)) return {Matrix3d::Identity(), inertia.diagonal()};
    const Eigen::SelfAdjointEigenSolver<Matrix3d> solver(inertia);
    Matrix3d axes = solver.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) *= -1;
    return {axes, solver.eigenvalues()};
  }

  void build_robot(const gaitlab::RobotModel& robot, const gaitlab::WorldSetup& setup) {
    const gaitlab::Inertial& bm = robot.body().inertial;
    const auto [base_axes, base_moments] = principal(bm.inertia);
    base_axes_ = base_axes;
    const int links = static_cast<int>(robot.joint_count());
    multibody_ =
        std::make_unique<btMultiBody>(links, bm.mass, bt(base_moments), setup.fixed_base, false);
    multibody_->setLinearDamping(0);
    multibody_->setAngularDamping(0);
    multibody_->setHasSelfCollision(false);
    multibody_->setUseGyroTerm(true);
    const Quaterniond body_q = setup.initial_body.orientation;
    btTransform base;
    base.setIdentity();
    base.setOrigin(bt(Vector3d(setup.initial_body.position + body_q * bm.com)));
    base.setRotation(bt(Quaterniond(body_q * Quaterniond(base_axes_))));
    multibody_->setBaseWorldTransform(base);

    joints_.clear();
    foot_links_.clear();
    foot_offsets_.clear();
    for (const gaitlab::LegModel& lm : robot.legs()) {
      Matrix3d parent_axes = base_axes_;
      for (int i = 0; i < lm.joint_count(); ++i) {
        const int link = static_cast<int>(lm.first_joint) + i;
        const gaitlab::JointModel& jm = lm.joints[static_cast<std::size_t>(i)];
        const auto [axes, moments] = principal(jm.link.inertia);
        // This link's frame in its parent's at q = 0, and the pivot from the parent's com.
        Matrix3d parent_to_this_frame;
        Vector3d pivot_from_parent_com;
        if (i == 0) {
          parent_to_this_frame = parent_axes.transpose() * lm.mount_rotation * axes;
          pivot_from_parent_com = parent_axes.transpose() * (lm.mount - bm.com);
        } else {
          const gaitlab::JointModel& parent = lm.joints[static_cast<std::size_t>(i) - 1];
          parent_to_this_frame = parent_axes.transpose() * jm.origin_rotation * axes;
          pivot_from_parent_com = parent_axes.transpose() * (jm.origin - parent.link.com);
        }
        // Bullet wants the rotation taking parent-frame vectors into this frame.
        multibody_->setupRevolute(link, jm.link.mass, bt(moments), i == 0 ? -1 : link - 1,
                                  bt(Quaterniond(parent_to_this_frame).conjugate()),
                                  bt(Vector3d(axes.transpose() * jm.axis)),
                                  bt(pivot_from_parent_com),
                                  bt(Vector3d(axes.transpose() * jm.link.com)), true);
        Joint joint;
        joint.max_torque = jm.max_torque;
        joint.max_speed = jm.max_speed;
        joint.least_inertia = gaitlab::simulated_least_inertia(jm);
        joint.damping = jm.damping;
        joint.servo = gaitlab::servo_gains(jm, params_, timestep_);
        joints_.push_back(joint);
        parent_axes = axes;
      }
      foot_links_.push_back(static_cast<int>(lm.first_joint) + lm.joint_count() - 1);
      foot_offsets_.push_back(parent_axes.transpose() * (lm.foot - lm.joints.back().link.com));
    }
    multibody_->finalizeMultiDof();  // sizes the state: velocities and positions only after it
    multibody_->setBaseVel(bt(setup.initial_body.linear_velocity));
    multibody_->setBaseOmega(bt(setup.initial_body.angular_velocity));
    const Eigen::VectorXd q0 =
        setup.initial_q.size() == static_cast<Eigen::Index>(robot.joint_count())
            ? setup.initial_q
            : robot.standing_q();
    for (int j = 0; j < links; ++j) multibody_->setJointPos(j, q0[j]);
    world_->addMultiBody(multibody_.get());
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    world_to_local.resize(links + 1);  // Bullet indexes these, it does not size them
    local_origin.resize(links + 1);
    multibody_->forwardKinematics(world_to_local, local_origin);

    // Colliders: the body's shapes and a sphere at each leg's foot.
    auto body_shapes = std::make_unique<btCompoundShape>();
    for (const gaitlab::BodyShape& shape : robot.body().shapes) {
      btTransform at;
      at.setIdentity();
      at.setOrigin(bt(Vector3d(base_axes_.transpose() * (shape.position - bm.com))));
      at.setRotation(bt(Quaterniond(Matrix3d(base_axes_.transpose() * shape.rotation))));
      switch (shape.kind) {
        case gaitlab::BodyShape::Kind::Box:
          box_shapes_.push_back(std::make_unique<btBoxShape>(bt(Vector3d(0.5 * shape.size))));
          break;
        case gaitlab::BodyShape::Kind::Sphere:
          box_shapes_.push_back(std::make_unique<btSphereShape>(shape.size.x()));
          break;
        case gaitlab::BodyShape::Kind::Cylinder:
          box_shapes_.push_back(std::make_unique<btCylinderShapeZ>(
              btVector3(shape.size.x(), shape.size.x(), 0.5 * shape.size.y())));
          break;
      }
      body_shapes->addChildShape(at, box_shapes_.back().get());
    }
    add_collider(-1, std::move(body_shapes), base, 1.0);
    for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
      auto compound = std::make_unique<btCompoundShape>();
      btTransform at_foot;
      at_foot.setIdentity();
      at_foot.setOrigin(bt(foot_offsets_[leg]));
      box_shapes_.push_back(std::make_unique<btSphereShape>(robot.leg(leg).foot_radius));
      compound->addChildShape(at_foot, box_shapes_.back().get());
      const int link = foot_links_[leg];
      btTransform tr;
      tr.setIdentity();
      tr.setOrigin(multibody_->localPosToWorld(link, btVector3(0, 0, 0)));
      tr.setRotation(multibody_->getLink(link).m_cachedWorldTransform.getRotation());
      add_collider(link, std::move(compound), tr, robot.leg(leg).foot_friction);
    }
    multibody_->updateCollisionObjectWorldTransforms(world_to_local, local_origin);

    for (int link = 0; link < links; ++link) {
      const gaitlab::JointModel& jm = robot.joint(static_cast<std::size_t>(link));
      if (!std::isfinite(jm.lower) || !std::isfinite(jm.upper)) {
        limits_.push_back(nullptr);  // a continuous joint: no limit rows
        continue;
      }
      limits_.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(multibody_.get(), link,
                                                                          jm.lower, jm.upper));
      limits_.back()
          ->finalizeMultiDof();  // allocates its rows now: their impulses are read each step
      world_->addMultiBodyConstraint(limits_.back().get());
    }
    feet_.assign(robot.leg_count(), gaitlab::FootContact{});
    joint_rates(rates_);
    differences_.start(body_state(), rates_);
  }

  // Velocity of a point fixed to `link`, world frame.
  Vector3d point_velocity(int link, const Vector3d& point_world) const {
    std::vector<btVector3> omega(static_cast<std::size_t>(multibody_->getNumLinks() + 1));
    std::vector<btVector3> vel(omega.size());
    // Spatial velocities of every link, each in its own frame at its centre of mass.
    multibody_->compTreeLinkVelocities(omega.data(), vel.data());
    const auto k = static_cast<std::size_t>(link + 1);
    const btTransform& tr = multibody_->getLink(link).m_cachedWorldTransform;
    const Matrix3d r = eig(tr.getRotation()).toRotationMatrix();
    const Vector3d w = r * eig(omega[k]);
    const Vector3d v = r * eig(vel[k]);
    return v + w.cross(point_world - eig(tr.getOrigin()));
  }

  void collect_contacts() {
    sums_.resize(feet_.size());
    for (gaitlab::FootContactSum& s : sums_) s.clear();
    for (int m = 0; m < dispatcher_->getNumManifolds(); ++m) {
      const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
      const auto* a = btMultiBodyLinkCollider::upcast(manifold->getBody0());
      const auto* b = btMultiBodyLinkCollider::upcast(manifold->getBody1());
      const btMultiBodyLinkCollider* foot_collider = a != nullptr ? a : b;
      if (foot_collider == nullptr || (a != nullptr && b != nullptr)) continue;
      const double sign = a != nullptr ? 1.0 : -1.0;  // impulses act on body 0 along +normal
      const int link = foot_collider->m_link;
      const auto it = std::find(foot_links_.begin(), foot_links_.end(), link);
      if (it == foot_links_.end()) continue;  // the body box touching the ground: no foot
      const std::size_t leg = static_cast<std::size_t>(it - foot_links_.begin());
      for (int c = 0; c < manifold->getNumContacts(); ++c) {
        const btManifoldPoint& pt = manifold->getContactPoint(c);
        if (pt.getAppliedImpulse() <= 0 && pt.getDistance() > 0) continue;  // near, not touching
        const Vector3d impulse = eig(pt.m_normalWorldOnB) * pt.getAppliedImpulse() +
                                 eig(pt.m_lateralFrictionDir1) * pt.m_appliedImpulseLateral1 +
                                 eig(pt.m_lateralFrictionDir2) * pt.m_appliedImpulseLateral2;
        const Vector3d force = sign * impulse / timestep_;
        Vector3d up = sign * eig(pt.m_normalWorldOnB);  // out of the ground, into the foot
        const Vector3d position =
            eig(a != nullptr ? pt.getPositionWorldOnB() : pt.getPositionWorldOnA());
        sums_[leg].add(position, up, force);
      }
    }
    for (std::size_t leg = 0; leg < feet_.size(); ++leg) {
      const Vector3d v = sums_[leg].empty() ? Vector3d(0, 0, 0)
                                            : point_velocity(foot_links_[leg], sums_[leg].point());
      feet_[leg] = sums_[leg].finish(v);
    }
  }

  gaitlab::BodyState body_state() const {
    gaitlab::BodyState s;
    // Base to world, then the body frame from the base's principal axes.
    const Quaterniond q =
        eig(multibody_->getWorldToBaseRot()).conjugate() * Quaterniond(base_axes_).conjugate();
    const Vector3d com = eig(multibody_->getBasePos());
    s.orientation = q;
    s.position = com - q * robot_->body().inertial.com;
    s.angular_velocity = eig(multibody_->getBaseOmega());
    s.linear_velocity = eig(multibody_->getBaseVel()) + s.angular_velocity.cross(s.position - com);
    return s;
  }

  // Into `qd` (sized once): no allocation per step.
  void joint_rates(Eigen::VectorXd& qd) const {
    qd.resize(static_cast<Eigen::Index>(joints_.size()));
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      qd[static_cast<Eigen::Index>(j)] = multibody_->getJointVel(static_cast<int>(j));
    }
  }

  double timestep_;
  int iterations_;
  double erp_, contact_erp_, cfm_;
  bool two_directions_;
  gaitlab::Params params_;  // servo_kp, servo_kd
  const gaitlab::RobotModel* robot_ = nullptr;
  const gaitlab::Heightfield* terrain_ = nullptr;
  // Declared in construction order; destroyed in reverse, the world before what it uses.
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_, box_shapes_;
  std::vector<double> heights_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::unique_ptr<btCollisionObject> terrain_object_;
  std::unique_ptr<btMultiBody> multibody_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits_;
  std::vector<Joint> joints_;
  std::vector<int> foot_links_;                // each leg's last link
  Matrix3d base_axes_ = Matrix3d::Identity();  // the body's principal axes, body frame
  std::vector<Vector3d> foot_offsets_;
  std::vector<gaitlab::FootContact> feet_;
  gaitlab::JointCommand command_;
  double time_ = 0;
  gaitlab::FiniteDifferences differences_;
  Eigen::VectorXd rates_;                      // the joint rates after the last step
  std::vector<gaitlab::FootContactSum> sums_;  // per foot, reused every step
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::kTimestepParam,
    gaitlab::integer_param("solver_iterations", "100", 1, 10000,
                           "iterations of the sequential-impulse solver per step"),
    gaitlab::real_param("erp", "0.2", 0.0, 1.0, "", "error reduction of joint constraints"),
    gaitlab::real_param("contact_erp", "0.2", 0.0, 1.0, "", "error reduction of contacts"),
    // With cfm 0 the six feet's contact problem is singular (statically indeterminate) and
    // the iterative solver wanders between its solutions: the body oscillates slowly and each
    // standing foot stores 7-14% of its load as friction. A little compliance makes the
    // solution unique (measured: body height within 0.1 um of ODE's, friction 2%).
    gaitlab::real_param("cfm", "1e-5", 0.0, 1.0, "",
                        "constraint force mixing (softness) of contacts and limits"),
    gaitlab::choice_param("friction_model", "pyramid", "pyramid|sliding_direction",
                          "pyramid: two friction directions, each limited to mu * normal; "
                          "sliding_direction: one, along the relative velocity"),
    gaitlab::kServoKpParam,
    gaitlab::kServoKdParam,
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Physics, BulletBackend, "physics.bullet", "1.0.0",
               "Bullet 3.24 btMultiBody (double): Featherstone legs, heightfield contact", kParams)
