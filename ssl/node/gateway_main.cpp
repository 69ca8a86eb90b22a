// navbench-ssl-gateway: navbench speaks the league's protocols (docs/ssl_protocols.md).
//   --serve   navbench-sim (run with --realtime) as an SSL simulator for a team AI
//   --client  navbench's planners on an external SSL simulator or a real field
// Every address, port and limit is a parameter (--print-defaults, --params, --set).

#include <iostream>
#include <stdexcept>

#include "modes.hpp"
#include "navbench/node/args.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/param_options.hpp"

namespace node = navbench::node;
namespace gw = navbench::ssl::gateway;

int main(int argc, char** argv) {
  node::Args args("navbench-ssl-gateway",
                  "Bridges navbench's LCM bus and the SSL league's protobuf/UDP protocols.\n"
                  "--serve: navbench-sim as an SSL simulator (vision out, robot and simulator\n"
                  "control in); --client: navbench on an external SSL simulator (vision and\n"
                  "game controller in, robot and simulator control out).");
  args.flag("serve", "navbench-sim as an SSL simulator");
  args.flag("client", "navbench on an external SSL simulator or field");
  args.option("lcm-url", "", "LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  args.option("name", "ssl-gateway", "participant name in PROCESS_STATUS");
  args.option("duration-s", "0", "stop after this many seconds of wall time (0: on a signal)");
  args.option("summary-json", "", "write counters and processing times to this file at the end");
  node::declareParamOptions(args, "gateway");
  try {
    if (!args.parse(argc, argv)) return 0;
    gw::Options options;
    navbench::params::read(options.config, node::paramTree(args));
    if (node::printDefaultsRequested(args)) {
      std::cout << navbench::params::defaultsYaml(options.config);
      return 0;
    }
    if (args.on("serve") == args.on("client")) {
      throw std::invalid_argument("give exactly one of --serve and --client");
    }
    options.config_hash = navbench::params::configHash(options.config);
    options.name = args.str("name");
    options.lcm_url = args.str("lcm-url");
    options.duration_s = args.num("duration-s");
    options.summary_json = args.str("summary-json");
    node::installStopSignals();
    return args.on("serve") ? gw::runServe(options) : gw::runClient(options);
  } catch (const std::exception& error) {
    std::cerr << "navbench-ssl-gateway: error: " << error.what() << std::endl;
    return 1;
  }
}
