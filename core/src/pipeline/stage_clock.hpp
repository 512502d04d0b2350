// Timing a run's stages into a RunProfile, or doing nothing when there is none.
#pragma once

#include <chrono>
#include <string>

#include "gaitlab/pipeline/run_profile.hpp"

namespace gaitlab {

class StageClock {
 public:
  // A stage that is not timed (none registered, or no profile): its scopes do nothing.
  static constexpr std::size_t kUntimed = static_cast<std::size_t>(-1);

  explicit StageClock(RunProfile* profile) : profile_(profile) {}

  // The stage's index, adding it when new; kUntimed without a profile.
  std::size_t stage(const std::string& name, bool in_loop) {
    if (profile_ == nullptr) return kUntimed;
    for (std::size_t i = 0; i < profile_->stages.size(); ++i) {
      if (profile_->stages[i].stage == name) return i;
    }
    profile_->stages.push_back({name, 0.0, 0, in_loop});
    return profile_->stages.size() - 1;
  }

  // Adds the time from its construction to its end (or a throw) to one stage.
  class Scope {
   public:
    Scope(RunProfile* profile, std::size_t stage)
        : profile_(stage == kUntimed ? nullptr : profile), stage_(stage) {
      if (profile_ != nullptr) start_ = std::chrono::steady_clock::now();
    }
    ~Scope() {
      if (profile_ == nullptr) return;
      StageTiming& s = profile_->stages[stage_];
      s.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      ++s.calls;
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    RunProfile* profile_;
    std::size_t stage_;
    std::chrono::steady_clock::time_point start_;
  };

  Scope time(std::size_t stage) const { return {profile_, stage}; }

 private:
  RunProfile* profile_;
};

}  // namespace gaitlab
