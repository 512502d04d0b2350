// physics.ode: the reference robot in ODE 0.16 (double precision, Debian's libode-dev).
//
// Bodies sit at their centres of mass (ODE requires it), built directly in the initial
// posture so each hinge's zero angle is that posture: q = q0 + hinge angle. Each hinge is
// attached (child, parent) so its angle, rate and dJointAddHingeTorque are positive about
// the joint axis for the child, as gaitlab's joints are.
//
// Position servo: a PD at the physics rate (kp, kd parameters), clamped to the actuator's
// peak torque and applied with dJointAddHingeTorque, the same law as physics.bullet, where
// the gains are given (the chapter's servos); where they are derived, the same PD solved with
// the step as ODE's joint motor (`servo`, see apply_joint_torques). The sensed joint torque is
// the actuator torque applied plus the joint's constraint torque about the axis (limits and
// motor, from dJointFeedback): what the joint transmits about its axis. Viscous joint damping
// is applied as a torque, or within the motor.
#include <ode/ode.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "gaitlab/plugin/backend_support.hpp"
#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/kinematics.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

Vector3d to_eigen(const dReal* v) {
  return {v[0], v[1], v[2]};
}

void set_rotation(dBodyID body, const Matrix3d& r) {
  dMatrix3 m;  // 3 x 4, row major, the fourth column unused
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[4 * i + j] = r(i, j);
    m[4 * i + 3] = 0;
  }
  dBodySetRotation(body, m);
}

Matrix3d rotation_of(dBodyID body) {
  const dReal* q = dBodyGetQuaternion(body);  // w, x, y, z
  return Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
}

// Geom tags, stored as geom data: which part of the robot touched the ground.
constexpr std::intptr_t kTerrainTag = -2;
constexpr std::intptr_t kBodyTag = -1;

class OdeBackend : public gaitlab::PhysicsBackend {
 public:
  explicit OdeBackend(const gaitlab::Params& p)
      : timestep_(p.real("timestep")),
        quickstep_(p.text("solver") == "quickstep"),
        iterations_(static_cast<int>(p.integer("quickstep_iterations"))),
        erp_(p.real("erp")),
        cfm_(p.real("cfm")),
        contact_erp_(p.real("contact_erp")),
        contact_cfm_(p.real("contact_cfm")),
        pyramid_(p.text("friction_model") == "pyramid"),
        max_contacts_(static_cast<int>(p.integer("max_contacts"))),
        params_(p),
        trimesh_(p.text("terrain_geom") == "trimesh") {
    // ODE's process-wide data: made on first use (not when the module is opened) and freed
    // by dCloseODE when the module is unloaded.
    struct OdeLibrary {
      OdeLibrary() { dInitODE2(0); }
      ~OdeLibrary() { dCloseODE(); }
    };
    static const OdeLibrary library;
  }

  ~OdeBackend() override {
    if (contacts_ != nullptr) dJointGroupDestroy(contacts_);
    if (space_ != nullptr) dSpaceDestroy(space_);  // destroys its geoms
    if (heightfield_data_ != nullptr) dGeomHeightfieldDataDestroy(heightfield_data_);
    if (trimesh_data_ != nullptr) dGeomTriMeshDataDestroy(trimesh_data_);
    if (world_ != nullptr) dWorldDestroy(world_);  // destroys bodies and joints
  }

  // Not kCapFrictionBound: ODE's solvers (dWorldStep and dWorldQuickStep alike) return
  // friction above mu times the normal force at lightly loaded contact points, single points
  // in the contact joint's own frame (up to 30 times the pyramid's bound in the conformance
  // suite's slide across bumps).
  static constexpr std::uint32_t kCapabilities =
      gaitlab::kCapHeightfield | gaitlab::kCapTorqueMode | gaitlab::kCapPositionServo |
      gaitlab::kCapContactForceSplit | gaitlab::kCapJointTorqueSensing | gaitlab::kCapFixedBase |
      gaitlab::kCapSpeedLimit;
  double timestep() const override { return timestep_; }

  void build(const gaitlab::RobotModel& robot, const gaitlab::Heightfield& terrain,
             const gaitlab::WorldSetup& setup) override {
    if (world_ != nullptr) throw std::logic_error("physics.ode: build() called twice");
    robot_ = &robot;
    terrain_ = &terrain;
    // QuickStep reorders constraints with ODE's one process-wide generator: reseed it.
    dRandSetSeed(static_cast<unsigned long>(setup.seed));
    world_ = dWorldCreate();
    dWorldSetGravity(world_, setup.gravity.x(), setup.gravity.y(), setup.gravity.z());
    dWorldSetERP(world_, erp_);
    dWorldSetCFM(world_, cfm_);
    dWorldSetQuickStepNumIterations(world_, iterations_);
    // No allowed penetration: feet rest at the surface, not a layer inside it.
    dWorldSetContactSurfaceLayer(world_, 0.0);
    dWorldSetAutoDisableFlag(world_, 0);
    space_ = dSimpleSpaceCreate(nullptr);
    contacts_ = dJointGroupCreate(0);
    build_terrain(terrain);
    build_robot(robot, setup);
  }

  void apply(const gaitlab::JointCommand& command) override { command_ = command; }

  void step() override {
    apply_joint_torques();
    dJointGroupEmpty(contacts_);
    contact_count_ = 0;
    dSpaceCollide(space_, this, &OdeBackend::near_callback);
    if (quickstep_) {
      dWorldQuickStep(world_, timestep_);
    } else {
      dWorldStep(world_, timestep_);
    }
    time_ += timestep_;
    collect_contact_forces();
    joint_rates(rates_);
    differences_.update(body_state(), rates_, timestep_);
  }

  void read(gaitlab::RobotState& state) const override {
    joint_rates(state.qd);
    gaitlab::fill_sensed_state(
        state, time_, body_state(), differences_, feet_, [this](std::size_t j) {
          return gaitlab::JointReading{joint_angle(j), joints_[j].applied + limit_torque(j)};
        });
  }

 private:
  struct Joint {
    dJointID hinge = nullptr;
    dBodyID child = nullptr;
    double q0 = 0;  // rad, the posture it was built in
    double lower = 0, upper = 0, max_torque = 0, max_speed = 0, damping = 0;
    double least_inertia = 0;  // kg m^2, the least the joint moves, as simulated
    bool motor_row = false;    // driven by the motor row in the last step (the implicit servo)
    gaitlab::ServoGains servo;
    bool implicit = false;  // the servo as ODE's joint motor, solved with the step
    double applied = 0;     // N m, actuator torque of the last step
    dJointFeedback feedback{};
  };
  struct Contact {
    int leg = -1;
    dJointID joint = nullptr;
    Vector3d position, normal;  // world; normal out of the ground
  };

  void build_terrain(const gaitlab::Heightfield& t) {
    if (trimesh_) {
      build_terrain_mesh(t);
    } else {
      build_terrain_heightfield(t);
    }
  }

  // The grid as a triangle mesh: two triangles per cell, wound counter-clockwise from above.
  void build_terrain_mesh(const gaitlab::Heightfield& t) {
    const int nx = t.nx(), ny = t.ny();
    vertices_.clear();
    triangles_.clear();
    for (int iy = 0; iy < ny; ++iy) {
      for (int ix = 0; ix < nx; ++ix) {
        vertices_.push_back(t.origin().x() + ix * t.resolution());
        vertices_.push_back(t.origin().y() + iy * t.resolution());
        vertices_.push_back(t.at(ix, iy));
      }
    }
    const auto v = [nx](int ix, int iy) { return static_cast<dTriIndex>(iy * nx + ix); };
    for (int iy = 0; iy + 1 < ny; ++iy) {
      for (int ix = 0; ix + 1 < nx; ++ix) {
        for (dTriIndex i : {v(ix, iy), v(ix + 1, iy), v(ix + 1, iy + 1), v(ix, iy),
                            v(ix + 1, iy + 1), v(ix, iy + 1)}) {
          triangles_.push_back(i);
        }
      }
    }
    trimesh_data_ = dGeomTriMeshDataCreate();
    dGeomTriMeshDataBuildDouble(trimesh_data_, vertices_.data(), 3 * sizeof(double),
                                static_cast<int>(vertices_.size() / 3), triangles_.data(),
                                static_cast<int>(triangles_.size()), 3 * sizeof(dTriIndex));
    dGeomID mesh = dCreateTriMesh(space_, trimesh_data_, nullptr, nullptr, nullptr);
    dGeomSetData(mesh, reinterpret_cast<void*>(kTerrainTag));
  }

  void build_terrain_heightfield(const gaitlab::Heightfield& t) {
    // ODE's heightfield is y-up, centred on its geom, indexed [x + z * width]. Rotated +90
    // degrees about x its y is world z and its z is world -y, so rows go in reverse.
    const int nx = t.nx(), ny = t.ny();
    heights_.resize(static_cast<std::size_t>(nx) * ny);
    for (int iz = 0; iz < ny; ++iz) {
      for (int ix = 0; ix < nx; ++ix)
        heights_[static_cast<std::size_t>(iz) * nx + ix] = t.at(ix, ny - 1 - iz);
    }
    const double width = (nx - 1) * t.resolution(), depth = (ny - 1) * t.resolution();
    heightfield_data_ = dGeomHeightfieldDataCreate();
    // Thickness: solid ground 1 m below the lowest point, so nothing tunnels under it.
    dGeomHeightfieldDataBuildDouble(heightfield_data_, heights_.data(), 0, width, depth, nx, ny,
                                    1.0, 0.0, 1.0, 0);
    dGeomHeightfieldDataSetBounds(heightfield_data_, t.min_height(), t.max_height());
    dGeomID hf = dCreateHeightfield(space_, heightfield_data_, 1);
    dMatrix3 r;
    dRFromAxisAndAngle(r, 1, 0, 0, M_PI / 2);
    dGeomSetRotation(hf, r);
    const Eigen::Vector2d centre = 0.5 * (t.extent_min() + t.extent_max());
    dGeomSetPosition(hf, centre.x(), centre.y(), 0.0);
    dGeomSetData(hf, reinterpret_cast<void*>(kTerrainTag));
  }

  // A body at its centre of mass `com_world`, turned by `r`; `inertia` about the com in the
  // body's own axes.
  dBodyID make_body(double mass, const Matrix3d& inertia, const Vector3d& com_world,
                    const Matrix3d& r) {
    dBodyID b = dBodyCreate(world_);
    dMass m;
    dMassSetParameters(&m, mass, 0, 0, 0, inertia(0, 0), inertia(1, 1), inertia(2, 2),
                       inertia(0, 1), inertia(0, 2), inertia(1, 2));
    dBodySetMass(b, &m);
    dBodySetPosition(b, com_world.x(), com_world.y(), com_world.z());
    set_rotation(b, r);
    return b;
  }

  void build_robot(const gaitlab::RobotModel& robot, const gaitlab::WorldSetup& setup) {
    const gaitlab::Inertial& bm = robot.body().inertial;
    body_rotation0_ = setup.initial_body.orientation.toRotationMatrix();
    const Matrix3d& rb = body_rotation0_;
    const Vector3d origin = setup.initial_body.position;
    body_ = make_body(bm.mass, bm.inertia, origin + rb * bm.com, rb);
    dBodySetLinearVel(body_, setup.initial_body.linear_velocity.x(),
                      setup.initial_body.linear_velocity.y(),
                      setup.initial_body.linear_velocity.z());
    dBodySetAngularVel(body_, setup.initial_body.angular_velocity.x(),
                       setup.initial_body.angular_velocity.y(),
                       setup.initial_body.angular_velocity.z());
    for (const gaitlab::BodyShape& shape : robot.body().shapes) add_body_shape(shape, bm.com);
    if (setup.fixed_base) {
      dJointID fix = dJointCreateFixed(world_, nullptr);
      dJointAttach(fix, body_, nullptr);
      dJointSetFixed(fix);
    }
    feet_.assign(robot.leg_count(), gaitlab::FootContact{});
    foot_bodies_.clear();
    foot_friction_.clear();
    const Eigen::VectorXd q0 =
        setup.initial_q.size() == static_cast<Eigen::Index>(robot.joint_count())
            ? setup.initial_q
            : robot.standing_q();
    for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
      const gaitlab::LegModel& lm = robot.leg(leg);
      const gaitlab::LegVector q_leg = q0.segment(lm.first_joint, lm.joint_count());
      const gaitlab::LegFrames f = gaitlab::leg_frames(lm, q_leg);
      const Matrix3d to_world = rb * gaitlab::leg_rotation(lm);
      const auto world_point = [&](const Vector3d& p_leg) {
        return origin + rb * lm.mount + to_world * p_leg;
      };
      dBodyID parent = body_;
      for (int i = 0; i < lm.joint_count(); ++i) {
        const gaitlab::JointModel& jm = lm.joints[static_cast<std::size_t>(i)];
        dBodyID b = make_body(jm.link.mass, jm.link.inertia, world_point(f.link_com[i]),
                              to_world * f.link_rotation[i]);
        Joint joint;
        joint.hinge = dJointCreateHinge(world_, nullptr);
        dJointAttach(joint.hinge, b, parent);
        const Vector3d anchor = world_point(f.joint_position[i]);
        const Vector3d axis = to_world * f.joint_axis[i];
        dJointSetHingeAnchor(joint.hinge, anchor.x(), anchor.y(), anchor.z());
        dJointSetHingeAxis(joint.hinge, axis.x(), axis.y(), axis.z());
        joint.child = b;
        joint.q0 = q_leg[i];
        joint.lower = jm.lower;
        joint.upper = jm.upper;
        joint.max_torque = jm.max_torque;
        joint.max_speed = jm.max_speed;
        joint.least_inertia = gaitlab::simulated_least_inertia(jm);
        joint.damping = jm.damping;
        joint.implicit = gaitlab::servo_solved_with_step(jm, params_);
        joint.servo = joint.implicit ? gaitlab::implicit_servo_gains(jm, params_, timestep_)
                                     : gaitlab::servo_gains(jm, params_, timestep_);
        // ODE's stops must lie within [-pi, pi] of the build posture; a continuous joint has none.
        if (std::isfinite(joint.lower)) {
          dJointSetHingeParam(joint.hinge, dParamLoStop, std::max(-M_PI, joint.lower - joint.q0));
        }
        if (std::isfinite(joint.upper)) {
          dJointSetHingeParam(joint.hinge, dParamHiStop, std::min(M_PI, joint.upper - joint.q0));
        }
        joints_.push_back(joint);
        parent = b;
      }
      // The foot: a sphere on the last link, at the chain's foot point.
      const gaitlab::JointModel& last = lm.joints.back();
      const Vector3d offset = lm.foot - last.link.com;
      dGeomID foot = dCreateSphere(space_, lm.foot_radius);
      dGeomSetBody(foot, parent);
      dGeomSetOffsetPosition(foot, offset.x(), offset.y(), offset.z());
      dGeomSetData(foot, reinterpret_cast<void*>(static_cast<std::intptr_t>(leg)));
      foot_bodies_.push_back(parent);
      foot_friction_.push_back(lm.foot_friction);
    }
    // At most max_contacts per robot geom (feet and body) against the one terrain geom.
    // Sized once: ODE keeps pointers into these buffers through each step.
    contact_feedback_.resize((robot.leg_count() + 1) * static_cast<std::size_t>(max_contacts_));
    contacts_info_.resize(contact_feedback_.size());
    // Feedback pointers must stay put: set them once the vector no longer grows.
    for (Joint& j : joints_) dJointSetFeedback(j.hinge, &j.feedback);
    differences_.start(body_state(),
                       Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joints_.size())));
  }

  // A collision shape of the body; its body sits at the com, the shape at its place.
  void add_body_shape(const gaitlab::BodyShape& shape, const Vector3d& com) {
    dGeomID g = nullptr;
    switch (shape.kind) {
      case gaitlab::BodyShape::Kind::Box:
        g = dCreateBox(space_, shape.size.x(), shape.size.y(), shape.size.z());
        break;
      case gaitlab::BodyShape::Kind::Sphere: g = dCreateSphere(space_, shape.size.x()); break;
      case gaitlab::BodyShape::Kind::Cylinder:
        g = dCreateCylinder(space_, shape.size.x(), shape.size.y());
        break;
    }
    dGeomSetBody(g, body_);
    const Vector3d p = shape.position - com;
    dGeomSetOffsetPosition(g, p.x(), p.y(), p.z());
    dMatrix3 m;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m[4 * i + j] = shape.rotation(i, j);
      m[4 * i + 3] = 0;
    }
    dGeomSetOffsetRotation(g, m);
    dGeomSetData(g, reinterpret_cast<void*>(kBodyTag));
  }

  static void near_callback(void* data, dGeomID a, dGeomID b) {
    static_cast<OdeBackend*>(data)->collide(a, b);
  }

  void collide(dGeomID a, dGeomID b) {
    auto tag = [](dGeomID g) { return reinterpret_cast<std::intptr_t>(dGeomGetData(g)); };
    // Only the robot against the terrain: the robot's own parts never collide.
    if (tag(a) != kTerrainTag && tag(b) != kTerrainTag) return;
    if (tag(a) == kTerrainTag) std::swap(a, b);  // a: robot part, b: terrain
    std::vector<dContactGeom> geoms(static_cast<std::size_t>(max_contacts_));
    const int n = dCollide(a, b, max_contacts_, geoms.data(), sizeof(dContactGeom));
    for (int i = 0; i < n; ++i) {
      dContact c{};
      c.geom = geoms[static_cast<std::size_t>(i)];
      Vector3d normal = to_eigen(c.geom.normal);
      const Vector3d position = to_eigen(c.geom.pos);
      c.surface.mode = dContactSoftERP | dContactSoftCFM | (pyramid_ ? dContactApprox1 : 0);
      // The pair's coefficient: the terrain's times the foot's factor (1 for the body).
      const std::intptr_t part = tag(a);
      c.surface.mu = terrain_->friction(position.x(), position.y()) *
                     (part >= 0 ? foot_friction_[static_cast<std::size_t>(part)] : 1.0);
      c.surface.soft_erp = contact_erp_;
      c.surface.soft_cfm = contact_cfm_;
      if (contact_count_ >= contact_feedback_.size()) return;  // cannot happen: sized in build
      dJointID joint = dJointCreateContact(world_, contacts_, &c);
      dJointAttach(joint, dGeomGetBody(a), nullptr);
      dJointSetFeedback(joint, &contact_feedback_[contact_count_]);
      // ODE's normal points out of the terrain when it is the second geom; make sure.
      if (normal.z() < 0) normal = -normal;
      contacts_info_[contact_count_] = {static_cast<int>(tag(a)), joint, position, normal};
      ++contact_count_;
    }
  }

  void collect_contact_forces() {
    sums_.resize(feet_.size());
    for (gaitlab::FootContactSum& s : sums_) s.clear();
    for (std::size_t k = 0; k < contact_count_; ++k) {
      const Contact& c = contacts_info_[k];
      if (c.leg < 0) continue;  // the body box touching the ground is not a foot contact
      // f1: the force of the ground on the foot's body.
      sums_[static_cast<std::size_t>(c.leg)].add(c.position, c.normal,
                                                 to_eigen(contact_feedback_[k].f1));
    }
    for (std::size_t leg = 0; leg < feet_.size(); ++leg) {
      Vector3d velocity(0, 0, 0);
      if (!sums_[leg].empty()) {
        const Vector3d p = sums_[leg].point();
        dVector3 v;
        dBodyGetPointVel(foot_bodies_[leg], p.x(), p.y(), p.z(), v);
        velocity = to_eigen(v);
      }
      feet_[leg] = sums_[leg].finish(velocity);
    }
  }

  double joint_angle(std::size_t j) const {
    return joints_[j].q0 + dJointGetHingeAngle(joints_[j].hinge);
  }

  // The limit constraint's torque about the joint axis, from the hinge's feedback.
  double limit_torque(std::size_t j) const {
    const Joint& joint = joints_[j];
    dVector3 anchor, axis;
    dJointGetHingeAnchor(joint.hinge, anchor);
    dJointGetHingeAxis(joint.hinge, axis);
    const Vector3d com = to_eigen(dBodyGetPosition(joint.child));
    const Vector3d moment =
        to_eigen(joint.feedback.t1) + (com - to_eigen(anchor)).cross(to_eigen(joint.feedback.f1));
    return moment.dot(to_eigen(axis));
  }

  void apply_joint_torques() {
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      Joint& joint = joints_[j];
      const auto i = static_cast<Eigen::Index>(j);
      const double q = joint_angle(j);
      const double rate = dJointGetHingeAngleRate(joint.hinge);
      // The last step, for the speed limit (physics_backend.hpp): the joint's acceleration over
      // it and the actuator's torque in it (a motor row's is in the joint's feedback).
      const double accel = differences_.joint_accelerations()[i];
      const double last_torque = joint.motor_row ? limit_torque(j) : joint.applied;
      joint.applied = 0;
      joint.motor_row = joint.implicit &&
                        command_.mode == gaitlab::JointCommand::Mode::PositionServo &&
                        command_.target_position.size() > i;
      if (joint.motor_row) {
        // The PD at the end of the step, tau = kp (q_t - q - h v') + kd (v_t - v') - c v' + ff
        // (the feed-forward), as ODE's joint motor: a velocity row J v' = vel - CFM tau, tau
        // within +-FMax, so 1 / CFM = kd + c + h kp and vel = CFM (kp (q_t - q) + kd v_t + ff). Its
        // torque is in the joint's feedback (limit_torque), with the stops'. FMax is the effort,
        // or, where the row pushes the joint toward its speed limit, the drive that keeps it
        // within.
        const double target_rate =
            command_.target_velocity.size() > i ? command_.target_velocity[i] : 0.0;
        const double cfm = 1.0 / (joint.servo.kd + joint.damping + timestep_ * joint.servo.kp);
        const double vel =
            cfm * (joint.servo.kp * (command_.target_position[i] - q) +
                   joint.servo.kd * target_rate + gaitlab::feed_forward(command_, i));
        const double push = vel > rate ? joint.max_torque : -joint.max_torque;
        const double drive =
            gaitlab::speed_limited_torque(push, rate, accel, last_torque, joint.max_torque,
                                          joint.max_speed, timestep_, joint.least_inertia);
        set_motor(joint, cfm, vel, std::abs(drive));  // never reversed: push's sign, or 0
        continue;
      }
      if (joint.implicit) dJointSetHingeParam(joint.hinge, dParamFMax, 0);  // the motor off
      const double wanted =
          gaitlab::commanded_torque(command_, i, q, rate, joint.servo.kp, joint.servo.kd);
      joint.applied =
          gaitlab::speed_limited_torque(wanted, rate, accel, last_torque, joint.max_torque,
                                        joint.max_speed, timestep_, joint.least_inertia);
      dJointAddHingeTorque(joint.hinge, joint.applied - joint.damping * rate);
    }
  }

  // The joint's motor as a velocity row of softness `cfm` and target `vel`, its torque within
  // +-fmax.
  static void set_motor(Joint& joint, double cfm, double vel, double fmax) {
    dJointSetHingeParam(joint.hinge, dParamCFM, cfm);
    dJointSetHingeParam(joint.hinge, dParamVel, vel);
    dJointSetHingeParam(joint.hinge, dParamFMax, fmax);
  }

  gaitlab::BodyState body_state() const {
    gaitlab::BodyState s;
    const Matrix3d r = rotation_of(body_);
    const Vector3d com = to_eigen(dBodyGetPosition(body_));
    s.orientation = Quaterniond(r);
    s.position = com - r * robot_->body().inertial.com;
    s.angular_velocity = to_eigen(dBodyGetAngularVel(body_));
    s.linear_velocity =
        to_eigen(dBodyGetLinearVel(body_)) + s.angular_velocity.cross(s.position - com);
    return s;
  }

  // Into `qd` (sized once): no allocation per step.
  void joint_rates(Eigen::VectorXd& qd) const {
    qd.resize(static_cast<Eigen::Index>(joints_.size()));
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      qd[static_cast<Eigen::Index>(j)] = dJointGetHingeAngleRate(joints_[j].hinge);
    }
  }

  // parameters
  double timestep_;
  bool quickstep_;
  int iterations_;
  double erp_, cfm_, contact_erp_, contact_cfm_;
  bool pyramid_;
  int max_contacts_;
  gaitlab::Params params_;  // servo_kp, servo_kd
  bool trimesh_;
  // world
  const gaitlab::RobotModel* robot_ = nullptr;
  const gaitlab::Heightfield* terrain_ = nullptr;
  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dHeightfieldDataID heightfield_data_ = nullptr;
  dTriMeshDataID trimesh_data_ = nullptr;
  std::vector<double> vertices_;
  std::vector<dTriIndex> triangles_;
  std::vector<double> heights_;
  dBodyID body_ = nullptr;
  Matrix3d body_rotation0_ = Matrix3d::Identity();
  std::vector<Joint> joints_;
  std::vector<dBodyID> foot_bodies_;   // each leg's last link
  std::vector<double> foot_friction_;  // each foot's factor on the terrain's friction
  std::vector<dJointFeedback> contact_feedback_;
  std::vector<Contact> contacts_info_;
  std::size_t contact_count_ = 0;
  std::vector<gaitlab::FootContact> feet_;
  gaitlab::JointCommand command_;
  double time_ = 0;
  gaitlab::FiniteDifferences differences_;
  Eigen::VectorXd rates_;                      // the joint rates after the last step
  std::vector<gaitlab::FootContactSum> sums_;  // per foot, reused every step
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::kTimestepParam,
    gaitlab::choice_param(
        "solver", "step", "step|quickstep",
        "dWorldStep (exact LCP, accurate contact forces) or dWorldQuickStep (iterative, faster)"),
    gaitlab::integer_param("quickstep_iterations", "50", 1, 10000, "iterations of dWorldQuickStep"),
    gaitlab::real_param("erp", "0.2", 0.0, 1.0, "", "joint error reduction per step"),
    gaitlab::real_param("cfm", "1e-9", 0.0, 1.0, "", "joint constraint force mixing (softness)"),
    gaitlab::real_param("contact_erp", "0.2", 0.0, 1.0, "", "contact error reduction per step"),
    gaitlab::real_param("contact_cfm", "1e-6", 0.0, 1.0, "",
                        "contact softness (constraint force mixing)"),
    gaitlab::choice_param(
        "friction_model", "pyramid", "pyramid|box",
        "pyramid: Coulomb, limit mu * normal force per direction (dContactApprox1); "
        "box: a fixed limit mu in newtons"),
    gaitlab::integer_param("max_contacts", "4", 1, 64, "contact points per geom pair"),
    gaitlab::kServoKpParam,
    gaitlab::kServoKdParam,
    gaitlab::choice_param(
        "terrain_geom", "trimesh", "trimesh|heightfield",
        "the terrain as a triangle mesh of the grid (default), or as dGeomHeightfield, "
        "whose sphere collider was seen to miss contacts at cell edges "
        "(a foot sank 11 mm in the conformance suite's drop test)"),
    gaitlab::kServoModeParam,
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Physics, OdeBackend, "physics.ode", "1.0.0",
               "ODE 0.16 (double): floating base, hinge legs, heightfield contact", kParams)
