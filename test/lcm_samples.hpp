#pragma once
// One deterministic sample of every bus type, filled field by field in declaration order
// by a counter rule that test/integration/test_lcmtypes_roundtrip.py re-derives from the
// generated Python's field lists. A field missed or misordered here fails that test.

#include <cstdint>
#include <string>
#include <vector>

namespace navbench::test {

struct EncodedSample {
  std::string type_name;  // e.g. "vision_frame_t"
  std::int64_t fingerprint;
  std::vector<std::uint8_t> bytes;
};

std::vector<EncodedSample> allSamples();

}  // namespace navbench::test
