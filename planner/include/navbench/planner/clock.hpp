#pragma once
// The wall clock as an input. Plans never depend on it (they are a function of the input,
// the parameters and the seed); only budgets and measurements do: the planning time in
// NAV_TELEMETRY and OMPL's safety cap. The node passes the real clock in; tests pass a fake
// one, and an empty clock means "none": no planning time, no wall-clock cap.

#include <functional>

namespace navbench::planner {

/// Seconds on a monotonic clock since an arbitrary start.
using MonotonicClock = std::function<double()>;

}  // namespace navbench::planner
