// Writes one sample of every bus type to an LCM log, channel = type name, for the
// cross-language round-trip test (test/integration/test_lcmtypes_roundtrip.py); or prints
// the lines of test/lcm_fingerprints.inc. The options go through the nodes' parser, so that
// --help prints help and a stray word is refused (it once became a log named "--help").

#include <exception>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "lcm_samples.hpp"
#include "navbench/node/args.hpp"

namespace {

void printFingerprints() {
  for (const auto& sample : navbench::test::allSamples()) {
    std::cout << "{\"" << sample.type_name << "\", " << sample.fingerprint << "LL},\n";
  }
}

int writeSamples(const std::string& path) {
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
  navbench::node::Args args("navbench-write-samples",
                            "one sample of every bus type, into an LCM log (--out) or as the "
                            "lines of test/lcm_fingerprints.inc (--fingerprints)");
  args.option("out", "", "the LCM log to write (channel = type name)");
  args.flag("fingerprints", "print the fingerprint lines, for a deliberate contract change");
  try {
    if (!args.parse(argc, argv)) return 0;
    const bool fingerprints = args.on("fingerprints");
    if (fingerprints == !args.str("out").empty()) {
      throw std::invalid_argument("give exactly one of --out FILE and --fingerprints");
    }
    if (fingerprints) {
      printFingerprints();
      return 0;
    }
    return writeSamples(args.str("out"));
  } catch (const std::exception& error) {
    std::cerr << "navbench-write-samples: " << error.what() << "\n";
    return 2;
  }
}
