// physics.mujoco: the robot as a MuJoCo 2.2.2 model (Debian's libmujoco).
//
// The model is the MJCF of gaitlab/export/mjcf_export.hpp (the one `gaitlab robot export
// --format mjcf` writes), compiled from memory through MuJoCo's virtual file system: the
// body on a free joint, hinges whose angles are gaitlab's q, the terrain as an hfield.
// Actuation as in physics.ode and physics.bullet: the commanded torque, or the position
// servo's PD at the physics rate (commanded_torque), within the actuator's peak torque and
// speed (speed_limited_torque), applied as a generalised force on the hinge. Where the servo
// is solved with the step (`servo`, derived gains by default), its kd is added to the joint's
// damping and kp e + kd v_t is applied; saturated, the bound plus kd v, so that the damping
// acts on the step's change of rate alone. The joints' viscous damping is MuJoCo's own
// (implicit). The sensed joint torque is that actuator torque plus the joint-limit
// constraint's force about the axis. Contact
// forces come from mj_contactForce in each contact's frame, summed per foot.
//
// MuJoCo resets the simulation silently when it meets a bad number (its warnings
// mjWARN_BADQPOS, BADQVEL, BADQACC); the backend reads the warning counters after every
// step and ends the run with the warning named instead.
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gaitlab/export/mjcf_export.hpp"
#include "gaitlab/plugin/backend_support.hpp"
#include "gaitlab/plugin/export.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

Vector3d eig(const mjtNum* v) {
  return {v[0], v[1], v[2]};
}

// MuJoCo's default handlers write MUJOCO_LOG.TXT into the working directory and, for an
// error, exit the process. Warnings are read from mjData's counters instead; an error (only
// MuJoCo's own stack running out, which the model's sizes prevent) becomes an exception.
void ignore_warning(const char*) {}
void throw_error(const char* message) {
  throw std::runtime_error(std::string("MuJoCo error: ") + message);
}
void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = &ignore_warning;
    mju_user_error = &throw_error;
  });
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// A virtual file system, on the heap (~2 MB of fixed arrays) and emptied on every exit.
struct VirtualFiles {
  VirtualFiles() { mj_defaultVFS(vfs.get()); }
  ~VirtualFiles() { mj_deleteVFS(vfs.get()); }
  VirtualFiles(const VirtualFiles&) = delete;
  VirtualFiles& operator=(const VirtualFiles&) = delete;
  void add(const std::string& name, const char* data, std::size_t size) {
    if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(size)) != 0) {
      throw std::runtime_error("physics.mujoco: could not add " + name + " to the virtual files");
    }
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name.c_str())], data, size);
  }
  std::unique_ptr<mjVFS> vfs = std::make_unique<mjVFS>();
};

// The model compiled from the generator's files.
mjModel* compile(const gaitlab::MjcfModel& files) {
  VirtualFiles vfs;
  vfs.add("robot.xml", files.xml.data(), files.xml.size());
  vfs.add(files.hfield_file, files.hfield_bytes.data(), files.hfield_bytes.size());
  char error[1024] = "";
  mjModel* model = mj_loadXML("robot.xml", vfs.vfs.get(), error, sizeof error);
  if (model == nullptr) {
    throw std::invalid_argument(std::string("physics.mujoco: MuJoCo refused the robot's model: ") +
                                error + " (`gaitlab robot export ROBOT --format mjcf` writes it)");
  }
  return model;
}

class MujocoBackend : public gaitlab::PhysicsBackend {
 public:
  explicit MujocoBackend(const gaitlab::Params& p)
      : options_(gaitlab::mjcf_options(p)), params_(p) {}

  static constexpr std::uint32_t kCapabilities =
      gaitlab::kCapHeightfield | gaitlab::kCapTorqueMode | gaitlab::kCapPositionServo |
      gaitlab::kCapContactForceSplit | gaitlab::kCapJointTorqueSensing | gaitlab::kCapFixedBase |
      gaitlab::kCapFrictionBound | gaitlab::kCapSpeedLimit;
  double timestep() const override { return options_.timestep; }

  void build(const gaitlab::RobotModel& robot, const gaitlab::Heightfield& terrain,
             const gaitlab::WorldSetup& setup) override {
    if (model_) throw std::logic_error("physics.mujoco: build() called twice");
    install_handlers();
    robot_ = &robot;
    fixed_base_ = setup.fixed_base;
    fixed_body_ = setup.initial_body;
    const Eigen::VectorXd q0 =
        setup.initial_q.size() == static_cast<Eigen::Index>(robot.joint_count())
            ? setup.initial_q
            : robot.standing_q();
    gaitlab::MjcfStart start;
    start.gravity = setup.gravity;
    start.body_position = setup.initial_body.position;
    start.body_orientation = setup.initial_body.orientation;
    start.fixed_base = setup.fixed_base;
    start.q = q0;
    gaitlab::MjcfModel files;
    try {
      files = gaitlab::robot_mjcf(robot, terrain, options_, start, "robot");
    } catch (const std::invalid_argument& e) {  // what MJCF cannot hold, named by the generator
      throw std::invalid_argument(std::string("physics.mujoco: ") + e.what());
    }
    model_.reset(compile(files));
    data_.reset(mj_makeData(model_.get()));
    if (!data_) throw std::runtime_error("physics.mujoco: MuJoCo could not allocate its data");
    find_parts(robot);
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      data_->qpos[joints_[j].qpos] = q0[static_cast<Eigen::Index>(j)];
    }
    if (!fixed_base_) {
      // The free joint's linear velocity is the body frame's, in the world; its angular
      // velocity is in the body's own frame.
      const Vector3d v = setup.initial_body.linear_velocity;
      const Vector3d w =
          setup.initial_body.orientation.conjugate() * setup.initial_body.angular_velocity;
      for (int i = 0; i < 3; ++i) {
        data_->qvel[i] = v[i];
        data_->qvel[3 + i] = w[i];
      }
    }
    mj_forward(model_.get(), data_.get());
    feet_.assign(robot.leg_count(), gaitlab::FootContact{});
    sums_.resize(robot.leg_count());
    joint_rates(rates_);
    differences_.start(body_state(), rates_);
    for (int w = 0; w < mjNWARNING; ++w) warnings_seen_[w] = data_->warning[w].number;
  }

  void apply(const gaitlab::JointCommand& command) override { command_ = command; }

  void step() override {
    mjData* d = data_.get();
    mju_zero(d->qfrc_applied, model_->nv);
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      Joint& joint = joints_[j];
      const auto i = static_cast<Eigen::Index>(j);
      const double q = d->qpos[joint.qpos], rate = d->qvel[joint.dof];
      // The speed limit (physics_backend.hpp) reads the last step: the joint's acceleration
      // over it and the actuator's torque in it.
      const double h = options_.timestep;
      const double accel = differences_.joint_accelerations()[i];
      const double last_torque = joint.applied - joint.actuator_damping * rate;
      if (joint.implicit && command_.mode == gaitlab::JointCommand::Mode::PositionServo &&
          command_.target_position.size() > i) {
        // The PD kp (q_t - q) + kd (v_t - v') + feed-forward, its -kd v' the joint's damping at the
        // end of the step and the rest applied. Where it asks for more than the effort, or the
        // speed limit allows, at the rate the step starts from, the force applied is that bound
        // plus kd v: the damping then acts on the step's change of rate alone, so the servo's
        // torque is continuous where it saturates, and the bound's.
        const double pd =
            gaitlab::commanded_torque(command_, i, q, rate, joint.servo.kp, joint.servo.kd);
        const double bounded =
            gaitlab::speed_limited_torque(pd, rate, accel, last_torque, joint.max_torque,
                                          joint.max_speed, h, joint.least_inertia);
        joint.actuator_damping = joint.servo.kd;
        joint.applied = bounded == pd ? joint.servo.kp * (command_.target_position[i] - q) +
                                            joint.servo.kd * target_rate(i) +
                                            gaitlab::feed_forward(command_, i)
                                      : bounded + joint.servo.kd * rate;
      } else {
        joint.actuator_damping = 0;
        joint.applied = gaitlab::speed_limited_torque(
            gaitlab::commanded_torque(command_, i, q, rate, joint.servo.kp, joint.servo.kd), rate,
            accel, last_torque, joint.max_torque, joint.max_speed, h, joint.least_inertia);
      }
      model_->dof_damping[joint.dof] = joint.damping + joint.actuator_damping;
      d->qfrc_applied[joint.dof] = joint.applied;
    }
    // The state the step starts from, kept to name a bad number should MuJoCo find one.
    const int nq = model_->nq, nv = model_->nv;
    before_.resize(static_cast<std::size_t>(nq + 2 * nv));
    std::copy(d->qpos, d->qpos + nq, before_.begin());
    std::copy(d->qvel, d->qvel + nv, before_.begin() + nq);
    std::copy(d->qfrc_applied, d->qfrc_applied + nv, before_.begin() + nq + nv);
    mj_step(model_.get(), d);
    check_warnings();
    // mj_step leaves positions and velocities one step ahead of the kinematics it computed
    // them from: bring the frames and body velocities up to the new state, so the body pose,
    // the feet and their slip velocities read below describe one moment.
    mj_kinematics(model_.get(), d);
    mj_comPos(model_.get(), d);
    mj_comVel(model_.get(), d);
    collect_limit_torques();
    collect_contacts();
    joint_rates(rates_);
    differences_.update(body_state(), rates_, options_.timestep);
  }

  void read(gaitlab::RobotState& state) const override {
    joint_rates(state.qd);
    gaitlab::fill_sensed_state(
        state, data_->time, body_state(), differences_, feet_, [this](std::size_t j) {
          const Joint& joint = joints_[j];
          // An implicit servo's damping torque is the actuator's too.
          const double damping = joint.actuator_damping * data_->qvel[joint.dof];
          return gaitlab::JointReading{data_->qpos[joint.qpos],
                                       joint.applied - damping + joint.limit_torque};
        });
  }

 private:
  struct Joint {
    int id = 0, qpos = 0, dof = 0;  // MuJoCo's joint id and addresses
    double max_torque = 0, max_speed = 0;
    double least_inertia = 0;  // kg m^2, the least the joint moves, as simulated
    double damping = 0;        // N m s/rad, the joint's own viscous damping
    gaitlab::ServoGains servo;
    bool implicit = false;        // kd as MuJoCo's (implicit) joint damping
    double applied = 0;           // N m, actuator torque of the last step
    double actuator_damping = 0;  // N m s/rad, the servo's in the last step's joint damping
    double limit_torque = 0;      // N m, the limit constraint's torque in the last step
  };
  double target_rate(Eigen::Index i) const {
    return command_.target_velocity.size() > i ? command_.target_velocity[i] : 0.0;
  }

  int id_of(mjtObj type, const std::string& name) const {
    const int id = mj_name2id(model_.get(), type, name.c_str());
    if (id < 0) throw std::logic_error("physics.mujoco: the model has no '" + name + "'");
    return id;
  }

  void find_parts(const gaitlab::RobotModel& robot) {
    joints_.clear();
    dof_joint_.assign(static_cast<std::size_t>(model_->nv), -1);
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
      const gaitlab::JointModel& jm = robot.joint(j);
      Joint joint;
      joint.id = id_of(mjOBJ_JOINT, jm.name);
      joint.qpos = model_->jnt_qposadr[joint.id];
      joint.dof = model_->jnt_dofadr[joint.id];
      joint.max_torque = jm.max_torque;
      joint.max_speed = jm.max_speed;
      joint.least_inertia = gaitlab::simulated_least_inertia(jm);
      joint.damping = model_->dof_damping[joint.dof];
      // Solved with the step: kd as MuJoCo's joint damping, which its Euler and implicit
      // integrators integrate implicitly (RK4 does not: there the servo stays explicit).
      joint.implicit = options_.integrator != "RK4" && gaitlab::servo_solved_with_step(jm, params_);
      joint.servo = joint.implicit ? gaitlab::implicit_servo_gains(jm, params_, options_.timestep)
                                   : gaitlab::servo_gains(jm, params_, options_.timestep);
      joints_.push_back(joint);
      dof_joint_[static_cast<std::size_t>(joint.dof)] = static_cast<int>(j);
    }
    foot_of_geom_.assign(static_cast<std::size_t>(model_->ngeom), -1);
    for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
      foot_geoms_.push_back(id_of(mjOBJ_GEOM, gaitlab::mjcf_foot_geom(robot.leg(leg))));
      foot_of_geom_[static_cast<std::size_t>(foot_geoms_.back())] = static_cast<int>(leg);
    }
  }

  // A bad number makes MuJoCo restart the simulation from its initial state; a full contact
  // or constraint buffer drops contacts: either way the run cannot go on.
  void check_warnings() {
    const mjData* d = data_.get();
    for (const int bad : {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC}) {
      if (d->warning[bad].number != warnings_seen_[bad]) {
        throw gaitlab::DivergenceError(bad_number(bad, d->warning[bad].lastinfo));
      }
    }
    static constexpr std::pair<int, const char*> kFatal[] = {
        {mjWARN_INERTIA, "a (nearly) singular inertia matrix"},
        {mjWARN_CONTACTFULL, "more contacts than the model has room for"},
        {mjWARN_CNSTRFULL, "more constraints than the model has room for"},
    };
    for (const auto& [warning, what] : kFatal) {
      if (d->warning[warning].number != warnings_seen_[warning]) {
        throw std::runtime_error("MuJoCo found " + std::string(what) +
                                 " at t = " + std::to_string(d->time) + " s");
      }
    }
  }

  // "QUANTITY = VALUE" for MuJoCo's bad number at `index` (a qpos, qvel or qacc address).
  // MuJoCo has already reset the world: the step is taken again from its saved start to
  // find the value (a failure path, so its cost does not matter).
  std::string bad_number(int warning, int index) {
    mjData* d = data_.get();
    const int nq = model_->nq, nv = model_->nv;
    std::copy(before_.begin(), before_.begin() + nq, d->qpos);
    std::copy(before_.begin() + nq, before_.begin() + nq + nv, d->qvel);
    std::copy(before_.begin() + nq + nv, before_.end(), d->qfrc_applied);
    double value = 0;
    std::string what;
    if (warning == mjWARN_BADQPOS) {
      value = d->qpos[index];
      what = "angle";
    } else if (warning == mjWARN_BADQVEL) {
      value = d->qvel[index];
      what = "rate";
    } else {
      mj_forward(model_.get(), d);
      value = d->qacc[index];
      what = "acceleration";
    }
    // The free joint's coordinates come first: qpos 7 (position, quaternion), qvel 6.
    const int free = fixed_base_ ? 0 : (warning == mjWARN_BADQPOS ? 7 : 6);
    std::string name;
    if (index < free) {
      static constexpr const char* kAxes[] = {".x", ".y", ".z"};
      if (warning == mjWARN_BADQPOS) {
        name = index < 3 ? std::string("body position") + kAxes[index]
                         : "body orientation quaternion[" + std::to_string(index - 3) + "]";
      } else {
        const char* kind = warning == mjWARN_BADQVEL ? "velocity" : "acceleration";
        name = std::string(index < 3 ? "body " : "body angular ") + kind + kAxes[index % 3];
      }
    } else {
      // Past the free joint a hinge has one qpos and one qvel: qpos leads by one.
      const int dof = warning == mjWARN_BADQPOS && !fixed_base_ ? index - 1 : index;
      const int j = dof >= 0 && dof < nv ? dof_joint_[static_cast<std::size_t>(dof)] : -1;
      name =
          "joint " +
          (j >= 0 ? robot_->joint(static_cast<std::size_t>(j)).name : "#" + std::to_string(index)) +
          " " + what;
    }
    std::ostringstream text;
    text << name << " = " << value << " (MuJoCo's bound is 1e10)";
    return text.str();
  }

  // Each joint-limit row's force about its hinge: J (+1 at the lower limit, -1 at the upper)
  // times the row's force.
  void collect_limit_torques() {
    for (Joint& joint : joints_) joint.limit_torque = 0;
    const mjModel* m = model_.get();
    const mjData* d = data_.get();
    const bool sparse = mj_isSparse(m) != 0;
    for (int row = 0; row < d->nefc; ++row) {
      if (d->efc_type[row] != mjCNSTR_LIMIT_JOINT) continue;
      const int dof = m->jnt_dofadr[d->efc_id[row]];
      const int j = dof_joint_[static_cast<std::size_t>(dof)];
      if (j < 0) continue;
      double jacobian = 0;
      if (sparse) {
        for (int k = 0; k < d->efc_J_rownnz[row]; ++k) {
          const int at = d->efc_J_rowadr[row] + k;
          if (d->efc_J_colind[at] == dof) jacobian = d->efc_J[at];
        }
      } else {
        jacobian = d->efc_J[row * m->nv + dof];
      }
      joints_[static_cast<std::size_t>(j)].limit_torque += jacobian * d->efc_force[row];
    }
  }

  void collect_contacts() {
    const mjModel* m = model_.get();
    const mjData* d = data_.get();
    for (gaitlab::FootContactSum& s : sums_) s.clear();
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& contact = d->contact[c];
      if (contact.efc_address < 0) continue;  // excluded from the solve
      // The force is geom1's on geom2, along the frame's normal from geom1 to geom2.
      int leg = foot_of_geom_[static_cast<std::size_t>(contact.geom2)];
      double sign = 1;
      if (leg < 0) {
        leg = foot_of_geom_[static_cast<std::size_t>(contact.geom1)];
        sign = -1;
      }
      if (leg < 0) continue;  // the body touching the ground: no foot
      mjtNum f[6];
      mj_contactForce(m, d, c, f);
      if (f[0] <= 0) continue;  // touching, carrying nothing
      const Vector3d normal = eig(contact.frame), t1 = eig(contact.frame + 3),
                     t2 = eig(contact.frame + 6);
      sums_[static_cast<std::size_t>(leg)].add(eig(contact.pos), sign * normal,
                                               sign * (f[0] * normal + f[1] * t1 + f[2] * t2));
    }
    for (std::size_t leg = 0; leg < feet_.size(); ++leg) {
      Vector3d v(0, 0, 0);
      if (!sums_[leg].empty()) {
        mjtNum velocity[6];  // angular, linear; at the geom's centre, world axes
        mj_objectVelocity(m, d, mjOBJ_GEOM, foot_geoms_[leg], velocity, 0);
        const Vector3d centre = eig(d->geom_xpos + 3 * foot_geoms_[leg]);
        v = eig(velocity + 3) + eig(velocity).cross(sums_[leg].point() - centre);
      }
      feet_[leg] = sums_[leg].finish(v);
    }
  }

  gaitlab::BodyState body_state() const {
    if (fixed_base_) {
      gaitlab::BodyState s;
      s.position = fixed_body_.position;
      s.orientation = fixed_body_.orientation;
      return s;
    }
    const mjtNum* q = data_->qpos;
    gaitlab::BodyState s;
    s.position = eig(q);
    s.orientation = Quaterniond(q[3], q[4], q[5], q[6]).normalized();
    s.linear_velocity = eig(data_->qvel);
    s.angular_velocity = s.orientation * eig(data_->qvel + 3);
    return s;
  }

  // Into `qd` (sized once): no allocation per step.
  void joint_rates(Eigen::VectorXd& qd) const {
    qd.resize(static_cast<Eigen::Index>(joints_.size()));
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      qd[static_cast<Eigen::Index>(j)] = data_->qvel[joints_[j].dof];
    }
  }

  gaitlab::MjcfOptions options_;
  gaitlab::Params params_;                      // servo_kp, servo_kd
  const gaitlab::RobotModel* robot_ = nullptr;  // outlives the backend (plugin/export.hpp)
  bool fixed_base_ = false;
  gaitlab::BodyState fixed_body_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  std::vector<Joint> joints_;
  std::vector<int> dof_joint_;     // per MuJoCo dof: the gaitlab joint, or -1
  std::vector<int> foot_geoms_;    // per leg: its foot sphere's geom id
  std::vector<int> foot_of_geom_;  // per geom: the leg whose foot it is, or -1
  int warnings_seen_[mjNWARNING] = {};
  std::vector<double> before_;  // qpos, qvel, qfrc_applied at the start of the last step
  std::vector<gaitlab::FootContact> feet_;
  gaitlab::JointCommand command_;
  gaitlab::FiniteDifferences differences_;
  Eigen::VectorXd rates_;                      // the joint rates after the last step
  std::vector<gaitlab::FootContactSum> sums_;  // per foot, reused every step
};

// The backend's parameters (`robot export --format mjcf` reads their defaults from this
// schema, so the exported model and a run on the defaults agree). docs/physics.md says why
// each default is what it is.
constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::kTimestepParam,
    gaitlab::choice_param(
        "integrator", "euler", "euler|implicit|rk4",
        "euler: semi-implicit, damping implicit (as ODE and Bullet step); implicit: "
        "also the velocity-dependent forces; rk4: fourth order"),
    gaitlab::choice_param(
        "cone", "elliptic", "elliptic|pyramidal",
        "friction cone: elliptic is Coulomb's |f_t| <= mu f_n; pyramidal bounds each "
        "tangent direction"),
    gaitlab::choice_param("solver", "newton", "newton|cg|pgs", "constraint solver"),
    gaitlab::integer_param("iterations", "100", 1, 10000, "solver iterations per step"),
    gaitlab::real_param("tolerance", "1e-10", 0.0, 1.0, "",
                        "solver tolerance (0: run every iteration)"),
    gaitlab::real_param("impratio", "2", 1e-3, 1e3, "",
                        "friction-to-normal impedance ratio (elliptic cone): above 1 friction is "
                        "stiffer than the normal, so feet creep less under a sideways load"),
    gaitlab::integer_param("noslip_iterations", "0", 0, 1000,
                           "iterations of the no-slip post-solver (0: off)"),
    gaitlab::real_param("contact_timeconst", "0", 0.0, 1.0, "s",
                        "solref time constant of contacts and joint limits (0: two timesteps, "
                        "the stiffest MuJoCo integrates; it raises a shorter one to that)"),
    gaitlab::real_param(
        "contact_dampratio", "5", 0.0, 100.0, "",
        "solref damping ratio (above 1: overdamped, no stick-slip chatter of the feet)"),
    // solimp, as three so that each is checked where the config gives it.
    gaitlab::real_param("contact_dmin", "0.95", 1e-4, 0.9999, "",
                        "solimp dmin: impedance of contacts and limits at zero penetration"),
    gaitlab::real_param("contact_dmax", "0.99", 1e-4, 0.9999, "",
                        "solimp dmax: impedance at contact_width of penetration and beyond"),
    gaitlab::real_param("contact_width", "0.001", 0.0, 1.0, "m", "solimp width"),
    gaitlab::kServoKpParam, gaitlab::kServoKdParam,
    gaitlab::kServoModeParam,  // implicit: kd as MuJoCo's joint damping (implicit under euler or
                               // implicit)
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Physics, MujocoBackend, "physics.mujoco", "1.0.0",
               "MuJoCo 2.2.2: soft contacts solved as a convex problem, hfield terrain", kParams)
