#pragma once
// TBB, TBBES and TBBES-FB (thesis sections 3.3-3.4): one strategy composed of three parts,
// which the registry picks per name (strategy_registry.cpp):
//
//   name      state source                     navigator
//   tbb       VisionSource (+ delay margin)    FeedForwardNavigator, 4 cycles ahead
//   tbbes     SmithPredictorSource             FeedForwardNavigator, 1 cycle ahead
//   tbbes_fb  SmithPredictorSource             FeedbackNavigator
//
// and the same motion planner, BangBangSampler (tbb_sampler.hpp). Each name accepts only
// the parameters of its parts.

#include <cstdint>
#include <memory>
#include <string>

#include "navbench/common/params.hpp"
#include "navbench/planner/strategies/navigator.hpp"
#include "navbench/planner/strategies/state_source.hpp"
#include "navbench/planner/strategies/tbb_sampler.hpp"
#include "navbench/planner/strategy.hpp"

namespace navbench::planner {

/// The parameters of one composed strategy: its parts' keys side by side, at one level.
template <class SourceParams, class NavigatorParams>
struct TbbConfig {
  TbbSamplerParams sampler;
  double sample_dt_s = 0.05;
  NavigatorParams navigator;
  SourceParams source;

  template <class V>
  void declare(V& v) {
    sampler.declare(v);
    v.number("sample_dt_s", sample_dt_s, "s", params::above(0.0), "spacing of the output samples");
    navigator.declare(v);
    source.declare(v);
  }
};
using TbbVisionConfig = TbbConfig<DelayMarginParams, FeedForwardParams>;      ///< "tbb"
using TbbesConfig = TbbConfig<SmithPredictorParams, FeedForwardParams>;       ///< "tbbes"
using TbbesFeedbackConfig = TbbConfig<SmithPredictorParams, FeedbackParams>;  ///< "tbbes_fb"

/// The defaults of "tbb": its plan starts at the vision state, which shows the robot as it
/// was one vision latency (about 45 ms: 35 ms delay + 10 ms processing) ago, so "now" on its
/// plan lies about three cycles in; the fourth is the cycle the command is meant for (with
/// one cycle, TBB on navbench-sim accelerates at about a/6 and does not settle:
/// docs/strategies.md, "TBB and the delay"). Its loop still brakes late and weakly, so the
/// delay margin keeps its overshoot out of static obstacles ("TBB's delay margin").
TbbVisionConfig tbbDefaults();

class TbbStrategy final : public NavigationStrategy {
 public:
  /// Throws params::Error for sampler parameters outside their declared ranges.
  TbbStrategy(std::string name, const TbbSamplerParams& sampler, double sample_dt_s,
              std::unique_ptr<StateSource> source, std::unique_ptr<Navigator> navigator,
              std::uint64_t seed);
  PlanningOutput plan(const PlanningInput& input) override;
  void reset() override;
  std::string name() const override { return name_; }
  /// The sampler's outcome of the last plan() (for tests and telemetry).
  const SamplerResult& lastResult() const { return last_; }

 private:
  std::string name_;
  BangBangSampler sampler_;
  double sample_dt_s_;
  std::unique_ptr<StateSource> source_;
  std::unique_ptr<Navigator> navigator_;
  SamplerResult last_;
};

}  // namespace navbench::planner
