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

// Fast-Two-Sum: a + b = s + e exactly, for |a| >= |b|.
inline void fast_two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  e = b - (s - a);
}

// Nonoverlapping expansions in fixed buffers: components in increasing magnitude, zeros left out
// (Shewchuk's Scale-Expansion and Linear-Expansion-Sum, with zero elimination; both rely on
// round-to-nearest arithmetic). `h` holds 2n and m + n components respectively.
int scale_expansion(const double* e, int n, double b, double* h) {
  if (n == 0 || b == 0) return 0;
  int k = 0;
  double q, low;
  two_product(e[0], b, q, low);
  if (low != 0) h[k++] = low;
  for (int i = 1; i < n; ++i) {
    double high, product_low, sum, err;
    two_product(e[i], b, high, product_low);
    two_sum(q, product_low, sum, err);
    if (err != 0) h[k++] = err;
    fast_two_sum(high, sum, q, err);
    if (err != 0) h[k++] = err;
  }
  if (q != 0) h[k++] = q;
  return k;
}

int expansion_sum(const double* e, int m, const double* f, int n, double* h) {
  if (m + n < 2) {
    if (m == 1) h[0] = e[0];
    if (n == 1) h[0] = f[0];
    return m + n;
  }
  int i = 0, j = 0;  // e and f merged by magnitude as they are read
  auto next = [&] { return j == n || (i < m && std::fabs(e[i]) < std::fabs(f[j])) ? e[i++] : f[j++]; };
  const double g0 = next();
  double q, q_low;
  fast_two_sum(next(), g0, q, q_low);
  int k = 0;
  while (i < m || j < n) {
    double r, err;
    fast_two_sum(next(), q_low, r, err);
    if (err != 0) h[k++] = err;
    two_sum(q, r, q, q_low);
  }
  if (q_low != 0) h[k++] = q_low;
  if (q != 0) h[k++] = q;
  return k;
}

// The difference a - b exactly, in at most two components.
int difference(double a, double b, double* h) {
  double s, e;
  two_sum(a, -b, s, e);
  int k = 0;
  if (e != 0) h[k++] = e;
  if (s != 0) h[k++] = s;
  return k;
}

// e * f for an expansion f of at most two components (a difference): at most 4n components, for
// n <= 64.
int product(const double* e, int n, const double* f, int m, double* h) {
  if (m < 2) return m == 0 ? 0 : scale_expansion(e, n, f[0], h);
  double low[128], high[128];
  const int nl = scale_expansion(e, n, f[0], low);
  const int nh = scale_expansion(e, n, f[1], high);
  return expansion_sum(low, nl, high, nh, h);
}

// An expansion of at most two components, as the differences of coordinates are.
struct Difference {
  double c[2];
  int n;
};

// p * q - r * s exactly, at most 16 components.
int minor(const Difference& p, const Difference& q, const Difference& r, const Difference& s, double* h) {
  double pq[8], rs[8];
  const int npq = product(p.c, p.n, q.c, q.n, pq);
  const int nrs = product(r.c, r.n, s.c, s.n, rs);
  for (int i = 0; i < nrs; ++i) rs[i] = -rs[i];
  return expansion_sum(pq, npq, rs, nrs, h);
}

// (dx^2 + dy^2) * m exactly, for a minor m: at most 512 components.
int lifted(const Difference& dx, const Difference& dy, const double* m, int n, double* h) {
  double once[64], x[256], y[256];
  const int nx = product(once, product(m, n, dx.c, dx.n, once), dx.c, dx.n, x);
  const int ny = product(once, product(m, n, dy.c, dy.n, once), dy.c, dy.n, y);
  return expansion_sum(x, nx, y, ny, h);
}

// The exact sign of the incircle determinant, with expansions in fixed buffers. Differences of
// nearby coordinates are exact doubles (one component), and the expansions stay short then.
int exact_incircle(const Point& a, const Point& b, const Point& c, const Point& d) {
  Difference adx, ady, bdx, bdy, cdx, cdy;
  adx.n = difference(a.x, d.x, adx.c);
  ady.n = difference(a.y, d.y, ady.c);
  bdx.n = difference(b.x, d.x, bdx.c);
  bdy.n = difference(b.y, d.y, bdy.c);
  cdx.n = difference(c.x, d.x, cdx.c);
  cdy.n = difference(c.y, d.y, cdy.c);
  double bc[16], ca[16], ab[16];
  const int nbc = minor(bdx, cdy, bdy, cdx, bc);
  const int nca = minor(cdx, ady, cdy, adx, ca);
  const int nab = minor(adx, bdy, ady, bdx, ab);
  double terms[3][512], partial[1024], det[1536];
  const int na = lifted(adx, ady, bc, nbc, terms[0]);
  const int nb = lifted(bdx, bdy, ca, nca, terms[1]);
  const int nc = lifted(cdx, cdy, ab, nab, terms[2]);
  const int n = expansion_sum(partial, expansion_sum(terms[0], na, terms[1], nb, partial), terms[2], nc, det);
  return n == 0 ? 0 : (det[n - 1] > 0) - (det[n - 1] < 0);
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
