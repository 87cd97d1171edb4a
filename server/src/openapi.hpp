// The OpenAPI 3.0 description served at /openapi.json.
#pragma once

#include <nlohmann/json.hpp>

#include "connect2d/server/config.hpp"

namespace connect2d::server {

nlohmann::json openapi_document(const Config& config, const char* version);

}  // namespace connect2d::server
