#include "navbench/recorder/lcm_wire.hpp"

#include <cstring>
#include <stdexcept>

namespace navbench::recorder {
namespace {

constexpr std::uint32_t kMagicShort = 0x4c433032;  // "LC02"
constexpr std::uint32_t kMagicLong = 0x4c433033;   // "LC03"
constexpr std::size_t kShortHeader = 8;            // magic, seqno
constexpr std::size_t kLongHeader = 20;            // + size, offset, number, count
// LCM's limit on channel names (LCM_MAX_CHANNEL_NAME_LENGTH).
constexpr std::size_t kMaxChannel = 63;

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}
std::uint16_t be16(const std::uint8_t* p) { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }

// Length of the NUL-terminated channel name at `p` within `size` bytes, or nothing when
// there is no NUL within the limit.
std::optional<std::size_t> channelLength(const std::uint8_t* p, std::size_t size) {
  const std::size_t limit = std::min(size, kMaxChannel + 1);
  const void* nul = std::memchr(p, 0, limit);
  if (nul == nullptr) return std::nullopt;
  return static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - p);
}

}  // namespace

std::string SenderAddress::str() const {
  return std::to_string(ip >> 24) + "." + std::to_string((ip >> 16) & 0xff) + "." +
         std::to_string((ip >> 8) & 0xff) + "." + std::to_string(ip & 0xff) + ":" +
         std::to_string(port);
}

UdpmAddress parseUdpmUrl(const std::string& url) {
  UdpmAddress out;
  if (url.empty()) return out;
  const std::string scheme = "udpm://";
  if (url.compare(0, scheme.size(), scheme) != 0) {
    throw std::invalid_argument("LCM URL '" + url + "' is not udpm://ADDRESS:PORT");
  }
  const std::string rest = url.substr(scheme.size());
  const std::string hostport = rest.substr(0, rest.find('?'));
  const auto colon = hostport.rfind(':');
  if (!hostport.empty()) out.group = hostport.substr(0, colon);
  if (colon != std::string::npos) {
    const std::string port = hostport.substr(colon + 1);
    std::size_t used = 0;
    int value = -1;
    try {
      value = std::stoi(port, &used);
    } catch (const std::exception&) {
    }
    if (used != port.size() || value <= 0 || value > 65535) {
      throw std::invalid_argument("LCM URL '" + url + "' has a bad port '" + port + "'");
    }
    out.port = value;
  }
  const auto query = rest.find('?');
  if (query != std::string::npos) {
    std::string options = rest.substr(query + 1);
    std::size_t start = 0;
    while (start <= options.size()) {
      const auto end = options.find('&', start);
      const std::string item = options.substr(start, end - start);
      const std::string key = "recv_buf_size=";
      if (item.compare(0, key.size(), key) == 0) {
        try {
          out.recv_buf_bytes = std::stoll(item.substr(key.size()));
        } catch (const std::exception&) {
          throw std::invalid_argument("LCM URL '" + url + "' has a bad recv_buf_size");
        }
      }
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  return out;
}

std::optional<WireMessage> Reassembler::feed(const SenderAddress& sender,
                                             const std::uint8_t* datagram, std::size_t size) {
  if (size < kShortHeader) {
    ++malformed_;
    return std::nullopt;
  }
  const std::uint32_t magic = be32(datagram);
  if (magic == kMagicShort) return feedShort(sender, datagram, size);
  if (magic == kMagicLong) return feedFragment(sender, datagram, size);
  ++malformed_;
  return std::nullopt;
}

std::optional<WireMessage> Reassembler::feedShort(const SenderAddress& sender,
                                                  const std::uint8_t* datagram, std::size_t size) {
  const std::uint8_t* body = datagram + kShortHeader;
  const auto length = channelLength(body, size - kShortHeader);
  if (!length) {
    ++malformed_;
    return std::nullopt;
  }
  WireMessage message;
  message.sender = sender;
  message.seqno = be32(datagram + 4);
  message.channel.assign(reinterpret_cast<const char*>(body), *length);
  message.payload.assign(body + *length + 1, datagram + size);
  return message;
}

std::optional<WireMessage> Reassembler::feedFragment(const SenderAddress& sender,
                                                     const std::uint8_t* datagram,
                                                     std::size_t size) {
  if (size < kLongHeader) {
    ++malformed_;
    return std::nullopt;
  }
  Fragment f;
  f.seqno = be32(datagram + 4);
  f.total = be32(datagram + 8);
  f.offset = be32(datagram + 12);
  f.number = be16(datagram + 16);
  f.count = be16(datagram + 18);
  f.body = datagram + kLongHeader;
  f.body_size = size - kLongHeader;
  if (f.total > kMaxMessageBytes || f.count == 0 || f.number >= f.count) {
    ++malformed_;
    return std::nullopt;
  }
  if (f.number == 0) {
    // the first fragment carries the channel before its part of the payload
    const auto length = channelLength(f.body, f.body_size);
    if (!length) {
      ++malformed_;
      return std::nullopt;
    }
    f.channel.assign(reinterpret_cast<const char*>(f.body), *length);
    f.body += *length + 1;
    f.body_size -= *length + 1;
  }
  if (std::uint64_t{f.offset} + f.body_size > f.total) {
    ++malformed_;
    return std::nullopt;
  }
  Partial* part = partialFor(sender, f);
  if (part == nullptr || part->have[f.number]) return std::nullopt;  // over budget, or a repeat
  part->have[f.number] = true;
  --part->remaining;
  if (f.number == 0) part->channel = std::move(f.channel);
  std::memcpy(part->data.data() + f.offset, f.body, f.body_size);
  if (part->remaining > 0) return std::nullopt;
  WireMessage message;
  message.sender = sender;
  message.seqno = f.seqno;
  message.channel = std::move(part->channel);
  message.payload = std::move(part->data);
  partial_bytes_ -= f.total;
  partial_.erase(sender);
  return message;
}

Reassembler::Partial* Reassembler::partialFor(const SenderAddress& sender, const Fragment& f) {
  auto found = partial_.find(sender);
  if (found != partial_.end() &&
      (found->second.seqno != f.seqno || found->second.data.size() != f.total ||
       found->second.have.size() != f.count)) {
    // A newer message began: the old one lost a fragment (a sequence gap says so).
    ++abandoned_;
    partial_bytes_ -= found->second.data.size();
    partial_.erase(found);
    found = partial_.end();
  }
  if (found != partial_.end()) return &found->second;
  if (partial_bytes_ + f.total > kPartialBudgetBytes) {
    ++malformed_;
    return nullptr;
  }
  partial_bytes_ += f.total;
  Partial fresh;
  fresh.seqno = f.seqno;
  fresh.data.assign(f.total, 0);
  fresh.have.assign(f.count, false);
  fresh.remaining = f.count;
  return &partial_.emplace(sender, std::move(fresh)).first->second;
}

SenderRecord& SenderLedger::delivered(const WireMessage& message) {
  // A sender far behind its own last number is a new socket on a reused port (a process
  // that ended and another that began): it starts a record of its own.
  constexpr std::uint32_t kRestartDistance = 1u << 16;
  auto found = senders_.find(message.sender);
  if (found == senders_.end()) {
    SenderRecord fresh;
    fresh.address = message.sender;
    fresh.first_seqno = fresh.last_seqno = message.seqno;
    found = senders_.emplace(message.sender, std::move(fresh)).first;
  } else {
    SenderRecord& record = found->second;
    const std::uint32_t skipped = message.seqno - record.last_seqno - 1;  // modulo 2^32
    if (skipped < (1u << 31)) {
      record.lost += skipped;
      record.last_seqno = message.seqno;
    } else if (record.last_seqno - message.seqno >= kRestartDistance) {
      SenderRecord fresh;
      fresh.address = message.sender;
      fresh.first_seqno = fresh.last_seqno = message.seqno;
      record = std::move(fresh);
    } else {
      ++record.out_of_order;
    }
  }
  SenderRecord& record = found->second;
  ++record.messages;
  record.bytes += static_cast<std::int64_t>(message.payload.size());
  auto channel = record.channels.find(message.channel);
  if (channel != record.channels.end()) {
    ++channel->second;
  } else if (record.channels.size() < kMaxChannelsPerSender) {
    record.channels.emplace(message.channel, 1);
  } else {
    ++record.channels[kOtherChannels];
  }
  return record;
}

SenderRecord* SenderLedger::find(const SenderAddress& address) {
  const auto found = senders_.find(address);
  return found == senders_.end() ? nullptr : &found->second;
}

std::int64_t SenderLedger::messages() const {
  std::int64_t sum = 0;
  for (const auto& [address, record] : senders_) sum += record.messages;
  return sum;
}

std::int64_t SenderLedger::lost() const {
  std::int64_t sum = 0;
  for (const auto& [address, record] : senders_) sum += record.lost;
  return sum;
}

}  // namespace navbench::recorder
