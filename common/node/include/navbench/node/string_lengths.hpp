#pragma once
// A pre-check of the string length fields of a message, run before lcm-gen's decoder sees
// the bytes. The generated C++ decoder reads a string as an int32 length L and then calls
// assign(p, L - 1) after checking only `L > bytes left`. L <= 0 makes assign throw
// (decodeMessage catches that), but L = INT32_MIN passes the check and L - 1 overflows
// (undefined; in practice INT32_MAX): the decoder copies 2 GB from past the buffer and the
// process dies of SIGSEGV. One 32-byte SYNC did that to navbench-sim, and no try/catch can
// stop it, so the bad length must be seen before decode (docs/reliability.md, "Decoder
// fuzzing").
//
// Each specialisation walks its type's wire layout (big-endian, 8-byte fingerprint first)
// up to every string length. The layouts are written by hand from lcmtypes/*.lcm; each is
// pinned to its fingerprint (kHash), and common/node/test/decode_test.cpp fails when a
// type's fingerprint changes, i.e. when its layout may have. A type without strings needs
// no specialisation (the default accepts).

#include <cstddef>
#include <cstdint>

#include "nbmsg/nav_telemetry_batch_t.hpp"
#include "nbmsg/nav_telemetry_t.hpp"
#include "nbmsg/process_status_t.hpp"
#include "nbmsg/sim_control_t.hpp"
#include "nbmsg/sync_t.hpp"
#include "nbmsg/task_event_t.hpp"

namespace navbench::node {

namespace detail {

// Reads the wire bytes the way the generated decoder does, but only to find the string
// lengths. Running out of bytes ends the walk as "no bad length": the generated decoder
// stops (returns -1) at the same place, before it could reach a later string.
class StringLengthWalker {
 public:
  StringLengthWalker(const void* data, std::size_t size)
      : bytes_(static_cast<const unsigned char*>(data)), size_(size) {}

  // Skips a fixed-size run of fields.
  StringLengthWalker& skip(std::size_t n) {
    if (done_) return *this;
    if (n > size_ - pos_) {
      done_ = true;
    } else {
      pos_ += n;
    }
    return *this;
  }

  // One string: its int32 length L counts the terminating NUL, so a real string has L >= 1.
  StringLengthWalker& string() {
    std::int32_t length = 0;
    if (!int32(length)) return *this;
    if (length < 1) {
      bad_ = true;
      done_ = true;
      return *this;
    }
    return skip(static_cast<std::size_t>(length));
  }

  // An int16 array length (the generated decoder rejects a negative one itself).
  std::int16_t count16() {
    if (done_ || size_ - pos_ < 2) {
      done_ = true;
      return 0;
    }
    const auto value = static_cast<std::uint16_t>((bytes_[pos_] << 8) | bytes_[pos_ + 1]);
    pos_ += 2;
    return static_cast<std::int16_t>(value);
  }

  // An int16 count of fixed-size elements, and the elements. A negative count ends the walk
  // (the generated decoder rejects it, so nothing after it is read).
  StringLengthWalker& fixedArray16(std::size_t element_bytes) {
    const std::int16_t count = count16();
    if (count < 0) {
      done_ = true;
      return *this;
    }
    return skip(static_cast<std::size_t>(count) * element_bytes);
  }

  bool bad() const { return bad_; }
  bool done() const { return done_; }

 private:
  bool int32(std::int32_t& out) {
    if (done_ || size_ - pos_ < 4) {
      done_ = true;
      return false;
    }
    const std::uint32_t value =
        (std::uint32_t{bytes_[pos_]} << 24) | (std::uint32_t{bytes_[pos_ + 1]} << 16) |
        (std::uint32_t{bytes_[pos_ + 2]} << 8) | std::uint32_t{bytes_[pos_ + 3]};
    pos_ += 4;
    out = static_cast<std::int32_t>(value);
    return true;
  }

  const unsigned char* bytes_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool done_ = false;
  bool bad_ = false;
};

constexpr std::size_t kFingerprintBytes = 8;

}  // namespace detail

// hasBadStringLength(data, size): whether some string length field of a Msg is < 1.
template <class Msg>
struct StringLengths {
  static constexpr bool kHasStrings = false;
  static bool bad(const void*, std::size_t) { return false; }
};

template <>
struct StringLengths<nbmsg::sync_t> {
  static constexpr bool kHasStrings = true;
  static constexpr std::int64_t kHash = -1026042654152128525LL;
  static bool bad(const void* data, std::size_t size) {
    detail::StringLengthWalker w(data, size);
    w.skip(detail::kFingerprintBytes).skip(8 + 8).string();  // utime, frame_number, participant
    return w.bad();
  }
};

template <>
struct StringLengths<nbmsg::process_status_t> {
  static constexpr bool kHasStrings = true;
  static constexpr std::int64_t kHash = 2948856244724698888LL;
  static bool bad(const void* data, std::size_t size) {
    detail::StringLengthWalker w(data, size);
    w.skip(detail::kFingerprintBytes).skip(8).string();  // utime, participant
    w.skip(1).string().string();                         // state, version, config_hash
    w.skip(4).string();                                  // pid, detail
    const std::int16_t num_counters = w.count16();
    for (int i = 0; i < num_counters && !w.bad(); ++i) w.string();  // counter_names
    return w.bad();
  }
};

namespace detail {

// One nav_telemetry_t as it is encoded on its own after the fingerprint, or inside a batch
// (nested structs carry no fingerprint).
inline void walkTelemetry(StringLengthWalker& w) {
  w.skip(8 + 8 + 1 + 2 + 8 + 1).string();  // utime .. state, then strategy
  w.skip(1 + 31 * 8 + 8);                  // plan_status, 31 doubles, planning_time_us
  w.fixedArray16(5 * sizeof(double));      // samples: t, x, y, vx, vy
  w.fixedArray16(1 + 7 * sizeof(double));  // obstacles: kind, then seven doubles
}

}  // namespace detail

template <>
struct StringLengths<nbmsg::nav_telemetry_t> {
  static constexpr bool kHasStrings = true;
  static constexpr std::int64_t kHash = 2119396068473153794LL;
  static bool bad(const void* data, std::size_t size) {
    detail::StringLengthWalker w(data, size);
    w.skip(detail::kFingerprintBytes);
    detail::walkTelemetry(w);
    return w.bad();
  }
};

template <>
struct StringLengths<nbmsg::nav_telemetry_batch_t> {
  static constexpr bool kHasStrings = true;
  static constexpr std::int64_t kHash = -5737081302242462701LL;
  static bool bad(const void* data, std::size_t size) {
    detail::StringLengthWalker w(data, size);
    w.skip(detail::kFingerprintBytes).skip(8 + 8 + 1);  // utime, vision_frame, team
    const std::int16_t num_robots = w.count16();
    for (int i = 0; i < num_robots && !w.bad() && !w.done(); ++i) detail::walkTelemetry(w);
    return w.bad();
  }
};

template <>
struct StringLengths<nbmsg::sim_control_t> {
  static constexpr bool kHasStrings = true;
  static constexpr std::int64_t kHash = -3153407911960468935LL;
  static bool bad(const void* data, std::size_t size) {
    detail::StringLengthWalker w(data, size);
    w.skip(detail::kFingerprintBytes).skip(8 + 8 + 1).string();  // utime, seq, reset, realism
    return w.bad();
  }
};

template <>
struct StringLengths<nbmsg::task_event_t> {
  static constexpr bool kHasStrings = true;
  static constexpr std::int64_t kHash = -5724079596074650156LL;
  static bool bad(const void* data, std::size_t size) {
    detail::StringLengthWalker w(data, size);
    // utime, task_id, event, team, robot_id, measured, target_index, five doubles
    w.skip(detail::kFingerprintBytes).skip(8 + 8 + 1 + 1 + 2 + 1 + 2 + 5 * 8);
    w.string().string();  // scenario, detail
    return w.bad();
  }
};

template <class Msg>
bool hasBadStringLength(const void* data, std::size_t size) {
  return StringLengths<Msg>::bad(data, size);
}

}  // namespace navbench::node
