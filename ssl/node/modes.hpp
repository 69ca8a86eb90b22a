#pragma once
// The two modes of navbench-ssl-gateway (docs/ssl_protocols.md).

#include "gateway_node.hpp"

namespace navbench::ssl::gateway {

/// --serve: navbench-sim as an SSL simulator (serve_mode.cpp).
int runServe(const Options& options);
/// --client: navbench on an external SSL simulator (client_mode.cpp).
int runClient(const Options& options);

}  // namespace navbench::ssl::gateway
