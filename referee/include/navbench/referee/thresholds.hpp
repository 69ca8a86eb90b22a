#pragma once
// The referee's fixed numbers: those that are no parameter. Every threshold a study may
// change is a field of its rule's config struct instead, declared once in its declare()
// with its unit, range and the rule it comes from (docs/referee.md; --print-defaults
// prints them all).
//
// "SSL rules" means the RoboCup Small Size League rules 2024; "TIGERs" means the TIGERs
// Mannheim AutoReferee; "thesis" means the navigation thesis this benchmark reproduces.

namespace navbench::referee {

// SSL rules, "Robot Shape": robots fit in a 0.18 m diameter cylinder.
inline constexpr double kRobotRadius_m = 0.09;

// The default of RefereeConfig::contact_distance_m, whose declared doc cites its source;
// also computeFacts' default.
inline constexpr double kContactDistance_m = 0.198;

// Frame times are sampled (60 Hz, utime-rounded); periodic checks such as "every 2 s" allow
// this much slack so that t = 1.9999999 counts as 2 s. Far below one frame period.
inline constexpr double kTimeTolerance_s = 1e-4;

}  // namespace navbench::referee
