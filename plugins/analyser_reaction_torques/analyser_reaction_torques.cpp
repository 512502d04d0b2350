// analyser.reaction_torques: the torque at every joint from the sensed foot forces and the
// link weights (the chapter's eq. 52-60; J^T F on any chain's Jacobian), compared with the torque
// the joint's sensor reads and with the dynamic model's inverse-dynamics torque (the chapter's Fig.
// 8D, 12A, 16A):
//
//   tau_j = -n_j . [ (p_foot - p_j) x (F_N + F_R) + sum_{links i distal to j} (c_i - p_j) x W_i ]
//
// the torque the actuator must supply to hold the leg against them (static balance; the
// sign of the sensors' torque). `form: chapter` keeps only the joint's own link weight, as
// the chapter's equations do. The model torque is M(q) q̈ + H(q, q̇) + G(q) - Jᵀ F with the
// sensed motion and force, the force's moment taken about the contact point. Per joint the RMS and
// peak of (reaction - sensed) and (model - sensed), apart in stance and in swing.
#include <array>
#include <cmath>
#include <vector>

#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"

namespace {

// The four comparisons of the summary, in the order of Stats' members.
constexpr const char* kComparisons[4] = {"reaction_vs_sensed.stance", "reaction_vs_sensed.swing",
                                         "model_vs_sensed.stance", "model_vs_sensed.swing"};

struct ErrorStats {
  double sum2 = 0, peak = 0;
  std::size_t n = 0;
  void add(double e) {
    sum2 += e * e;
    peak = std::max(peak, std::abs(e));
    ++n;
  }
  double rms() const { return n ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0; }
  void merge(const ErrorStats& other) {
    sum2 += other.sum2;
    n += other.n;
    peak = std::max(peak, other.peak);
  }
};

class ReactionTorques : public gaitlab::Analyser {
 public:
  explicit ReactionTorques(const gaitlab::Params& p)
      : chapter_form_(p.text("form") == "chapter"), skip_(p.real("skip")) {}

  void prepare(const gaitlab::AnalysisContext& context, gaitlab::AnalysisSink& sink) override {
    robot_ = &context.robot;
    const std::size_t n = robot_->joint_count();
    stats_.assign(n, {});
    leg_of_.clear();
    for (std::size_t leg = 0; leg < robot_->leg_count(); ++leg) {
      leg_of_.insert(leg_of_.end(), static_cast<std::size_t>(robot_->leg(leg).joint_count()), leg);
    }
    const std::vector<int> ids =
        gaitlab::declare_channels(sink, channel_list(chapter_form_, *robot_));
    for (std::size_t j = 0; j < n; ++j) {
      reaction_channels_.push_back(ids[chapter_form_ ? j : 2 * j]);
      if (!chapter_form_) model_channels_.push_back(ids[2 * j + 1]);
    }
  }

  static std::vector<gaitlab::ChannelSpec> channels(const gaitlab::Params& p,
                                                    const gaitlab::RobotModel& robot) {
    return channel_list(p.text("form") == "chapter", robot);
  }

  void observe(const gaitlab::StepView& step, gaitlab::AnalysisSink& sink) override {
    const gaitlab::RobotState& s = step.state;
    const Eigen::Matrix3d R = s.body.orientation.toRotationMatrix();
    const Eigen::Vector3d gravity(0, 0, -gaitlab::kStandardGravity);
    for (std::size_t leg = 0; leg < robot_->leg_count(); ++leg) {
      const gaitlab::LegModel& model = robot_->leg(leg);
      const Eigen::Index first = model.first_joint;
      const int n = model.joint_count();
      const gaitlab::LegFrames& frames = step.frames[leg];
      // The moments in the leg frame, where the shared frames are: the force, the contact
      // point and gravity brought there once (a moment's component along an axis is the
      // same in any frame).
      const Eigen::Matrix3d world_to_leg = (R * gaitlab::leg_rotation(model)).transpose();
      const Eigen::Vector3d g = gaitlab::gravity_in_leg_frame(model, R, gravity);
      const gaitlab::FootContact& foot = s.feet[leg];
      const Eigen::Vector3d force =
          foot.in_contact
              ? Eigen::Vector3d(world_to_leg * (foot.normal_force + foot.friction_force))
              : Eigen::Vector3d::Zero();
      const Eigen::Vector3d foot_point =
          foot.in_contact
              ? Eigen::Vector3d(world_to_leg * (foot.point - s.body.position - R * model.mount))
              : frames.foot;
      gaitlab::LegVector reaction(n), contact_term(n);
      for (int j = 0; j < n; ++j) {
        const Eigen::Vector3d& p_j = frames.joint_position[j];
        const Eigen::Vector3d contact_moment = (foot_point - p_j).cross(force);
        Eigen::Vector3d moment = contact_moment;
        for (int i = j; i < (chapter_form_ ? j + 1 : n); ++i) {
          const double mass = model.joints[static_cast<std::size_t>(i)].link.mass;
          moment += (frames.link_com[i] - p_j).cross(mass * g);
        }
        reaction[j] = -frames.joint_axis[j].dot(moment);
        contact_term[j] = -frames.joint_axis[j].dot(contact_moment);
      }
      // M q̈ + H + G, and the contact force's moment taken at the contact point, where the
      // engine applies it: J at the foot centre misses r x F_R, 0.02 N m per joint in a
      // plain static stance (the feet push outward against friction).
      const gaitlab::LegVector model_torque =
          gaitlab::inverse_dynamics(model, frames, s.leg_qd(leg), s.leg_qdd(leg), g,
                                    Eigen::Vector3d::Zero()) +
          contact_term;
      const bool stance = foot.in_contact;
      for (int j = 0; j < n; ++j) {
        const auto k = static_cast<std::size_t>(first + j);
        sink.set(reaction_channels_[k], reaction[j]);
        if (!chapter_form_) sink.set(model_channels_[k], model_torque[j]);
        if (s.time < skip_) continue;
        const double sensed = s.torque[first + j];
        Stats& st = stats_[k];
        (stance ? st.reaction_stance : st.reaction_swing).add(reaction[j] - sensed);
        (stance ? st.model_stance : st.model_swing).add(model_torque[j] - sensed);
      }
    }
  }

  gaitlab::SummarySection finish(gaitlab::AnalysisSink& /*sink*/) override {
    gaitlab::SummarySection out;
    out["form"] = std::string(chapter_form_ ? "chapter" : "full");
    // Per joint, per leg (its joints together) and over all joints.
    ErrorStats all[4];
    std::vector<std::array<ErrorStats, 4>> legs(robot_->leg_count());
    for (std::size_t k = 0; k < stats_.size(); ++k) {
      const Stats& st = stats_[k];
      const ErrorStats* each[4] = {&st.reaction_stance, &st.reaction_swing, &st.model_stance,
                                   &st.model_swing};

      for (int m = 0; m < 4; ++m) {
        out[std::string(kComparisons[m]) + ".rms." + name(k)] = each[m]->rms();
        out[std::string(kComparisons[m]) + ".peak." + name(k)] = each[m]->peak;
        all[m].merge(*each[m]);
        legs[leg_of_[k]][static_cast<std::size_t>(m)].merge(*each[m]);
      }
    }

    for (int m = 0; m < 4; ++m) {
      out[std::string(kComparisons[m]) + ".rms_all"] = all[m].rms();
      out[std::string(kComparisons[m]) + ".peak_all"] = all[m].peak;
      for (std::size_t leg = 0; leg < legs.size(); ++leg) {
        const ErrorStats& e = legs[leg][static_cast<std::size_t>(m)];
        out[std::string(kComparisons[m]) + ".rms_leg." + robot_->leg(leg).name] = e.rms();
        out[std::string(kComparisons[m]) + ".peak_leg." + robot_->leg(leg).name] = e.peak;
      }
    }
    return out;
  }

 private:
  struct Stats {
    ErrorStats reaction_stance, reaction_swing, model_stance, model_swing;
  };
  // The chapter's form gets its own channel names, so both can be recorded in one run.
  static std::vector<gaitlab::ChannelSpec> channel_list(bool chapter_form,
                                                        const gaitlab::RobotModel& robot) {
    std::vector<gaitlab::ChannelSpec> out;
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
      const std::string& name = robot.joint(j).name;
      out.push_back(
          {name + (chapter_form ? "_reaction_torque_chapter" : "_reaction_torque"), "N m"});
      if (!chapter_form) out.push_back({name + "_model_torque", "N m"});
    }
    return out;
  }
  const std::string& name(std::size_t j) const { return robot_->joint(j).name; }

  bool chapter_form_;
  double skip_;
  const gaitlab::RobotModel* robot_ = nullptr;
  std::vector<int> reaction_channels_, model_channels_;
  std::vector<Stats> stats_;
  std::vector<std::size_t> leg_of_;  // per joint, its leg
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::choice_param("form", "full", "full|chapter",
                          "full: every distal link's weight; chapter: the joint's own link only"),
    gaitlab::real_param("skip", "0.5", 0.0, 1e6, "s",
                        "the statistics leave out this first settling time"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Analyser, ReactionTorques, "analyser.reaction_torques", "1.1.0",
               "joint torques from sensed foot forces and link weights vs sensed and model",
               kParams)
