#include "connect2d/io/geojson.hpp"

#include <algorithm>
#include <optional>

#include "connect2d/io/curve_roles.hpp"

namespace connect2d::io {
namespace {

nlohmann::json position(const Point& p) {
  return nlohmann::json::array({p.x, p.y});
}

nlohmann::json positions(const std::vector<Point>& points, const std::vector<Index>& indices, bool repeat_first) {
  nlohmann::json out = nlohmann::json::array();
  out.get_ref<nlohmann::json::array_t&>().reserve(indices.size() + 1);
  for (Index i : indices) out.push_back(position(points[i]));
  if (repeat_first && !indices.empty()) out.push_back(position(points[indices.front()]));
  return out;
}

// RFC 7946 asks for two or more positions in a LineString, so a one-point stroke is a Point; a
// curve with no points (never produced by reconstruct(), but a parsed result may hold one) has no
// location, which a Feature says with a null geometry.
nlohmann::json open_geometry(const std::vector<Point>& points, const std::vector<Index>& indices) {
  if (indices.empty()) return nullptr;
  if (indices.size() == 1) return {{"type", "Point"}, {"coordinates", position(points[indices.front()])}};
  return {{"type", "LineString"}, {"coordinates", positions(points, indices, false)}};
}

double signed_area2(const std::vector<Point>& points, const std::vector<Index>& ring) {
  double sum = 0;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Point& p = points[ring[j]];
    const Point& q = points[ring[i]];
    sum += (p.x - q.x) * (p.y + q.y);
  }
  return sum;
}

// The ring in the winding RFC 7946 asks for, measured in the coordinates as written: an exterior
// counter-clockwise (positive area), a hole clockwise. reconstruct() already orients its curves so;
// a parsed result need not be.
std::vector<Index> wound(const std::vector<Point>& points, std::vector<Index> ring, bool exterior) {
  if (ring.size() >= 3 && (signed_area2(points, ring) > 0) != exterior) std::reverse(ring.begin(), ring.end());
  return ring;
}

}  // namespace

nlohmann::json to_geojson(const std::vector<Point>& input, const Result& result) {
  // With fitted positions (Options::denoise) the geometry goes through them.
  const std::vector<Point>& points = result.fitted.size() == input.size() ? result.fitted : input;
  const std::vector<CurveRole> roles = curve_roles(points, result.curves);
  const std::vector<std::optional<std::uint32_t>> parent = enclosing_curves(points, result.curves);
  std::vector<std::vector<std::uint32_t>> holes(result.curves.size());
  for (std::size_t c = 0; c < result.curves.size(); ++c) {
    if (roles[c] == CurveRole::hole) holes[*parent[c]].push_back(static_cast<std::uint32_t>(c));
  }
  nlohmann::json features = nlohmann::json::array();
  for (std::size_t c = 0; c < result.curves.size(); ++c) {
    const Curve& curve = result.curves[c];
    if (roles[c] == CurveRole::hole) continue;  // an inner ring of the Polygon of the curve around it
    if (roles[c] == CurveRole::open) {
      features.push_back({{"type", "Feature"},
                          {"geometry", open_geometry(points, curve.indices)},
                          {"properties", {{"role", "open"}, {"curve", c}, {"indices", curve.indices}, {"closed", false}}}});
      continue;
    }
    const std::vector<Index> exterior = wound(points, curve.indices, true);
    nlohmann::json rings = nlohmann::json::array({positions(points, exterior, true)});
    nlohmann::json hole_properties = nlohmann::json::array();
    for (std::uint32_t h : holes[c]) {
      const std::vector<Index> inner = wound(points, result.curves[h].indices, false);
      rings.push_back(positions(points, inner, true));
      hole_properties.push_back({{"curve", h}, {"indices", inner}});
    }
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", std::move(rings)}}},
                        {"properties",
                         {{"role", "outer"},
                          {"curve", c},
                          {"indices", exterior},
                          {"holes", std::move(hole_properties)},
                          {"parent", parent[c] ? nlohmann::json(*parent[c]) : nlohmann::json(nullptr)}}}});
  }
  // Points on no curve: one MultiPoint for the uncovered ones, one for the outliers.
  for (const auto& [role, indices] : {std::pair<const char*, const std::vector<Index>*>{"uncovered", &result.uncovered},
                                      {"outliers", &result.outliers}}) {
    if (indices->empty()) continue;
    features.push_back({
        {"type", "Feature"},
        {"geometry", {{"type", "MultiPoint"}, {"coordinates", positions(points, *indices, false)}}},
        {"properties", {{"role", role}, {"indices", *indices}}},
    });
  }
  return {{"type", "FeatureCollection"}, {"features", std::move(features)}};
}

}  // namespace connect2d::io
