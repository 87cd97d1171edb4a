// The bodies and query strings of the requests, as the server's OpenAPI document describes them.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "connect2d/reconstruct.hpp"
#include "connect2d/sampling/sampling.hpp"

namespace connect2d::client::detail {

// {"points": [[x, y], ...], "options": {"mode", "delaunay", "stages", "times"}}. Coordinates are
// written in their shortest form that reads back as the same double, so the server reconstructs
// exactly the points given. Throws std::invalid_argument for options the API cannot carry.
std::string points_request(const std::vector<Point>& points, const Options& options, bool with_times);

// "mode=components&seed=...&..." for POST /v1/reconstruct/image: every sampling option but
// max_pixels, defaults left out where the server's default is the same.
std::string image_query(const sampling::SamplingOptions& sampling, Mode mode, bool with_times, bool with_stages = false);

// The media type of an encoded image, from its first bytes.
std::string image_media_type(std::string_view encoded);

}  // namespace connect2d::client::detail
