#include "connect2d/io/geojson.hpp"

#include "connect2d/io/curve_roles.hpp"

namespace connect2d::io {
namespace {

nlohmann::json position(const Point& p) {
  return nlohmann::json::array({p.x, p.y});
}

}  // namespace

nlohmann::json to_geojson(const std::vector<Point>& points, const Result& result) {
  const std::vector<CurveRole> roles = curve_roles(points, result.curves);
  nlohmann::json features = nlohmann::json::array();
  for (std::size_t c = 0; c < result.curves.size(); ++c) {
    const Curve& curve = result.curves[c];
    nlohmann::json line = nlohmann::json::array();
    line.get_ref<nlohmann::json::array_t&>().reserve(curve.indices.size() + 1);
    for (Index i : curve.indices) line.push_back(position(points[i]));
    nlohmann::json geometry;
    if (roles[c] == CurveRole::open) {
      geometry = {{"type", "LineString"}, {"coordinates", std::move(line)}};
    } else {
      if (!curve.indices.empty()) line.push_back(position(points[curve.indices.front()]));
      geometry = {{"type", "Polygon"}, {"coordinates", nlohmann::json::array({std::move(line)})}};
    }
    features.push_back({
        {"type", "Feature"},
        {"geometry", std::move(geometry)},
        {"properties", {{"indices", curve.indices}, {"role", to_string(roles[c])}}},
    });
  }
  if (!result.uncovered.empty()) {
    nlohmann::json coordinates = nlohmann::json::array();
    for (Index i : result.uncovered) coordinates.push_back(position(points[i]));
    features.push_back({
        {"type", "Feature"},
        {"geometry", {{"type", "MultiPoint"}, {"coordinates", std::move(coordinates)}}},
        {"properties", {{"role", "uncovered"}, {"indices", result.uncovered}}},
    });
  }
  return {{"type", "FeatureCollection"}, {"features", std::move(features)}};
}

}  // namespace connect2d::io
