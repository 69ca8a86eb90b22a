#pragma once
// LCM's UDP multicast wire format, read by the recorder itself. LCM's receive API hands a
// subscriber a channel and a payload but hides who sent the message and its sequence
// number; the recorder needs both to say which sender lost what (docs/recording.md). A
// datagram is either a whole message ("LC02": magic, sequence number, channel, NUL,
// payload) or one fragment of a long one ("LC03": magic, sequence number, message size,
// fragment offset, fragment number, fragment count; fragment 0 carries the channel).
// Every integer is big-endian. Each LCM instance numbers its messages 0, 1, 2, ... and
// sends the fragments of one message back to back, so on loopback a sender's messages
// complete in sequence order and a gap is a lost message.
//
// Nothing here touches a socket, a file or LCM's API: the recorder node feeds datagrams in.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "navbench/common/params.hpp"

namespace navbench::recorder {

// Where a datagram came from: IPv4 address and UDP port, both in host byte order.
struct SenderAddress {
  std::uint32_t ip = 0;
  std::uint16_t port = 0;
  bool operator<(const SenderAddress& other) const {
    return std::tie(ip, port) < std::tie(other.ip, other.port);
  }
  bool operator==(const SenderAddress& other) const { return ip == other.ip && port == other.port; }
  std::string str() const;  // "127.0.0.1:40123"
};

struct WireMessage {
  SenderAddress sender;
  std::uint32_t seqno = 0;
  std::string channel;
  std::vector<std::uint8_t> payload;
};

// The recorder's tunable settings (navbench-record --print-defaults).
struct RecorderConfig {
  // how often buffered events reach the file at the latest: a SIGKILL loses at most this
  double flush_ms = 50.0;
  // the kernel receive buffer asked for (root may exceed net.core.rmem_max); only what is
  // queued costs memory. A lockstep run keeps about a frame in flight, a full-speed replay
  // much more.
  double socket_buffer_mb = 64.0;
  template <class V>
  void declare(V& v) {
    v.number("flush_ms", flush_ms, "ms", params::above(0.0),
             "write buffered events to the file at least this often");
    v.number("socket_buffer_mb", socket_buffer_mb, "MiB", params::between(0.25, 2047.0),
             "kernel receive buffer of the recorder's socket (at least the URL's recv_buf_size)");
  }
};

// The udpm URL parts the recorder needs ("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=N").
struct UdpmAddress {
  std::string group = "239.255.76.67";
  int port = 7667;
  long long recv_buf_bytes = 0;  // 0: not given in the URL
};
// Throws std::invalid_argument for a URL that is not udpm:// or has a bad port.
UdpmAddress parseUdpmUrl(const std::string& url);

// Turns datagrams into whole messages, one partial long message per sender (a sender
// finishes one message before it starts the next, so a fragment of a newer message means
// the older one lost a fragment; that loss shows as a sequence gap).
class Reassembler {
 public:
  // LCM refuses messages above 256 MB; anything claiming more is malformed. The partial
  // messages of all senders together may hold at most kPartialBudgetBytes, so a stream of
  // forged first fragments cannot exhaust memory (a fragment over budget is malformed).
  static constexpr std::uint32_t kMaxMessageBytes = 1u << 28;
  static constexpr std::size_t kPartialBudgetBytes = std::size_t{1} << 28;

  // A whole message when `datagram` completes one; nothing for a fragment that does not
  // finish its message or for a datagram that is not LCM (counted in malformed()).
  std::optional<WireMessage> feed(const SenderAddress& sender, const std::uint8_t* datagram,
                                  std::size_t size);

  std::int64_t malformed() const { return malformed_; }
  // Long messages given up because a newer message of the same sender began first.
  std::int64_t abandoned() const { return abandoned_; }

 private:
  struct Partial {
    std::uint32_t seqno = 0;
    std::string channel;
    std::vector<std::uint8_t> data;
    std::vector<bool> have;  // by fragment number
    std::size_t remaining = 0;
  };
  // One LC03 datagram, its header read.
  struct Fragment {
    std::uint32_t seqno = 0;
    std::uint32_t total = 0;  // the whole message's payload size
    std::uint32_t offset = 0;
    std::uint16_t number = 0;
    std::uint16_t count = 0;
    std::string channel;  // fragment 0 only
    const std::uint8_t* body = nullptr;
    std::size_t body_size = 0;
  };
  // The sender's partial message for `f` (a new one when `f` begins another message), or
  // nullptr when a new one would exceed the budget.
  Partial* partialFor(const SenderAddress& sender, const Fragment& f);
  std::optional<WireMessage> feedShort(const SenderAddress& sender, const std::uint8_t* datagram,
                                       std::size_t size);
  std::optional<WireMessage> feedFragment(const SenderAddress& sender, const std::uint8_t* datagram,
                                          std::size_t size);

  std::map<SenderAddress, Partial> partial_;
  std::size_t partial_bytes_ = 0;
  std::int64_t malformed_ = 0;
  std::int64_t abandoned_ = 0;
};

// What one sender sent, as far as its sequence numbers tell.
struct SenderRecord {
  SenderAddress address;
  std::uint32_t first_seqno = 0;
  std::uint32_t last_seqno = 0;
  std::int64_t messages = 0;      // recorded
  std::int64_t bytes = 0;         // payload bytes recorded
  std::int64_t lost = 0;          // sequence numbers skipped after the first one seen
  std::int64_t out_of_order = 0;  // a number at or below the last one (none on loopback)
  std::map<std::string, std::int64_t> channels;  // recorded messages per channel
  // Who it said it was (its PROCESS_STATUS), if it said so.
  std::string participant;
  long long pid = 0;
  bool final_status = false;  // it announced STOPPING or FAILED
};

// Per-sender accounting of whole messages, in the order they complete.
class SenderLedger {
 public:
  // Distinct channels tracked per sender; a sender spraying channel names is summed
  // under kOtherChannels beyond that, so the ledger's memory stays bounded.
  static constexpr std::size_t kMaxChannelsPerSender = 64;
  static constexpr const char* kOtherChannels = "(other channels)";

  SenderRecord& delivered(const WireMessage& message);
  const std::map<SenderAddress, SenderRecord>& senders() const { return senders_; }
  SenderRecord* find(const SenderAddress& address);

  std::int64_t messages() const;
  std::int64_t lost() const;

 private:
  std::map<SenderAddress, SenderRecord> senders_;
};

}  // namespace navbench::recorder
