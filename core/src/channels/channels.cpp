#include "gaitlab/channels/channels.hpp"

#include <fnmatch.h>

#include <algorithm>

namespace gaitlab {

std::vector<ChannelSpec> core_channels(const RobotModel& robot, bool sensed) {
  std::vector<ChannelSpec> out{{"time", "s"}};
  for (const char* a : {"x", "y", "z"}) out.push_back({std::string("body_") + a, "m"});
  if (sensed) {
    for (const char* a : {"roll", "pitch", "yaw"}) out.push_back({a, "rad"});
    for (const char* a : {"vx", "vy", "vz"}) out.push_back({std::string("body_") + a, "m/s"});
    for (const char* a : {"roll_rate", "pitch_rate", "yaw_rate"}) out.push_back({a, "rad/s"});
  }
  for (const LegModel& leg : robot.legs()) {
    out.push_back({leg.name + "_swing", "bool"});
    for (const JointModel& joint : leg.joints) {
      out.push_back({joint.name + "_q_desired", "rad"});
      if (sensed) {
        out.push_back({joint.name + "_q", "rad"});
        out.push_back({joint.name + "_qd", "rad/s"});
        out.push_back({joint.name + "_torque", "N m"});
      }
    }
    if (sensed) {
      out.push_back({leg.name + "_contact", "bool"});
      out.push_back({leg.name + "_normal_force", "N"});
      out.push_back({leg.name + "_friction_force", "N"});
      out.push_back({leg.name + "_slip_speed", "m/s"});
      // The friction force's direction too, for the replay's arrows (world frame).
      for (const char* a : {"x", "y", "z"}) out.push_back({leg.name + "_friction_" + a, "N"});
    }
  }
  return out;
}

std::vector<ChannelSpec> run_channels(const RobotModel& robot, bool sensed,
                                      const std::vector<StageChannels>& analysers) {
  std::vector<ChannelSpec> out = core_channels(robot, sensed);
  Diagnostics d;
  for (const StageChannels& stage : analysers) {
    for (const ChannelSpec& c : stage.channels) {
      const bool taken = std::any_of(out.begin(), out.end(),
                                     [&](const ChannelSpec& o) { return o.name == c.name; });
      if (taken) {
        d.error(stage.where, stage.slot,
                stage.type + " records '" + c.name + "', a channel another stage records");
      } else {
        out.push_back(c);
      }
    }
  }
  if (!d.empty()) throw InputError(d);
  return out;
}

std::vector<std::vector<std::size_t>> match_filter_channels(
    const std::vector<FilterConfig>& filters, const std::vector<std::string>& names) {
  Diagnostics d;
  std::vector<std::string> taken = names;
  std::vector<std::vector<std::size_t>> matches;
  for (const FilterConfig& f : filters) {
    std::vector<std::size_t> channels;
    for (const std::string& pattern : f.channels) {
      bool any = false;
      for (std::size_t c = 0; c < names.size(); ++c) {
        if (fnmatch(pattern.c_str(), names[c].c_str(), 0) != 0) continue;
        any = true;
        if (std::find(channels.begin(), channels.end(), c) == channels.end()) channels.push_back(c);
      }
      if (!any) {
        d.error(f.where, f.key_path + ".channels",
                "'" + pattern + "' matches no recorded channel (e.g. " + names.back() + ")");
      }
    }
    for (const std::size_t c : channels) {
      const std::string name = names[c] + f.suffix;
      if (std::find(taken.begin(), taken.end(), name) != taken.end()) {
        d.error(f.where, f.key_path, "the filtered channel '" + name + "' exists already");
      }
      taken.push_back(name);
    }
    matches.push_back(std::move(channels));
  }
  if (!d.empty()) throw InputError(d);
  return matches;
}

}  // namespace gaitlab
