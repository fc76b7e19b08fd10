#pragma once
// One progress callback over a call that makes several runs (a LOD chain's levels, a run made again with fewer
// seams, a probe): the caller's fraction goes from 0 to 1 once, however the runs inside report theirs. A run
// reports through a span of the caller's range; what it reports is never below what was reported before, so a
// run made again holds the caller's bar where it was (its calls still let the caller cancel).
#include <algorithm>
#include <cmath>
#include <memory>

#include "basin/decimate.hpp"
#include "basin/error.hpp"

namespace basin::detail {

class CallProgress {
 public:
  /// `hold_one`: a run's own 1 is held just below 1, for finish() to say (a call that may run again, or
  /// probe, after its first run ends); else a run's 1 is the caller's, and finish() has nothing to add.
  CallProgress(const DecimateProgress& to, bool hold_one) {
    if (to) state_ = std::make_shared<State>(State{to, 0.0, false, hold_one});
  }

  /// A run's progress: its fraction f lands at lo + f (hi - lo) of the caller's, raised to what was reported
  /// before; once 1 is reported no call follows. Empty when the caller gave no callback. The runs report from
  /// one thread at a time (the collapse loops), so the state needs no lock.
  DecimateProgress span(double lo, double hi) const {
    if (!state_) return {};
    return [s = state_, lo, hi](double f) {
      if (s->done) return true;
      double at = std::max(s->at, lo + std::clamp(f, 0.0, 1.0) * (hi - lo));
      if (s->hold_one) at = std::min(at, std::nextafter(1.0, 0.0));
      s->at = at;
      s->done = at >= 1.0;
      return s->to(at);
    };
  }

  /// Reports 1 unless a run did; throws Cancelled if the callback says so.
  void finish() const {
    if (!state_ || state_->done) return;
    state_->done = true;
    if (!state_->to(1.0)) throw Cancelled();
  }

 private:
  struct State {
    DecimateProgress to;
    double at;
    bool done;
    bool hold_one;
  };
  std::shared_ptr<State> state_;
};

}  // namespace basin::detail
