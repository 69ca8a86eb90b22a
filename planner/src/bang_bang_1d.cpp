#include "navbench/planner/bang_bang_1d.hpp"

#include <algorithm>
#include <cmath>

namespace navbench::planner {
namespace {

// Below this mismatch between the requested distance and the distance of the direct ramp
// (v0 straight to v1) the direct ramp is used. Without it, rounding could turn a profile
// that needs no peak into one that reverses direction.
constexpr double kDirectRampTolerance_m = 1e-9;

}  // namespace

double rampDistance(double va_mps, double vb_mps, const MotionLimits& limits) {
  if (va_mps * vb_mps >= 0.0) {
    const double limit =
        std::abs(vb_mps) > std::abs(va_mps) ? limits.accel_mps2 : limits.brake_mps2;
    return (va_mps + vb_mps) * std::abs(vb_mps - va_mps) / (2.0 * limit);
  }
  // Through zero: brake to a stop, then accelerate the other way.
  return va_mps * std::abs(va_mps) / (2.0 * limits.brake_mps2) +
         vb_mps * std::abs(vb_mps) / (2.0 * limits.accel_mps2);
}

BangBang1D::BangBang1D(double s0_m, double v0_mps, double s1_m, double v1_mps,
                       const MotionLimits& limits)
    : s_end_m_(s0_m), v_end_mps_(v0_mps), s_start_m_(s0_m), v_start_mps_(v0_mps) {
  validate(limits);
  const double d = s1_m - s0_m;
  const double d_direct = rampDistance(v0_mps, v1_mps, limits);

  if (std::abs(d - d_direct) > kDirectRampTolerance_m) {
    // Work in the frame where the peak velocity is the largest velocity (sigma = +1);
    // the limits depend on |v| only, so mirroring leaves them unchanged.
    const double sigma = d > d_direct ? 1.0 : -1.0;
    const double w0 = sigma * v0_mps;
    const double w1 = sigma * v1_mps;
    const double e = sigma * d;
    const double cap = std::max(limits.vmax_mps, std::abs(v1_mps));
    // For a peak wp >= max(w0, w1, 0) the covered distance is
    //   wp^2 (1/(2 acc) + 1/(2 brk)) - w0^2/(2 lim0) - w1^2/(2 lim1),
    // where lim0 is the limit of the ramp leaving w0 and lim1 of the ramp into w1.
    // (When w0 or w1 is negative, the ramp passes through zero and the formula still
    // holds.) Solve it for wp.
    const double lim0 = w0 >= 0.0 ? limits.accel_mps2 : limits.brake_mps2;
    const double lim1 = w1 >= 0.0 ? limits.brake_mps2 : limits.accel_mps2;
    const double k = 0.5 / limits.accel_mps2 + 0.5 / limits.brake_mps2;
    const double wp_sq = (e + w0 * w0 / (2.0 * lim0) + w1 * w1 / (2.0 * lim1)) / k;
    double wp = std::max(std::sqrt(std::max(wp_sq, 0.0)), std::max(w0, w1));
    double cruise_s = 0.0;
    if (wp > cap) {
      wp = cap;
      const double ramps = rampDistance(w0, cap, limits) + rampDistance(cap, w1, limits);
      cruise_s = std::max(e - ramps, 0.0) / cap;
    }
    rampTo(sigma * wp, limits);
    push(cruise_s, 0.0);
  }
  rampTo(v1_mps, limits);
  // Pin the end to the exact target so evaluation after the end carries no rounding.
  s_end_m_ = s1_m;
  v_end_mps_ = v1_mps;
}

void BangBang1D::push(double duration_s, double a_mps2) {
  if (!(duration_s > 0.0)) return;
  phases_[static_cast<std::size_t>(phase_count_++)] = {duration_s_, s_end_m_, v_end_mps_, a_mps2};
  s_end_m_ += v_end_mps_ * duration_s + 0.5 * a_mps2 * duration_s * duration_s;
  v_end_mps_ += a_mps2 * duration_s;
  duration_s_ += duration_s;
}

void BangBang1D::rampTo(double v_mps, const MotionLimits& limits) {
  const double from = v_end_mps_;
  if (from * v_mps < 0.0) {
    rampTo(0.0, limits);
    rampTo(v_mps, limits);
    return;
  }
  const double limit = std::abs(v_mps) > std::abs(from) ? limits.accel_mps2 : limits.brake_mps2;
  const double dv = v_mps - from;
  push(std::abs(dv) / limit, dv >= 0.0 ? limit : -limit);
  v_end_mps_ = v_mps;  // exact, so the next phase starts from the intended velocity
}

State1D BangBang1D::at(double t_s) const {
  if (!(t_s > 0.0)) {
    return {s_start_m_, v_start_mps_, phase_count_ > 0 ? phases_[0].a_mps2 : 0.0};
  }
  if (t_s >= duration_s_) {
    return {s_end_m_ + v_end_mps_ * (t_s - duration_s_), v_end_mps_, 0.0};
  }
  int i = phase_count_ - 1;
  while (i > 0 && phases_[static_cast<std::size_t>(i)].t0_s > t_s) --i;
  const Phase& p = phases_[static_cast<std::size_t>(i)];
  const double tau = t_s - p.t0_s;
  return {p.s0_m + p.v0_mps * tau + 0.5 * p.a_mps2 * tau * tau, p.v0_mps + p.a_mps2 * tau,
          p.a_mps2};
}

double BangBang1D::peakSpeed() const {
  double peak = std::abs(v_start_mps_);
  for (int i = 0; i < phase_count_; ++i) {
    const Phase& p = phases_[static_cast<std::size_t>(i)];
    const double t_end =
        i + 1 < phase_count_ ? phases_[static_cast<std::size_t>(i) + 1].t0_s : duration_s_;
    peak = std::max(peak, std::abs(p.v0_mps + p.a_mps2 * (t_end - p.t0_s)));
  }
  return peak;
}

}  // namespace navbench::planner
