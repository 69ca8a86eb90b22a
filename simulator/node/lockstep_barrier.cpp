#include "lockstep_barrier.hpp"

#include <algorithm>

namespace navbench::simnode {

LockstepBarrier::LockstepBarrier(const std::vector<std::string>& participants) {
  for (const auto& name : participants) {
    if (!isParticipant(name)) participants_.push_back(Participant{name});
  }
}

LockstepBarrier::Participant* LockstepBarrier::find(const std::string& name) {
  for (auto& participant : participants_) {
    if (participant.name == name) return &participant;
  }
  return nullptr;
}

bool LockstepBarrier::isParticipant(const std::string& name) const {
  return std::any_of(participants_.begin(), participants_.end(),
                     [&](const Participant& p) { return p.name == name; });
}

void LockstepBarrier::onReady(const std::string& name) {
  if (Participant* participant = find(name)) participant->ready = true;
}

bool LockstepBarrier::onSync(const std::string& name, std::int64_t frame) {
  Participant* participant = find(name);
  if (participant == nullptr) return false;
  participant->synced_frame = std::max(participant->synced_frame, frame);
  return true;
}

bool LockstepBarrier::allReady() const { return notReady().empty(); }

bool LockstepBarrier::allSynced(std::int64_t frame) const { return lateFor(frame).empty(); }

std::vector<std::string> LockstepBarrier::notReady() const {
  std::vector<std::string> names;
  for (const auto& participant : participants_) {
    if (!participant.ready) names.push_back(participant.name);
  }
  return names;
}

std::vector<std::string> LockstepBarrier::lateFor(std::int64_t frame) const {
  std::vector<std::string> names;
  for (const auto& participant : participants_) {
    if (participant.synced_frame < frame) names.push_back(participant.name);
  }
  return names;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

}  // namespace navbench::simnode
