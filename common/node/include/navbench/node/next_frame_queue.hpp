#pragma once
// Inputs from other lockstep participants, held until the frame after the one they were
// sent in. A message sent during frame k may reach this process before or after it handles
// frame k; applying it only once a later frame starts removes that race, so a run is
// reproducible (docs/lockstep.md, docs/architecture.md "Inputs from other participants
// count from the next frame").

#include <cstdint>
#include <utility>
#include <vector>

namespace navbench::node {

template <typename Item>
class NextFrameQueue {
 public:
  /// Holds `item`, stamped with the sim time of the frame it was sent in, µs.
  void push(std::int64_t utime, Item item) { pending_.push_back({utime, std::move(item)}); }

  /// The items sent before `frame_utime` (utime < frame_utime), in arrival order, removed
  /// from the queue; later ones stay, in order.
  std::vector<Item> takeDue(std::int64_t frame_utime) {
    std::vector<Item> due;
    std::vector<Entry> later;
    for (Entry& entry : pending_) {
      if (entry.utime < frame_utime) {
        due.push_back(std::move(entry.item));
      } else {
        later.push_back(std::move(entry));
      }
    }
    pending_ = std::move(later);
    return due;
  }

  std::size_t size() const { return pending_.size(); }
  bool empty() const { return pending_.empty(); }

 private:
  struct Entry {
    std::int64_t utime;
    Item item;
  };
  std::vector<Entry> pending_;
};

}  // namespace navbench::node
