// The bus contract: every type round-trips through its own encoder, and every
// fingerprint is pinned. A changed fingerprint makes old logs undecodable, so changing a
// pinned value here must be a deliberate decision (docs/lcm_channels.md, "Compatibility").

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "lcm_samples.hpp"

namespace navbench::test {
namespace {

const std::map<std::string, std::int64_t>& pinnedFingerprints() {
  static const std::map<std::string, std::int64_t> pinned = {
#include "lcm_fingerprints.inc"
  };
  return pinned;
}

TEST(LcmTypes, EveryTypeHasAPinnedFingerprint) {
  const auto samples = allSamples();
  EXPECT_EQ(samples.size(), pinnedFingerprints().size());
  for (const auto& sample : samples) {
    const auto it = pinnedFingerprints().find(sample.type_name);
    ASSERT_NE(it, pinnedFingerprints().end()) << "no pinned fingerprint for " << sample.type_name;
    EXPECT_EQ(sample.fingerprint, it->second)
        << sample.type_name << " changed its fingerprint: old logs will not decode";
  }
}

TEST(LcmTypes, EncodedSamplesStartWithTheirFingerprint) {
  for (const auto& sample : allSamples()) {
    ASSERT_GE(sample.bytes.size(), 8u) << sample.type_name;
    std::uint64_t head = 0;
    for (int i = 0; i < 8; ++i) head = (head << 8) | sample.bytes[static_cast<std::size_t>(i)];
    EXPECT_EQ(static_cast<std::int64_t>(head), sample.fingerprint) << sample.type_name;
  }
}

}  // namespace
}  // namespace navbench::test
