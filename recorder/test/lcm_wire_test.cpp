#include "navbench/recorder/lcm_wire.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace rec = navbench::recorder;

namespace {

using Bytes = std::vector<std::uint8_t>;

void put32(Bytes& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}
void put16(Bytes& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

// What an LCM publisher sends for one message: one LC02 datagram when channel, NUL and
// payload fit in `fragment_bytes`, else LC03 fragments of at most `fragment_bytes` each,
// the channel in the first.
std::vector<Bytes> datagrams(std::uint32_t seqno, const std::string& channel, const Bytes& payload,
                             std::size_t fragment_bytes = 1400) {
  std::vector<Bytes> out;
  if (channel.size() + 1 + payload.size() <= fragment_bytes) {
    Bytes d;
    put32(d, 0x4c433032);
    put32(d, seqno);
    d.insert(d.end(), channel.begin(), channel.end());
    d.push_back(0);
    d.insert(d.end(), payload.begin(), payload.end());
    out.push_back(d);
    return out;
  }
  const std::size_t total = channel.size() + 1 + payload.size();
  const auto count = static_cast<std::uint16_t>((total + fragment_bytes - 1) / fragment_bytes);
  std::size_t offset = 0;
  for (std::uint16_t number = 0; number < count; ++number) {
    Bytes d;
    put32(d, 0x4c433033);
    put32(d, seqno);
    put32(d, static_cast<std::uint32_t>(payload.size()));
    put32(d, static_cast<std::uint32_t>(offset));
    put16(d, number);
    put16(d, count);
    std::size_t room = fragment_bytes;
    if (number == 0) {
      d.insert(d.end(), channel.begin(), channel.end());
      d.push_back(0);
      room -= channel.size() + 1;
    }
    const std::size_t take = std::min(room, payload.size() - offset);
    d.insert(d.end(), payload.begin() + static_cast<long>(offset),
             payload.begin() + static_cast<long>(offset + take));
    offset += take;
    out.push_back(d);
  }
  return out;
}

Bytes bytes(std::size_t n, std::uint8_t start = 0) {
  Bytes out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint8_t>(start + i * 7);
  return out;
}

const rec::SenderAddress kA{0x7f000001, 40000};
const rec::SenderAddress kB{0x7f000001, 40001};

}  // namespace

TEST(LcmWire, ShortDatagramIsOneMessage) {
  rec::Reassembler assembler;
  const auto d = datagrams(7, "SIM_TRUTH", bytes(30));
  ASSERT_EQ(d.size(), 1u);
  // Hand-checked header: "LC02", sequence number 7, then the channel and its NUL.
  EXPECT_EQ((Bytes{d[0].begin(), d[0].begin() + 8}), (Bytes{'L', 'C', '0', '2', 0, 0, 0, 7}));
  const auto message = assembler.feed(kA, d[0].data(), d[0].size());
  ASSERT_TRUE(message);
  EXPECT_EQ(message->channel, "SIM_TRUTH");
  EXPECT_EQ(message->seqno, 7u);
  EXPECT_EQ(message->payload, bytes(30));
  EXPECT_EQ(message->sender, kA);
}

TEST(LcmWire, FragmentsCompleteInAnyOrderAndOnlyOnce) {
  rec::Reassembler assembler;
  const Bytes payload = bytes(5000, 3);
  auto d = datagrams(1, "NAV_TELEMETRY", payload);
  ASSERT_EQ(d.size(), 4u);
  std::swap(d[0], d[2]);
  std::optional<rec::WireMessage> done;
  for (const auto& datagram : d) {
    EXPECT_FALSE(done);
    done = assembler.feed(kA, datagram.data(), datagram.size());
  }
  ASSERT_TRUE(done);
  EXPECT_EQ(done->channel, "NAV_TELEMETRY");
  EXPECT_EQ(done->payload, payload);
  // a repeated fragment of a finished message starts nothing that completes
  EXPECT_FALSE(assembler.feed(kA, d[1].data(), d[1].size()));
  EXPECT_EQ(assembler.malformed(), 0);
}

TEST(LcmWire, InterleavedSendersAreKeptApart) {
  rec::Reassembler assembler;
  const auto a = datagrams(0, "A", bytes(3000, 1));
  const auto b = datagrams(0, "B", bytes(3000, 2));
  int done = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (auto m = assembler.feed(kA, a[i].data(), a[i].size())) {
      EXPECT_EQ(m->payload, bytes(3000, 1));
      ++done;
    }
    if (auto m = assembler.feed(kB, b[i].data(), b[i].size())) {
      EXPECT_EQ(m->payload, bytes(3000, 2));
      ++done;
    }
  }
  EXPECT_EQ(done, 2);
}

TEST(LcmWire, ANewerMessageAbandonsAnIncompleteOne) {
  rec::Reassembler assembler;
  const auto first = datagrams(4, "X", bytes(3000));
  const auto second = datagrams(5, "X", bytes(3000, 9));
  assembler.feed(kA, first[0].data(), first[0].size());  // the rest of 4 is lost
  std::optional<rec::WireMessage> done;
  for (const auto& d : second) done = assembler.feed(kA, d.data(), d.size());
  ASSERT_TRUE(done);
  EXPECT_EQ(done->seqno, 5u);
  EXPECT_EQ(assembler.abandoned(), 1);
}

TEST(LcmWire, MalformedDatagramsAreCountedNotDelivered) {
  rec::Reassembler assembler;
  Bytes too_short{'L', 'C', '0'};
  Bytes bad_magic = datagrams(1, "X", bytes(4))[0];
  bad_magic[3] = '9';
  Bytes no_nul{'L', 'C', '0', '2', 0, 0, 0, 1};
  no_nul.insert(no_nul.end(), 100, 'a');
  Bytes fragment = datagrams(1, "X", bytes(3000))[1];
  fragment[13] = 0xff;  // offset far past the message size
  Bytes huge = datagrams(1, "X", bytes(3000))[0];
  huge[8] = 0x7f;  // a message size above LCM's 256 MB
  Bytes zero_count = datagrams(1, "X", bytes(3000))[0];
  zero_count[18] = zero_count[19] = 0;
  for (const Bytes* d : {&too_short, &bad_magic, &no_nul, &fragment, &huge, &zero_count}) {
    EXPECT_FALSE(assembler.feed(kA, d->data(), d->size()));
  }
  EXPECT_EQ(assembler.malformed(), 6);
}

TEST(LcmWire, ForgedFirstFragmentsCannotExhaustMemory) {
  rec::Reassembler assembler;
  // Each sender claims a 200 MB message: the second is over the budget.
  Bytes claim = datagrams(1, "X", bytes(3000))[0];
  claim[8] = 0x0c;  // 0x0c000bb8 bytes, about 201 MB
  EXPECT_FALSE(assembler.feed(kA, claim.data(), claim.size()));
  EXPECT_FALSE(assembler.feed(kB, claim.data(), claim.size()));
  EXPECT_EQ(assembler.malformed(), 1);
}

TEST(SenderLedger, GapsAreLostMessages) {
  rec::SenderLedger ledger;
  for (std::uint32_t seqno : {0u, 1u, 2u, 5u, 6u, 10u}) {
    ledger.delivered(rec::WireMessage{kA, seqno, "C", bytes(2)});
  }
  ledger.delivered(rec::WireMessage{kB, 100, "D", bytes(1)});
  const auto& a = ledger.senders().at(kA);
  EXPECT_EQ(a.messages, 6);
  EXPECT_EQ(a.lost, 2 + 3);
  EXPECT_EQ(a.first_seqno, 0u);
  EXPECT_EQ(a.last_seqno, 10u);
  EXPECT_EQ(a.bytes, 12);
  EXPECT_EQ(a.channels.at("C"), 6);
  EXPECT_EQ(ledger.senders().at(kB).lost, 0);
  EXPECT_EQ(ledger.lost(), 5);
  EXPECT_EQ(ledger.messages(), 7);
}

TEST(SenderLedger, SequenceNumbersWrapAround) {
  rec::SenderLedger ledger;
  for (std::uint32_t seqno : {0xfffffffeu, 0xffffffffu, 0u, 2u}) {
    ledger.delivered(rec::WireMessage{kA, seqno, "C", {}});
  }
  EXPECT_EQ(ledger.senders().at(kA).lost, 1);
  EXPECT_EQ(ledger.senders().at(kA).out_of_order, 0);
}

TEST(SenderLedger, ARepeatIsOutOfOrderAndAReusedPortIsANewSender) {
  rec::SenderLedger ledger;
  for (std::uint32_t seqno : {100000u, 100001u, 100001u, 99999u}) {
    ledger.delivered(rec::WireMessage{kA, seqno, "C", {}});
  }
  EXPECT_EQ(ledger.senders().at(kA).out_of_order, 2);
  EXPECT_EQ(ledger.senders().at(kA).lost, 0);
  ledger.find(kA)->participant = "old";
  ledger.delivered(rec::WireMessage{kA, 0, "C", {}});  // a new process on the same port
  const auto& fresh = ledger.senders().at(kA);
  EXPECT_EQ(fresh.messages, 1);
  EXPECT_EQ(fresh.first_seqno, 0u);
  EXPECT_EQ(fresh.participant, "");
}

TEST(SenderLedger, ChannelNamesPerSenderAreBounded) {
  rec::SenderLedger ledger;
  for (std::uint32_t i = 0; i < 200; ++i) {
    ledger.delivered(rec::WireMessage{kA, i, "C" + std::to_string(i), {}});
  }
  const auto& channels = ledger.senders().at(kA).channels;
  EXPECT_EQ(channels.size(), rec::SenderLedger::kMaxChannelsPerSender + 1);
  EXPECT_EQ(channels.at(rec::SenderLedger::kOtherChannels),
            200 - static_cast<long>(rec::SenderLedger::kMaxChannelsPerSender));
}

// Seeded property: senders publish messages of random sizes (some fragmented), datagrams
// are dropped at random; every message whose datagrams all arrive is delivered intact, and
// the ledger counts as lost exactly the messages that were not delivered, except a
// sender's trailing ones, which no later number reveals.
TEST(LcmWireProperty, LedgerCountsExactlyTheMessagesThatDidNotArrive) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    rec::Reassembler assembler;
    rec::SenderLedger ledger;
    const rec::SenderAddress senders[] = {kA, kB, {0x7f000001, 50000}};
    std::map<rec::SenderAddress, std::uint32_t> next_seqno;
    std::map<rec::SenderAddress, std::int64_t> undelivered, trailing;
    std::int64_t delivered = 0;
    for (int n = 0; n < 400; ++n) {
      const auto& sender = senders[rng() % 3];
      const std::uint32_t seqno = next_seqno[sender]++;
      const Bytes payload = bytes(rng() % 6000, static_cast<std::uint8_t>(rng()));
      bool arrived = false;
      for (const auto& d : datagrams(seqno, "CH", payload, 1000 + rng() % 1000)) {
        if (rng() % 20 == 0) continue;  // dropped
        if (auto m = assembler.feed(sender, d.data(), d.size())) {
          ASSERT_EQ(m->payload, payload);
          ASSERT_EQ(m->seqno, seqno);
          ledger.delivered(*m);
          arrived = true;
        }
      }
      if (arrived) {
        ++delivered;
        undelivered[sender] += trailing[sender];
        trailing[sender] = 0;
      } else if (ledger.find(sender) != nullptr) {
        ++trailing[sender];
      }
    }
    std::int64_t expected_lost = 0;
    for (const auto& [sender, count] : undelivered) expected_lost += count;
    EXPECT_EQ(ledger.messages(), delivered) << "seed " << seed;
    EXPECT_EQ(ledger.lost(), expected_lost) << "seed " << seed;
  }
}

TEST(UdpmUrl, PartsAndErrors) {
  const auto a = rec::parseUdpmUrl("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304");
  EXPECT_EQ(a.group, "239.255.76.67");
  EXPECT_EQ(a.port, 7667);
  EXPECT_EQ(a.recv_buf_bytes, 4194304);
  const auto b = rec::parseUdpmUrl("udpm://239.1.2.3:9000");
  EXPECT_EQ(b.group, "239.1.2.3");
  EXPECT_EQ(b.port, 9000);
  EXPECT_EQ(b.recv_buf_bytes, 0);
  EXPECT_EQ(rec::parseUdpmUrl("").port, 7667);
  EXPECT_THROW(rec::parseUdpmUrl("tcpq://localhost:7700"), std::invalid_argument);
  EXPECT_THROW(rec::parseUdpmUrl("udpm://239.1.2.3:99999"), std::invalid_argument);
  EXPECT_THROW(rec::parseUdpmUrl("udpm://239.1.2.3:12ab"), std::invalid_argument);
}
