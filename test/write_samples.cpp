// Writes one sample of every bus type to an LCM log, channel = type name, for the
// cross-language round-trip test (test/integration/test_lcmtypes_roundtrip.py).

#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "lcm_samples.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: navbench-write-samples OUT.lcmlog | --fingerprints\n";
    return 1;
  }
  if (std::string(argv[1]) == "--fingerprints") {
    // The lines of test/lcm_fingerprints.inc, for a deliberate contract change.
    for (const auto& sample : navbench::test::allSamples()) {
      std::cout << "{\"" << sample.type_name << "\", " << sample.fingerprint << "LL},\n";
    }
    return 0;
  }
  lcm::LogFile log(argv[1], "w");
  if (!log.good()) {
    std::cerr << "navbench-write-samples: cannot write " << argv[1] << "\n";
    return 1;
  }
  std::int64_t utime = 0;
  for (auto& sample : navbench::test::allSamples()) {
    lcm::LogEvent event{};
    event.timestamp = ++utime;
    event.channel = sample.type_name;
    event.datalen = static_cast<int32_t>(sample.bytes.size());
    event.data = sample.bytes.data();
    if (log.writeEvent(&event) != 0) {
      std::cerr << "navbench-write-samples: write failed\n";
      return 1;
    }
  }
  return 0;
}
