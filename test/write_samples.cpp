// navbench-write-samples: writes one sample of every bus type to an LCM log, channel = type
// name, for the cross-language round-trip test (test/integration/test_lcmtypes_roundtrip.py),
// or prints the pinned fingerprints (test/lcm_fingerprints.inc). A test tool: `--help` says
// so, and no argument that starts with '-' is ever taken for a file name.

#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "lcm_samples.hpp"

namespace {

constexpr const char* kUsage =
    "usage: navbench-write-samples OUT.lcmlog | --fingerprints | --help\n"
    "A test tool of the bus contract (docs/lcm_channels.md, \"Compatibility\"):\n"
    "  OUT.lcmlog      write one sample of every nbmsg type to a new LCM log, channel = type\n"
    "                  name (test/integration/test_lcmtypes_roundtrip.py reads it)\n"
    "  --fingerprints  print every type's fingerprint in the form of test/lcm_fingerprints.inc\n"
    "  --help          this text\n";

int writeLog(const std::string& path) {
  lcm::LogFile log(path, "w");
  if (!log.good()) {
    std::cerr << "navbench-write-samples: cannot write " << path << "\n";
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

}  // namespace

int main(int argc, char** argv) {
  const std::string arg = argc == 2 ? argv[1] : "";
  if (arg == "--help" || arg == "-h") {
    std::cout << kUsage;
    return 0;
  }
  if (arg == "--fingerprints") {
    // The lines of test/lcm_fingerprints.inc, for a deliberate contract change.
    for (const auto& sample : navbench::test::allSamples()) {
      std::cout << "{\"" << sample.type_name << "\", " << sample.fingerprint << "LL},\n";
    }
    return 0;
  }
  if (argc != 2 || arg.empty() || arg[0] == '-') {
    if (argc == 2) std::cerr << "navbench-write-samples: unknown option '" << arg << "'\n";
    std::cerr << kUsage;
    return 2;
  }
  return writeLog(arg);
}
