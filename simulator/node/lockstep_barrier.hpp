#pragma once
// The simulator's side of the lockstep handshake and frame barrier (docs/lockstep.md):
// who has announced READY, who has synced which frame, and who is late. Pure bookkeeping,
// no bus and no clock; the node feeds it PROCESS_STATUS and SYNC messages.

#include <cstdint>
#include <string>
#include <vector>

namespace navbench::simnode {

class LockstepBarrier {
 public:
  /// The run's participants (--participants), in that order; a name given twice counts once.
  explicit LockstepBarrier(const std::vector<std::string>& participants);

  bool isParticipant(const std::string& name) const;
  /// READY from `name`; a process that is no participant is ignored.
  void onReady(const std::string& name);
  /// SYNC(frame) from `name`. False when `name` is no participant (the caller reports it).
  /// A SYNC for an older frame than one already synced changes nothing.
  bool onSync(const std::string& name, std::int64_t frame);

  bool allReady() const;
  bool allSynced(std::int64_t frame) const;
  /// The participants without READY, in --participants order.
  std::vector<std::string> notReady() const;
  /// The participants that have not synced `frame`, in --participants order.
  std::vector<std::string> lateFor(std::int64_t frame) const;

 private:
  struct Participant {
    std::string name;
    bool ready = false;
    std::int64_t synced_frame = -1;
  };
  Participant* find(const std::string& name);
  std::vector<Participant> participants_;
};

/// "a, b, c": for the failure messages.
std::string joinNames(const std::vector<std::string>& names);

}  // namespace navbench::simnode
