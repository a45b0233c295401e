#include "kernels/vertical_response.hpp"

#include "kernels/bekker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scm::kernels {
namespace {

constexpr double kSeries = 0.1;  // |x| below this: (1 + x)^n by its series to x^3 (error < 1e-4 n^4), not pow

double ramp(double s, double w, double dz) { return std::clamp(0.5 + (s - dz) / w, 0.0, 1.0); }

// (1 + x)^n, x > -1.
double powOnePlus(double x, double n) {
  if (std::abs(x) < kSeries) return 1.0 + x * n * (1.0 + x * (n - 1.0) / 2.0 * (1.0 + x * (n - 2.0) / 3.0));
  return std::pow(1.0 + x, n);
}

}  // namespace

double VerticalResponse::pressure(const Node& q, double dz) const {
  const double zeta = q.zeta - dz;
  if (!(zeta > 0.0)) return 0.0;
  if (q.p0 > 0.0) return q.p0 * powOnePlus(-dz / q.zeta, q.n);
  return bekkerPressure(q.modulus, zeta, q.n);  // eq (4) with gamma 1
}

void VerticalResponse::build(const FootprintField& f, const std::vector<double>& pressure,
                             const VerticalResponseInput& in, double reach) {
  nodes_.clear();
  covered_.clear();
  moment_[0] = moment_[1] = moment_[2] = 0.0;
  coveredDown_ = std::numeric_limits<double>::infinity();
  zetaMin_ = std::numeric_limits<double>::infinity();
  stiffness0_ = pressureStiffness0_ = 0.0;
  const Window& w = f.win;
  const std::size_t n = w.size();
  cell_ = w.d * w.d;
  n_ = in.exponent;
  modulus_ = in.modulus;
  perNode_ = in.nodeExponent && in.nodeModulus;
  mixedN_ = false;
  if (n == 0) return;
  if (perNode_) {
    // One exponent over the window (one soil, or soils alike in n): the series holds.
    n_ = in.nodeExponent[0];
    for (std::size_t k = 1; k < n && !mixedN_; ++k) mixedN_ = in.nodeExponent[k] != n_;
  }
  constexpr double kMiss = -std::numeric_limits<double>::infinity();
  s_.resize(n);
  // The penetration at dz = 0 per node (the body's surface moved along with its twist). The
  // surface point's velocity is linear in the node's position: v = velocity + omega x (x - ref).
  const double ox = in.omega.x(), oy = in.omega.y(), oz = in.omega.z();
  for (int lj = 0; lj < w.ny; ++lj) {
    const double ry = w.y(lj) - in.reference.y();
    for (int li = 0; li < w.nx; ++li) {
      const std::size_t k = w.index(li, lj);
      const double zb = f.zb[k];
      if (!std::isfinite(zb)) {
        s_[k] = kMiss;
        continue;
      }
      const double rx = w.x(li) - in.reference.x(), rz = zb - in.reference.z();
      const double vx = in.velocity.x() + oy * rz - oz * ry;
      const double vy = in.velocity.y() + oz * rx - ox * rz;
      const double vz = in.velocity.z() + ox * ry - oy * rx;
      const double nx = f.normal[k].x(), ny = f.normal[k].y(), nz = std::max(std::abs(f.normal[k].z()), in.cosThetaMax);
      // The surface over the node moves by dt (v_z - v_h . grad zb), grad zb = -nu_h / nu_z.
      const double sk = f.h[k] - zb + in.dt * ((vx * nx + vy * ny) / nz - vz);
      s_[k] = std::isfinite(sk) ? sk : kMiss;  // a non-finite height or normal: left out, not spread
    }
  }
  for (int lj = 0; lj < w.ny; ++lj)
    for (int li = 0; li < w.nx; ++li) {
      const std::size_t k = w.index(li, lj);
      const double s = s_[k];
      if (s == kMiss) continue;
      const double sl = li > 0 ? s_[k - 1] : kMiss, sr = li + 1 < w.nx ? s_[k + 1] : kMiss;
      const double sd = lj > 0 ? s_[k - std::size_t(w.nx)] : kMiss, su = lj + 1 < w.ny ? s_[k + std::size_t(w.nx)] : kMiss;
      // Clear of the body for any move within reach, and so are its neighbours: the
      // penetration field stays negative all around the cell, which no move within reach covers.
      if (std::max(std::max(s, sl), std::max(std::max(sr, sd), su)) <= -reach) continue;
      // The penetration's change across the cell: central differences where both neighbours
      // were hit, one-sided where one was.
      auto across = [s](double a, double b) {
        if (a != kMiss && b != kMiss) return 0.5 * std::abs(b - a);
        if (a != kMiss) return std::abs(s - a);
        if (b != kMiss) return std::abs(b - s);
        return 0.0;
      };
      const double width = std::max(across(sl, sr) + across(sd, su), 1e-12);
      if (s + 0.5 * width <= -reach) continue;  // clear of the body for any move within reach
      Node q;
      q.s = s;
      q.w = width;
      q.zeta = f.h0[k] - f.h[k] + s;  // h0 - (the surface's next height)
      q.p0 = 0.0;
      q.n = perNode_ ? in.nodeExponent[k] : n_;
      q.modulus = perNode_ ? in.nodeModulus[k] : modulus_;
      const double frac = ramp(q.s, q.w, 0.0);
      // p0 is wanted where the cell is covered at dz = 0 (for the change from there and the
      // stiffness); elsewhere the pressure comes from c at the dz asked about.
      if (q.zeta > 0.0 && frac > 0.0) {
        const double now = f.h0[k] - f.zcell[k];  // the sinkage this step's pressure was found at
        if (f.label[k] >= 0 && pressure[k] > 0.0 && now > 0.0)
          q.p0 = pressure[k] * powOnePlus((q.zeta - now) / now, q.n);
        else
          q.p0 = q.modulus * std::pow(q.zeta, q.n);
      }
      if (q.s - 0.5 * q.w >= 0.0 && q.p0 > 0.0) {
        covered_.push_back(q);
        const double inv = 1.0 / q.zeta;
        moment_[0] += q.p0 * inv;
        moment_[1] += q.p0 * inv * inv;
        moment_[2] += q.p0 * inv * inv * inv;
        coveredDown_ = std::min(coveredDown_, q.s - 0.5 * q.w);
        zetaMin_ = std::min(zetaMin_, q.zeta);
      } else {
        nodes_.push_back(q);
      }
      if (frac > 0.0 && frac < 1.0) stiffness0_ += cell_ * q.p0 / q.w;
      if (q.zeta > 0.0) pressureStiffness0_ += cell_ * frac * q.n * q.p0 / q.zeta;
    }
  stiffness0_ += pressureStiffness0_;
}

double VerticalResponse::change(double dz, double* slope) const {
  double sum = 0.0, dsum = 0.0;
  auto add = [&](const Node& q) {
    const double f0 = ramp(q.s, q.w, 0.0), f1 = ramp(q.s, q.w, dz);
    if (f0 == 0.0 && f1 == 0.0) return;
    const double p1 = pressure(q, dz);
    sum += f1 * p1 - f0 * q.p0;
    if (slope) {
      const double zeta = q.zeta - dz;
      double d = zeta > 0.0 ? -f1 * q.n * p1 / zeta : 0.0;
      if (f1 > 0.0 && f1 < 1.0) d -= p1 / q.w;
      dsum += d;
    }
  };
  for (const Node& q : nodes_) add(q);
  if (!mixedN_ && dz <= coveredDown_ && std::abs(dz) < kSeries * zetaMin_) {
    // p0 ((1 + x)^n - 1) with x = -dz / zeta, summed by the series' moments.
    const double n = n_, c1 = n, c2 = n * (n - 1.0) / 2.0, c3 = n * (n - 1.0) * (n - 2.0) / 6.0;
    sum += -dz * c1 * moment_[0] + dz * dz * c2 * moment_[1] - dz * dz * dz * c3 * moment_[2];
    dsum += -c1 * moment_[0] + 2.0 * dz * c2 * moment_[1] - 3.0 * dz * dz * c3 * moment_[2];
  } else {
    for (const Node& q : covered_) add(q);
  }
  if (slope) *slope = cell_ * dsum;
  return cell_ * sum;
}

}  // namespace scm::kernels
