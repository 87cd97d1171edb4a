#include "connect2d/predicates.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace connect2d {
namespace {

// Error-free transformations: a + b = s + e and a * b = p + e exactly.
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  e = (a - av) + (b - bv);
}

inline void two_product(double a, double b, double& p, double& e) {
  p = a * b;
  e = std::fma(a, b, -p);
}

// Adds `b` to the nonoverlapping expansion `e` of length `n` in place (Shewchuk's Grow-Expansion).
// The expansion keeps its components in increasing magnitude; the result has length n + 1.
inline int grow_expansion(double* e, int n, double b) {
  double q = b;
  for (int i = 0; i < n; ++i) {
    double s, err;
    two_sum(q, e[i], s, err);
    e[i] = err;
    q = s;
  }
  e[n] = q;
  return n + 1;
}

int exact_orient2d(const Point& a, const Point& b, const Point& c) {
  // det = ax*by - ax*cy - ay*bx + ay*cx + bx*cy - by*cx, each product split into two exact terms.
  const std::array<std::array<double, 3>, 6> terms{{
      {a.x, b.y, 1.0}, {a.x, c.y, -1.0}, {a.y, b.x, -1.0},
      {a.y, c.x, 1.0}, {b.x, c.y, 1.0},  {b.y, c.x, -1.0},
  }};
  std::array<double, 12> e{};
  int n = 0;
  for (const auto& t : terms) {
    double p, err;
    two_product(t[0] * t[2], t[1], p, err);
    n = grow_expansion(e.data(), n, err);
    n = grow_expansion(e.data(), n, p);
  }
  // Components may be zero; the sign of the expansion is that of its most significant nonzero one.
  for (int i = n - 1; i >= 0; --i) {
    if (e[static_cast<std::size_t>(i)] > 0) return 1;
    if (e[static_cast<std::size_t>(i)] < 0) return -1;
  }
  return 0;
}

// Arbitrary-precision values as nonoverlapping expansions (Shewchuk), components in increasing
// magnitude. Only the few operations the exact incircle needs, without the speed tricks: the fast
// filter in incircle() decides nearly every call.
using Expansion = std::vector<double>;

Expansion difference(double a, double b) {
  double s, e;
  two_sum(a, -b, s, e);
  return {e, s};
}

Expansion sum(const Expansion& e, const Expansion& f) {
  Expansion out(e);
  out.resize(e.size() + f.size());
  int n = static_cast<int>(e.size());
  for (double c : f) n = grow_expansion(out.data(), n, c);
  // Drop zero components so that products stay small.
  out.erase(std::remove(out.begin(), out.end(), 0.0), out.end());
  return out;
}

Expansion scale(const Expansion& e, double b) {
  Expansion out;
  for (double c : e) {
    double p, err;
    two_product(c, b, p, err);
    out = sum(out, {err, p});
  }
  return out;
}

Expansion product(const Expansion& e, const Expansion& f) {
  Expansion out;
  for (double c : f) out = sum(out, scale(e, c));
  return out;
}

Expansion negated(Expansion e) {
  for (double& c : e) c = -c;
  return e;
}

int sign_of(const Expansion& e) {
  for (auto it = e.rbegin(); it != e.rend(); ++it) {
    if (*it > 0) return 1;
    if (*it < 0) return -1;
  }
  return 0;
}

int exact_incircle(const Point& a, const Point& b, const Point& c, const Point& d) {
  const Expansion adx = difference(a.x, d.x), ady = difference(a.y, d.y);
  const Expansion bdx = difference(b.x, d.x), bdy = difference(b.y, d.y);
  const Expansion cdx = difference(c.x, d.x), cdy = difference(c.y, d.y);
  const Expansion alift = sum(product(adx, adx), product(ady, ady));
  const Expansion blift = sum(product(bdx, bdx), product(bdy, bdy));
  const Expansion clift = sum(product(cdx, cdx), product(cdy, cdy));
  const Expansion bc = sum(product(bdx, cdy), negated(product(bdy, cdx)));
  const Expansion ca = sum(product(cdx, ady), negated(product(cdy, adx)));
  const Expansion ab = sum(product(adx, bdy), negated(product(ady, bdx)));
  return sign_of(sum(sum(product(alift, bc), product(blift, ca)), product(clift, ab)));
}

}  // namespace

int incircle(const Point& a, const Point& b, const Point& c, const Point& d) {
  const double adx = a.x - d.x, ady = a.y - d.y;
  const double bdx = b.x - d.x, bdy = b.y - d.y;
  const double cdx = c.x - d.x, cdy = c.y - d.y;
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double alift = adx * adx + ady * ady;
  const double blift = bdx * bdx + bdy * bdy;
  const double clift = cdx * cdx + cdy * cdy;
  const double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * alift +
                           (std::fabs(cdxady) + std::fabs(adxcdy)) * blift +
                           (std::fabs(adxbdy) + std::fabs(bdxady)) * clift;
  // Shewchuk's bound for the first stage: (10 + 96 eps) eps permanent.
  constexpr double eps = std::numeric_limits<double>::epsilon() * 0.5;
  constexpr double bound = (10.0 + 96.0 * eps) * eps;
  if (det > bound * permanent) return 1;
  if (-det > bound * permanent) return -1;
  return exact_incircle(a, b, c, d);
}

int orient2d(const Point& a, const Point& b, const Point& c) {
  const double detleft = (a.x - c.x) * (b.y - c.y);
  const double detright = (a.y - c.y) * (b.x - c.x);
  const double det = detleft - detright;
  // Shewchuk's bound for the first stage: (3 + 16 eps) eps |detleft| + |detright|.
  constexpr double eps = std::numeric_limits<double>::epsilon() * 0.5;
  constexpr double bound = (3.0 + 16.0 * eps) * eps;
  const double errbound = bound * (std::fabs(detleft) + std::fabs(detright));
  if (det > errbound) return 1;
  if (-det > errbound) return -1;
  return exact_orient2d(a, b, c);
}

namespace {
bool on_segment(const Point& p, const Point& q, const Point& r) {
  // r is collinear with pq; is it within the bounding box of pq?
  return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
         r.y <= std::max(p.y, q.y);
}
}  // namespace

bool segments_intersect(const Point& p, const Point& q, const Point& r, const Point& s) {
  const int o1 = orient2d(p, q, r);
  const int o2 = orient2d(p, q, s);
  const int o3 = orient2d(r, s, p);
  const int o4 = orient2d(r, s, q);
  if (o1 != o2 && o3 != o4 && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return true;
  if (o1 == 0 && on_segment(p, q, r)) return true;
  if (o2 == 0 && on_segment(p, q, s)) return true;
  if (o3 == 0 && on_segment(r, s, p)) return true;
  if (o4 == 0 && on_segment(r, s, q)) return true;
  return o1 * o2 < 0 && o3 * o4 < 0;
}

int rescale_exponent(const std::vector<Point>& points) {
  double largest = 0;
  for (const Point& p : points) {
    for (double c : {p.x, p.y}) {
      if (std::isfinite(c)) largest = std::max(largest, std::fabs(c));
    }
  }
  if (largest == 0 || (largest >= 0x1p-400 && largest <= 0x1p400)) return 0;
  int exponent = 0;
  std::frexp(largest, &exponent);
  return exponent;
}

std::vector<Point> scaled(const std::vector<Point>& points, int exponent) {
  std::vector<Point> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    out[i] = {std::ldexp(points[i].x, -exponent), std::ldexp(points[i].y, -exponent)};
  }
  return out;
}

}  // namespace connect2d
