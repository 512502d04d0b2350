// analyser.slip: per foot the friction ratio |F_R| / (mu |F_N|) (1 is the edge of the
// Coulomb cone, as the chapter reads slip; sqrt(2) the corner of a friction pyramid), summed
// point by point over the foot's contact points (FootContact's loads) and the tangential slip speed
// while in contact. A slip event runs while a loaded foot's ratio is at least `ratio_threshold` or
// it creeps faster than `speed_threshold` (engines let feet creep inside the cone, so force alone
// is not enough); slips less than `merge_gap` apart are one event (a creeping foot grips and lets
// go from one physics step to the next: without this a 2 m walk counts a thousand "slips").
// An event is raised when it ends, with its duration, peak ratio and distance slipped.
// Summarises count, slip time, distance and the share of loaded time slipping, per leg and
// in all (the chapter's Fig. 12B, 16B). With the plan's leg phases it tells the two kinds of
// slip apart: a foot creeping in its planned stance, and a foot still loaded while its plan
// has it in swing, dragged at lift-off or touchdown (`drag_time`; `stance_slip_share` is the
// share of the planned stance's loaded time slipping). `cone_edge_time` is the time by force
// alone (the ratio at its threshold), the way the chapter reads slip off its plots.
#include <cmath>
#include <cstdio>

#include "gaitlab/plugin/export.hpp"

namespace {

class SlipAnalyser : public gaitlab::Analyser {
 public:
  explicit SlipAnalyser(const gaitlab::Params& p)
      : ratio_threshold_(p.real("ratio_threshold")),
        speed_threshold_(p.real("speed_threshold")),
        min_force_(p.real("min_normal_force")),
        friction_(p.real("friction")),
        merge_gap_(p.real("merge_gap")) {}

  static std::vector<gaitlab::ChannelSpec> channels(const gaitlab::Params&,
                                                    const gaitlab::RobotModel& robot) {
    std::vector<gaitlab::ChannelSpec> out;
    for (const gaitlab::LegModel& leg : robot.legs()) {
      out.push_back({leg.name + "_friction_ratio", ""});
      out.push_back({leg.name + "_slipping", "bool"});
    }
    return out;
  }

  void prepare(const gaitlab::AnalysisContext& context, gaitlab::AnalysisSink& sink) override {
    robot_ = &context.robot;
    terrain_ = &context.terrain;
    legs_.assign(robot_->leg_count(), Leg{});
    const std::vector<int> ids =
        gaitlab::declare_channels(sink, channels(gaitlab::Params{}, *robot_));
    for (std::size_t i = 0; i < legs_.size(); ++i) {
      legs_[i].ratio_channel = ids[2 * i];
      legs_[i].slipping_channel = ids[2 * i + 1];
    }
  }

  void observe(const gaitlab::StepView& step, gaitlab::AnalysisSink& sink) override {
    const gaitlab::RobotState& s = step.state;
    const double dt = started_ ? s.time - last_time_ : 0.0;
    started_ = true;
    last_time_ = s.time;
    for (std::size_t i = 0; i < legs_.size(); ++i) {
      Leg& leg = legs_[i];
      const gaitlab::FootContact& f = s.feet[i];
      // The Coulomb ratio point by point (FootContact's loads), not of the summed vectors.
      const double normal = f.normal_load;
      const bool loaded = f.in_contact && normal >= min_force_;
      // The pair's coefficient, as the backends take it: the terrain's times the foot's factor.
      const double terrain_mu = terrain_->friction(f.point.x(), f.point.y());
      const double mu = friction_ > 0 ? friction_ : terrain_mu * robot_->leg(i).foot_friction;
      const double ratio = loaded ? f.friction_load / (mu * normal) : 0.0;
      const double speed = loaded ? f.slip_velocity.norm() : 0.0;
      const bool slipping = loaded && (ratio >= ratio_threshold_ || speed > speed_threshold_);
      sink.set(leg.ratio_channel, ratio);
      sink.set(leg.slipping_channel, slipping ? 1.0 : 0.0);
      const bool planned_swing = i < step.phases.size() && step.phases[i].swing;
      if (loaded) leg.loaded_time += dt;
      if (loaded && !planned_swing) leg.stance_loaded_time += dt;
      if (slipping && planned_swing) leg.drag_time += dt;
      if (loaded && ratio >= ratio_threshold_) leg.cone_edge_time += dt;
      if (slipping) {
        if (!leg.open) {
          leg.open = true;
          leg.start = s.time;
          leg.peak = 0;
          leg.distance = 0;
        }
        leg.peak = std::max(leg.peak, ratio);
        leg.distance += speed * dt;
        leg.total_time += dt;
      } else if (leg.slipping) {
        leg.stopped = s.time;
      }
      if (leg.open && !slipping && s.time - leg.stopped >= merge_gap_) close(leg, i, sink);
      leg.slipping = slipping;
    }
  }

  gaitlab::SummarySection finish(gaitlab::AnalysisSink& sink) override {
    gaitlab::SummarySection out;
    std::int64_t count = 0;
    double time = 0, distance = 0, loaded = 0, drag = 0, stance_loaded = 0, cone_edge = 0;
    for (std::size_t i = 0; i < legs_.size(); ++i) {
      Leg& leg = legs_[i];
      const std::string& name = robot_->leg(i).name;
      // A slip still running at the end ends there.
      if (leg.open) {
        if (leg.slipping) leg.stopped = last_time_;
        close(leg, i, sink);
      }
      const std::int64_t n = leg.events;
      const double d = leg.total_distance;
      out["legs." + name + ".slips"] = n;
      out["legs." + name + ".slip_time"] = leg.total_time;
      out["legs." + name + ".slip_distance"] = d;
      out["legs." + name + ".slip_share"] =
          leg.loaded_time > 0 ? leg.total_time / leg.loaded_time : 0.0;
      out["legs." + name + ".drag_time"] = leg.drag_time;
      out["legs." + name + ".cone_edge_time"] = leg.cone_edge_time;
      cone_edge += leg.cone_edge_time;
      out["legs." + name + ".stance_slip_share"] =
          leg.stance_loaded_time > 0 ? (leg.total_time - leg.drag_time) / leg.stance_loaded_time
                                     : 0.0;
      drag += leg.drag_time;
      stance_loaded += leg.stance_loaded_time;
      count += n;
      time += leg.total_time;
      distance += d;
      loaded += leg.loaded_time;
    }
    out["slips"] = count;
    out["slip_time"] = time;
    out["slip_distance"] = distance;
    out["slip_share"] = loaded > 0 ? time / loaded : 0.0;
    out["drag_time"] = drag;
    out["cone_edge_time"] = cone_edge;
    out["stance_slip_share"] = stance_loaded > 0 ? (time - drag) / stance_loaded : 0.0;
    return out;
  }

 private:
  struct Leg {
    int ratio_channel = -1, slipping_channel = -1;
    bool slipping = false;  // at the last step
    bool open = false;      // an event runs (slipping, or stopped less than merge_gap ago)
    double start = 0, stopped = 0, peak = 0, distance = 0;
    std::int64_t events = 0;
    double total_time = 0, total_distance = 0, loaded_time = 0;
    double stance_loaded_time = 0, drag_time = 0;  // loaded in planned stance; slipping in swing
    double cone_edge_time = 0;  // loaded at the friction cone's edge (by force alone)
  };

  // Raises the open event, timed at its end (when the foot last stopped slipping).
  void close(Leg& leg, std::size_t i, gaitlab::AnalysisSink& sink) {
    char detail[128];
    std::snprintf(detail, sizeof detail, "from %.3f s for %.3f s, peak ratio %.3f, slipped %.4f m",
                  leg.start, leg.stopped - leg.start, leg.peak, leg.distance);
    sink.raise({leg.stopped,
                "slip",
                robot_->leg(i).name,
                detail,
                {{"start", "s", leg.start},
                 {"duration", "s", leg.stopped - leg.start},
                 {"peak_ratio", "", leg.peak},
                 {"slipped", "m", leg.distance}}});
    ++leg.events;
    leg.total_distance += leg.distance;
    leg.open = false;
  }

  double ratio_threshold_, speed_threshold_, min_force_, friction_, merge_gap_;
  const gaitlab::RobotModel* robot_ = nullptr;
  const gaitlab::Heightfield* terrain_ = nullptr;
  std::vector<Leg> legs_;
  double last_time_ = 0;
  bool started_ = false;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("ratio_threshold", "0.99", 0.0, 10.0, "",
                        "friction ratio at which a loaded foot counts as slipping"),
    gaitlab::real_param("speed_threshold", "0.005", 0.0, 10.0, "m/s",
                        "tangential speed above which a loaded foot counts as slipping"),
    gaitlab::real_param("min_normal_force", "0.5", 0.0, 1e4, "N",
                        "a foot carrying less is not judged (touchdown and lift-off)"),
    gaitlab::real_param(
        "friction", "0", 0.0, 10.0, "",
        "mu for the ratio; 0: the terrain's friction under the foot times the foot's "
        "foot_friction"),
    gaitlab::real_param("merge_gap", "0.05", 0.0, 1e3, "s",
                        "slips of one foot less than this apart are one event"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Analyser, SlipAnalyser, "analyser.slip", "1.1.0",
               "friction ratio and slip speed per foot; slip events, counts, time, distance",
               kParams)
