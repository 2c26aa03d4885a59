#include "tools/fit_capsules/capsule_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

#include "planner/geometry/segment_distance.hpp"

namespace cosmik::fit {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

struct Circle {
  Vector2d c = Vector2d::Zero();
  double r = 0.0;
  [[nodiscard]] bool holds(const Vector2d& p) const { return (p - c).norm() <= r * (1.0 + 1e-12) + 1e-15; }
};

Circle circleOf(const Vector2d& a, const Vector2d& b) { return {0.5 * (a + b), 0.5 * (a - b).norm()}; }

Circle circleOf(const Vector2d& a, const Vector2d& b, const Vector2d& c) {
  const Vector2d ab = b - a, ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  if (std::abs(d) < 1e-18) {  // collinear: the widest pair
    Circle best = circleOf(a, b);
    for (const Circle& k : {circleOf(a, c), circleOf(b, c)})
      if (k.r > best.r) best = k;
    return best;
  }
  const Vector2d o(ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm(),
                   ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm());
  const Vector2d centre = a + o / d;
  return {centre, (centre - a).norm()};
}

/// Smallest circle around the points (Welzl's algorithm, iterative, on a shuffled copy).
Circle enclosingCircle(std::vector<Vector2d> p) {
  std::mt19937 rng(1);
  std::shuffle(p.begin(), p.end(), rng);
  Circle c{p.front(), 0.0};
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (c.holds(p[i])) continue;
    c = {p[i], 0.0};
    for (std::size_t j = 0; j < i; ++j) {
      if (c.holds(p[j])) continue;
      c = circleOf(p[i], p[j]);
      for (std::size_t k = 0; k < j; ++k)
        if (!c.holds(p[k])) c = circleOf(p[i], p[j], p[k]);
    }
  }
  return c;
}

void basisAcross(const Vector3d& d, Vector3d& u, Vector3d& v) {
  u = (std::abs(d.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY()).cross(d).normalized();
  v = d.cross(u);
}

struct Fit {
  geometry::Capsule capsule;
  double volume = std::numeric_limits<double>::infinity();
};

/// The best capsule whose axis runs along unit `d`.
Fit fitAlong(const Vector3d& d, const std::vector<Vector3d>& pts) {
  Vector3d u, v;
  basisAcross(d, u, v);
  std::vector<Vector2d> across(pts.size());
  std::vector<double> along(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    across[i] = {pts[i].dot(u), pts[i].dot(v)};
    along[i] = pts[i].dot(d);
  }
  const Circle circle = enclosingCircle(across);
  const Vector3d centre = circle.c.x() * u + circle.c.y() * v;
  std::vector<double> rho(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) rho[i] = (across[i] - circle.c).norm();
  Fit best;
  const double r0 = std::max(circle.r, 1e-6);
  for (int k = 0; k <= 80; ++k) {
    const double r = r0 * (1.0 + 0.02 * k);
    double s0 = std::numeric_limits<double>::infinity(), s1 = -s0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double h = std::sqrt(std::max(0.0, r * r - rho[i] * rho[i]));
      s0 = std::min(s0, along[i] + h);
      s1 = std::max(s1, along[i] - h);
    }
    if (s0 > s1) s0 = s1 = 0.5 * (s0 + s1);  // a sphere holds them all
    const geometry::Capsule c{centre + s0 * d, centre + s1 * d, r};
    const double volume = capsuleVolume(c);
    if (volume < best.volume) best = {c, volume};
  }
  return best;
}

std::vector<Vector3d> fibonacciDirections(int n) {
  std::vector<Vector3d> dirs;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    dirs.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return dirs;
}

}  // namespace

double capsuleVolume(const geometry::Capsule& c) {
  return std::numbers::pi * c.radius * c.radius * ((c.p1 - c.p0).norm() + 4.0 / 3.0 * c.radius);
}

double worstOutside(const geometry::Capsule& c, const std::vector<Vector3d>& points) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const Vector3d& p : points) {
    const double t = geometry::closestParameterPointSegment(p, c.p0, c.p1);
    worst = std::max(worst, (p - (c.p0 + t * (c.p1 - c.p0))).norm() - c.radius);
  }
  return worst;
}

std::vector<Vector3d> supportPoints(const std::vector<Vector3d>& points, int directions) {
  std::vector<bool> picked(points.size(), false);
  for (const Vector3d& d : fibonacciDirections(directions)) {
    std::size_t arg = 0;
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < points.size(); ++i)
      if (const double s = points[i].dot(d); s > best) {
        best = s;
        arg = i;
      }
    picked[arg] = true;
  }
  std::vector<Vector3d> out;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (picked[i] && std::none_of(out.begin(), out.end(), [&](const Vector3d& q) { return q == points[i]; }))
      out.push_back(points[i]);
  return out;
}

geometry::Capsule fitCapsule(const std::vector<Vector3d>& points) {
  const std::vector<Vector3d> pts = supportPoints(points, 2000);
  // Start from the principal axes and the coordinate axes, refine the three best by local search.
  Vector3d mean = Vector3d::Zero();
  for (const Vector3d& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vector3d& p : pts) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  std::vector<std::pair<double, Vector3d>> starts;
  for (int k = 0; k < 3; ++k) {
    for (const Vector3d& d : {Vector3d(eig.eigenvectors().col(k)), Vector3d(Vector3d::Unit(k))})
      starts.emplace_back(fitAlong(d, pts).volume, d);
  }
  std::sort(starts.begin(), starts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Fit best;
  for (std::size_t s = 0; s < 3; ++s) {
    Vector3d d = starts[s].second;
    Fit here = fitAlong(d, pts);
    for (double step = 0.2; step > 1e-4;) {
      Vector3d u, v;
      basisAcross(d, u, v);
      bool improved = false;
      for (int k = 0; k < 8; ++k) {
        const double phi = 2.0 * std::numbers::pi * k / 8.0;
        const Vector3d trial = (d + step * (std::cos(phi) * u + std::sin(phi) * v)).normalized();
        const Fit f = fitAlong(trial, pts);
        if (f.volume < here.volume) {
          here = f;
          d = trial;
          improved = true;
        }
      }
      if (!improved) step *= 0.5;
    }
    if (here.volume < best.volume) best = here;
  }
  // Round to 0.1 mm (ends) and up to 0.5 mm (radius), then grow until every input point is inside.
  geometry::Capsule c = best.capsule;
  for (Vector3d* p : {&c.p0, &c.p1}) *p = (*p * 1e4).array().round().matrix() / 1e4;
  c.radius = std::ceil(c.radius * 2e3) / 2e3;
  while (worstOutside(c, points) > 0.0) c.radius += 5e-4;
  return c;
}

}  // namespace cosmik::fit
