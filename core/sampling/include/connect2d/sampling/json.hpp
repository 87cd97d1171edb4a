// The JSON form of an image reconstruction, as POST /v1/reconstruct/image returns it.
#pragma once

#include <string_view>

#include <nlohmann/json.hpp>

#include "connect2d/sampling/sampling.hpp"

namespace connect2d::sampling {

// io::to_json(points, result, with_stages) (curves index "points" and carry their role and
// parent), plus
//   "image": {"width", "height", "channels", "bit_depth", "format" (when decoded from bytes)},
//   "points": [[x, y], ...] (pixel coordinates, x right, y down, pixel centres at integers),
//   "spacing": the sample spacing used, in pixels,
//   "mode": the reconstruction mode the points were connected in ("components", "curves", ...),
//   "sampling": {"method", "threshold", "source": "alpha" | "gray", "boundaries", "smoothing" and
//                "specks" (silhouette) or "canny": [low, high] (edges),
//                "times_ms": {"decode", "mask", "sample"}}.
// Without `with_times` both "times_ms" members are left out (see io::to_json).
nlohmann::json to_json(const ImageReconstruction& reconstruction, bool with_stages = false, bool with_times = true);

// The inverse of to_json: the ImageReconstruction an image answer describes (io::result_from_json
// for the curves, whose indices must be below the number of "points"). "image", "points" and
// "spacing" are required, "mode" (components when missing), "sampling" and its members optional.
// Fields to_json leaves out (the format of a decoded frame, the silhouette's fields for edges,
// "canny" for a silhouette, the times) are left
// at their defaults, so to_json(reconstruction_from_json(d), false, with_times) == d. Throws
// io::ParseError naming `source_name` and the field.
ImageReconstruction reconstruction_from_json(const nlohmann::json& document, std::string_view source_name = "result");

// {"error": {"code": "<ImageErrorCode name>", "message": "..."}}, the shape of io::error_to_json.
nlohmann::json error_to_json(const ImageError& error);

}  // namespace connect2d::sampling
