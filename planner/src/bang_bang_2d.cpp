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

double clampAlpha(double alpha) {
  return std::clamp(alpha, kAlphaMargin_rad, kHalfPi - kAlphaMargin_rad);
}

// The search for the split angle alpha: gap(alpha) = Tx - Ty, which grows with alpha (x loses
// its share, y gains it). Every evaluation keeps the best pair of axis profiles so far.
struct SplitSearch {
  SplitSearch(const State2D& start_in, const State2D& target_in, const MotionLimits& limits_in)
      : start(start_in), target(target_in), limits(limits_in) {}

  const State2D& start;
  const State2D& target;
  const MotionLimits& limits;
  double best_gap_s = INFINITY;
  int evaluations = 0;
  BangBang1D x;
  BangBang1D y;
  double alpha_rad = 0.0;

  double gapAt(double alpha) {
    const BangBang1D bx(start.position_m.x(), start.velocity_mps.x(), target.position_m.x(),
                        target.velocity_mps.x(), limits.scaled(std::cos(alpha)));
    const BangBang1D by(start.position_m.y(), start.velocity_mps.y(), target.position_m.y(),
                        target.velocity_mps.y(), limits.scaled(std::sin(alpha)));
    ++evaluations;
    const double gap_s = bx.duration() - by.duration();
    if (std::abs(gap_s) < best_gap_s) {
      best_gap_s = std::abs(gap_s);
      x = bx;
      y = by;
      alpha_rad = alpha;
    }
    return gap_s;
  }
  bool searching() const {
    return best_gap_s >= kSyncTolerance_s && evaluations < kMaxSyncEvaluations;
  }
};

// Two angles and their gaps; bracketed: the gaps differ in sign.
struct Bracket {
  double a0 = 0.0;
  double g0 = 0.0;
  double a1 = 0.0;
  double g1 = 0.0;
  bool bracketed = false;
};

// Walks with doubling steps toward the sign change, never more than half the way to the
// boundary: near alpha = 0 or pi/2 one axis gets almost no limits and its time explodes,
// which would stall the secant steps that follow.
Bracket bracketRoot(SplitSearch& search, double a0, double g0) {
  Bracket b{a0, g0, a0, g0, false};
  double step = kHalfPi / 16.0;
  while (search.searching()) {
    const double room = b.g1 > 0.0 ? b.a1 - kAlphaMargin_rad : kHalfPi - kAlphaMargin_rad - b.a1;
    if (room < 1e-9) break;  // pinned at a boundary: no equal split exists
    const double a_next = b.a1 + (b.g1 > 0.0 ? -1.0 : 1.0) * std::min(step, 0.5 * room);
    const double g_next = search.gapAt(a_next);
    b.a0 = b.a1;
    b.g0 = b.g1;
    b.a1 = a_next;
    b.g1 = g_next;
    if (signOf(b.g1) != signOf(b.g0)) {
      b.bracketed = true;
      break;
    }
    step *= 2.0;
  }
  return b;
}

// Illinois: a secant step inside the bracket, halving the weight of an end that stays. When
// the two gaps differ by orders of magnitude the secant point hugs one end, so bisect
// instead.
void closeIn(SplitSearch& search, Bracket b) {
  int kept_side = 0;
  while (b.bracketed && search.searching() && std::abs(b.a1 - b.a0) > 1e-12) {
    const double ratio = std::abs(b.g0) / std::abs(b.g1);
    const bool secant = ratio < 50.0 && ratio > 1.0 / 50.0;
    const double a_new = secant ? (b.a0 * b.g1 - b.a1 * b.g0) / (b.g1 - b.g0) : 0.5 * (b.a0 + b.a1);
    const double g_new = search.gapAt(a_new);
    if (signOf(g_new) == signOf(b.g1)) {
      b.a1 = a_new;
      b.g1 = g_new;
      if (kept_side == 0 && secant) b.g0 *= 0.5;
      kept_side = 0;
    } else {
      b.a0 = a_new;
      b.g0 = g_new;
      if (kept_side == 1 && secant) b.g1 *= 0.5;
      kept_side = 1;
    }
  }
}

}  // namespace

BangBang2D::BangBang2D(const State2D& start, const State2D& target, const MotionLimits& limits) {
  validate(limits);
  // TIGERs bisects alpha from pi/4; we start at the direction of travel instead, which is
  // exact for a start at rest, then bracket the root and close in with regula falsi.
  SplitSearch search(start, target, limits);
  const Vec2 delta = (target.position_m - start.position_m).cwiseAbs();
  const double a0 = clampAlpha(delta.isZero() ? kHalfPi / 2.0 : std::atan2(delta.y(), delta.x()));
  const double g0 = search.gapAt(a0);
  closeIn(search, bracketRoot(search, a0, g0));
  x_ = search.x;
  y_ = search.y;
  alpha_rad_ = search.alpha_rad;
  duration_s_ = std::max(x_.duration(), y_.duration());
}

TrajectoryPoint BangBang2D::at(double t_s) const {
  const State1D sx = x_.at(t_s);
  const State1D sy = y_.at(t_s);
  return {t_s, {sx.s_m, sy.s_m}, {sx.v_mps, sy.v_mps}, {sx.a_mps2, sy.a_mps2}};
}

}  // namespace navbench::planner
