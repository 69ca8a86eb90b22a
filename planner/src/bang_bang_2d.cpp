#include "navbench/planner/bang_bang_2d.hpp"

#include <algorithm>
#include <cmath>

namespace navbench::planner {
namespace {

// The search stops once the axis times agree this closely. With a target at rest the only
// cost of a mismatch is that one axis waits; 10 us is far below a 60 Hz cycle.
constexpr double kSyncTolerance_s = 1e-5;
constexpr int kMaxSyncEvaluations = 40;
constexpr double kHalfPi = 1.57079632679489661923;
// Alpha stays this far inside (0, pi/2) so that neither axis gets zero limits.
constexpr double kAlphaMargin_rad = 1e-6;

int signOf(double value) { return value > 0.0 ? 1 : (value < 0.0 ? -1 : 0); }

}  // namespace

BangBang2D::BangBang2D(const State2D& start, const State2D& target, const MotionLimits& limits) {
  validate(limits);
  // gap(alpha) = Tx - Ty grows with alpha (x loses its share, y gains it). TIGERs bisects it
  // from pi/4; we start at the direction of travel instead, which is exact for a start at
  // rest, then bracket the root and close in with regula falsi (Illinois variant).
  double best_gap_s = INFINITY;
  int evaluations = 0;
  const auto gapAt = [&](double alpha) {
    const BangBang1D x(start.position_m.x(), start.velocity_mps.x(), target.position_m.x(),
                       target.velocity_mps.x(), limits.scaled(std::cos(alpha)));
    const BangBang1D y(start.position_m.y(), start.velocity_mps.y(), target.position_m.y(),
                       target.velocity_mps.y(), limits.scaled(std::sin(alpha)));
    ++evaluations;
    const double gap_s = x.duration() - y.duration();
    if (std::abs(gap_s) < best_gap_s) {
      best_gap_s = std::abs(gap_s);
      x_ = x;
      y_ = y;
      alpha_rad_ = alpha;
    }
    return gap_s;
  };
  const auto clampAlpha = [](double alpha) {
    return std::clamp(alpha, kAlphaMargin_rad, kHalfPi - kAlphaMargin_rad);
  };

  const Vec2 delta = (target.position_m - start.position_m).cwiseAbs();
  double a0 = clampAlpha(delta.isZero() ? kHalfPi / 2.0 : std::atan2(delta.y(), delta.x()));
  double g0 = gapAt(a0);

  // Walk with doubling steps toward the sign change, never more than half the way to the
  // boundary: near alpha = 0 or pi/2 one axis gets almost no limits and its time explodes,
  // which would stall the secant steps below.
  double a1 = a0;
  double g1 = g0;
  double step = kHalfPi / 16.0;
  bool bracketed = false;
  while (best_gap_s >= kSyncTolerance_s && evaluations < kMaxSyncEvaluations) {
    const double room = g1 > 0.0 ? a1 - kAlphaMargin_rad : kHalfPi - kAlphaMargin_rad - a1;
    if (room < 1e-9) break;  // pinned at a boundary: no equal split exists
    const double a_next = a1 + (g1 > 0.0 ? -1.0 : 1.0) * std::min(step, 0.5 * room);
    const double g_next = gapAt(a_next);
    a0 = a1;
    g0 = g1;
    a1 = a_next;
    g1 = g_next;
    if (signOf(g1) != signOf(g0)) {
      bracketed = true;
      break;
    }
    step *= 2.0;
  }

  // Illinois: a secant step inside the bracket, halving the weight of an end that stays.
  // When the two gaps differ by orders of magnitude the secant point hugs one end, so
  // bisect instead.
  int kept_side = 0;
  while (bracketed && best_gap_s >= kSyncTolerance_s && evaluations < kMaxSyncEvaluations &&
         std::abs(a1 - a0) > 1e-12) {
    const double ratio = std::abs(g0) / std::abs(g1);
    const bool secant = ratio < 50.0 && ratio > 1.0 / 50.0;
    const double a_new = secant ? (a0 * g1 - a1 * g0) / (g1 - g0) : 0.5 * (a0 + a1);
    const double g_new = gapAt(a_new);
    if (signOf(g_new) == signOf(g1)) {
      a1 = a_new;
      g1 = g_new;
      if (kept_side == 0 && secant) g0 *= 0.5;
      kept_side = 0;
    } else {
      a0 = a_new;
      g0 = g_new;
      if (kept_side == 1 && secant) g1 *= 0.5;
      kept_side = 1;
    }
  }
  duration_s_ = std::max(x_.duration(), y_.duration());
}

TrajectoryPoint BangBang2D::at(double t_s) const {
  const State1D sx = x_.at(t_s);
  const State1D sy = y_.at(t_s);
  return {t_s, {sx.s_m, sy.s_m}, {sx.v_mps, sy.v_mps}, {sx.a_mps2, sy.a_mps2}};
}

}  // namespace navbench::planner
