#pragma once

#include <optional>
#include <string_view>

namespace httplib {
class Server;
}

namespace vertiplan::service {

struct ServiceContext;

// Installs every route of the v1 HTTP API, the health endpoints, /metrics,
// the problem+json error and exception handlers and request logging.
// Handlers only decode, validate, queue and read the job store: no solve
// runs on an httplib thread.
void InstallHttpRoutes(httplib::Server& server, ServiceContext& ctx);

// Seconds asked for by a Prefer header ("respond-async, wait=5"), if any.
std::optional<double> ParsePreferWait(std::string_view prefer);

}  // namespace vertiplan::service
