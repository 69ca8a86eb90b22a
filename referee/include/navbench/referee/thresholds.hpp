#pragma once
// Referee thresholds with their units and the rule each comes from. Rule configs use them
// as defaults, so a study can change a number without touching a rule.
//
// "SSL rules" means the RoboCup Small Size League rules 2024; "TIGERs" means the TIGERs
// Mannheim AutoReferee; "thesis" means the navigation thesis this benchmark reproduces.

namespace navbench::referee {

// SSL rules, "Robot Shape": robots fit in a 0.18 m diameter cylinder.
inline constexpr double kRobotRadius_m = 0.09;

// TIGERs bot-crash detector: robots touch when their centres are within 2 R x 1.1, i.e. the
// hulls with 10 % tolerance (thesis: rounded to 0.2 m).
inline constexpr double kContactDistance_m = 0.198;

// SSL rules, "Crashing": a foul when the relative velocity projected onto the line between
// the centres exceeds 1.5 m/s.
inline constexpr double kCrashSpeed_mps = 1.5;

// SSL rules, "Crashing": when the robots' absolute speeds differ by less than 0.3 m/s both
// teams are charged (drawn crash); otherwise the faster robot is the violator.
inline constexpr double kCrashDrawnSpeedDiff_mps = 0.3;

// TIGERs bot-crash detector: robots of a reported crash are not judged again for 2 s, so one
// collision yields one event.
inline constexpr double kCrashCooldown_s = 2.0;

// Thesis invasion metric: after an invasion the robot has 2 s to leave the defense area,
// otherwise a new invasion is counted.
inline constexpr double kInvasionRecount_s = 2.0;

// SSL rules, "Defense Area": partially inside when any part of the robot is inside
// (e > -R); TIGERs tolerates 0.02 m. Our default is the strict rule.
inline constexpr double kInvasionTolerance_m = 0.0;

// SSL rules, "Robot Too Close To Opponent Defense Area": during STOP (and free kicks)
// robots keep 0.2 m from the opponent's defense area.
inline constexpr double kOpponentDefenseAreaMargin_m = 0.2;

// SSL rules, "Robot Too Close To Opponent Defense Area" / TIGERs: 2 s after STOP to get
// clear of the area.
inline constexpr double kDefenseAreaMarginGrace_s = 2.0;

// SSL rules, "Stop" / "Robot Stop Speed": at most 1.5 m/s during STOP ...
inline constexpr double kStopSpeedLimit_mps = 1.5;
// ... after 2 s of braking grace.
inline constexpr double kStopGrace_s = 2.0;
// TIGERs bot-stop-speed detector: the violation must last 0.3 s, and is counted once per
// robot per stoppage.
inline constexpr double kStopSpeedPersistence_s = 0.3;

// SSL rules, "Halt": robots must stop; they get 2 s to brake.
inline constexpr double kHaltGrace_s = 2.0;
// Our own metric (the rules have no HALT event): a robot faster than this after the grace
// is still moving. 0.1 m/s is well above settled sim-truth jitter.
inline constexpr double kHaltMotionSpeed_mps = 0.1;

// SSL rules, "Yellow Card": every third foul of a team earns a yellow card ...
inline constexpr int kFoulsPerYellowCard = 3;
// ... which lasts 120 s of playing time (the clock stands still in HALT and STOP).
inline constexpr double kYellowCardDuration_s = 120.0;
// SSL rules, "Red Card": a third yellow card while two are still active becomes red.
inline constexpr int kActiveYellowCardsForRed = 3;

// Frame times are sampled (60 Hz, utime-rounded); periodic checks such as "every 2 s" allow
// this much slack so that t = 1.9999999 counts as 2 s. Far below one frame period.
inline constexpr double kTimeTolerance_s = 1e-4;

}  // namespace navbench::referee
