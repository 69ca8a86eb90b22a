// navbench-ssl-log: converts between navbench's LCM run logs and the league's SSL log files
// (docs/ssl_protocols.md, "Log files"). Both directions stream: one record in memory.
//   navbench-ssl-log --to ssl RUN.lcmlog OUT.log[.gz] [--index]
//   navbench-ssl-log --to lcm GAME.log[.gz] OUT.lcmlog

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <vector>

#include "log_convert.hpp"
#include "navbench/node/args.hpp"
#include "navbench/node/param_options.hpp"

namespace node = navbench::node;
namespace convert = navbench::ssl::convert;

namespace {

// Args takes options only: the two file names are taken out first. An argument is a file
// name unless it is an option or the value of one.
std::vector<std::string> takePositionals(int argc, char** argv, std::vector<char*>& rest) {
  static const std::set<std::string> with_value = {"--to", "--params", "--set", "--summary-json"};
  std::vector<std::string> files;
  rest.push_back(argv[0]);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind('-', 0) != 0) {
      files.push_back(arg);
      continue;
    }
    rest.push_back(argv[i]);
    if (with_value.count(arg) && i + 1 < argc) rest.push_back(argv[++i]);
  }
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  node::Args args("navbench-ssl-log",
                  "Converts a navbench LCM run log to an SSL log file (--to ssl) or an SSL log\n"
                  "file to an LCM log (--to lcm).\n"
                  "usage: navbench-ssl-log --to ssl|lcm INPUT OUTPUT [options]");
  args.option("to", "", "ssl or lcm (required)");
  args.flag("index", "--to ssl: end the SSL log with the index (not for .gz files)");
  args.flag("force", "overwrite OUTPUT if it exists");
  args.option("summary-json", "", "write what was written and any warning to this file");
  node::declareParamOptions(args, "converter");
  std::vector<char*> rest;
  const std::vector<std::string> files = takePositionals(argc, argv, rest);
  try {
    if (!args.parse(static_cast<int>(rest.size()), rest.data())) return 0;
    navbench::ssl::LogConvertConfig config;
    navbench::params::read(config, node::paramTree(args));
    if (node::printDefaultsRequested(args)) {
      std::cout << navbench::params::defaultsYaml(config);
      return 0;
    }
    const std::string to = args.str("to");
    if (to != "ssl" && to != "lcm") throw std::invalid_argument("--to must be ssl or lcm");
    if (files.size() != 2)
      throw std::invalid_argument("give INPUT and OUTPUT (got " + std::to_string(files.size()) +
                                  " files)");
    if (!args.on("force") && std::ifstream(files[1]).good()) {
      throw std::invalid_argument(files[1] + " exists; pass --force to overwrite it");
    }
    node::BadInputReport report("navbench-ssl-log");
    const convert::Outcome outcome =
        to == "ssl" ? convert::toSsl(files[0], files[1], config, args.on("index"), report)
                    : convert::toLcm(files[0], files[1], config, report);
    std::cerr << "navbench-ssl-log: " << files[0] << " -> " << files[1] << ":";
    for (const auto& [kind, n] : outcome.written) std::cerr << " " << kind << " " << n;
    std::cerr << std::endl << report.summary();
    if (!outcome.warning.empty())
      std::cerr << "navbench-ssl-log: warning: " << outcome.warning << std::endl;
    if (!args.str("summary-json").empty()) {
      nlohmann::json summary = {{"written", outcome.written},
                                {"rejected", report.counts()},
                                {"warning", outcome.warning}};
      std::ofstream(args.str("summary-json")) << summary.dump(2) << "\n";
    }
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "navbench-ssl-log: error: " << error.what() << std::endl;
    return 1;
  }
}
