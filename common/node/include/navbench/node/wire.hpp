#pragma once
// Team colours between the library's Team and the bus's team_t constants. Every node
// converts at its boundary with these, so an unknown colour is handled the same everywhere.

#include <cstdint>
#include <optional>

#include "navbench/common/types.hpp"
#include "nbmsg/team_t.hpp"

namespace navbench::node {

inline std::int8_t wireTeam(Team team) {
  return team == Team::kBlue ? nbmsg::team_t::BLUE : nbmsg::team_t::YELLOW;
}

/// nullopt for anything but team_t.BLUE / team_t.YELLOW (the caller reports it).
inline std::optional<Team> teamFromWire(std::int8_t team) {
  if (team == nbmsg::team_t::BLUE) return Team::kBlue;
  if (team == nbmsg::team_t::YELLOW) return Team::kYellow;
  return std::nullopt;
}

}  // namespace navbench::node
