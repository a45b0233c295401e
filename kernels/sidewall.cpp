#include "kernels/sidewall.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace scm::kernels {
namespace {

constexpr double kUnset = -std::numeric_limits<double>::infinity();
constexpr double kUntouched = -1.0;  // a node no face stood against: no displacement kept

// Soil height at (x, y), bilinear over the window's nodes, clamped to the window.
double heightAt(const Window& w, const std::vector<double>& h, double inv, double x, double y) {
  auto cell = [](double f, int n, int& i, double& t) {
    if (n < 2) {
      i = 0, t = 0.0;
      return;
    }
    const double g = std::clamp(f, 0.0, double(n - 1));
    i = std::min(int(g), n - 2);
    t = g - i;
  };
  int i, j;
  double tx, ty;
  cell((x - w.x0) * inv, w.nx, i, tx);
  cell((y - w.y0) * inv, w.ny, j, ty);
  const int i1 = std::min(i + 1, w.nx - 1), j1 = std::min(j + 1, w.ny - 1);
  const double a = h[w.index(i, j)] * (1 - tx) + h[w.index(i1, j)] * tx;
  const double b = h[w.index(i, j1)] * (1 - tx) + h[w.index(i1, j1)] * tx;
  return a * (1 - ty) + b * ty;
}

}  // namespace

SidewallSoil sidewallSoil(double c, double phi, double unitWeight, double shearK) {
  SidewallSoil s;
  s.c = c;
  s.unitWeight = unitWeight;
  s.shearK = shearK;
  const double xc = std::numbers::pi / 4 - phi / 2;  // the failure plane's angle Xc
  const double cotX = 1.0 / std::tan(xc);
  s.d1 = cotX + std::tan(xc + phi);
  s.d2 = cotX + cotX * cotX * std::tan(phi);  // cot^2 Xc / cot phi
  return s;
}

SidewallResult sidewallForces(const std::vector<SidewallFace>& faces, const Window& win, const std::vector<double>& h,
                              const SidewallSoil& soil, const BodyMotion& motion, double dt, SidewallState& state,
                              SidewallScratch& s) {
  SidewallResult out;
  const std::size_t n = win.size();
  s.faces.clear();
  s.touched.clear();
  s.normals.clear();
  s.along.clear();
  if (n == 0 || faces.empty()) {
    state.win = win;
    state.j.assign(n, kUntouched);
    return out;
  }
  s.rate.assign(n, kUnset);
  const double d = win.d, inv = 1.0 / d;
  auto pressure = [&](double depth) { return soil.d1 * (soil.c + soil.d2 * soil.unitWeight * depth); };  // [Pa]

  // Pass 1: each face's submerged part, its fully mobilised pressure's resultant and first
  // moment, and the node of soil it pushes.
  for (const SidewallFace& f : faces) {
    Eigen::Vector2d nh(f.n.x(), f.n.y());
    const double len = nh.norm();
    if (!(len > 0)) continue;
    nh /= len;
    double depth[3];
    for (int k = 0; k < 3; ++k)
      depth[k] = heightAt(win, h, inv, f.p[k].x() + d * nh.x(), f.p[k].y() + d * nh.y()) - f.p[k].z();
    if (depth[0] <= 0 && depth[1] <= 0 && depth[2] <= 0) continue;
    // The part below the soil beside it (depth > 0): a triangle or a quadrilateral.
    Eigen::Vector3d q[4];
    double z[4];
    int m = 0;
    for (int k = 0; k < 3; ++k) {
      const int l = (k + 1) % 3;
      if (depth[k] > 0) q[m] = f.p[k], z[m++] = depth[k];
      if ((depth[k] > 0) != (depth[l] > 0)) {
        const double t = depth[k] / (depth[k] - depth[l]);
        q[m] = f.p[k] + t * (f.p[l] - f.p[k]), z[m++] = 0.0;
      }
    }
    double force = 0.0, area = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int k = 1; k + 1 < m; ++k) {  // a fan of triangles; depth and pressure are linear on each
      const Eigen::Vector3d& a = q[0];
      const Eigen::Vector3d& b = q[k];
      const Eigen::Vector3d& c = q[k + 1];
      const double A = 0.5 * (b - a).cross(c - a).norm();
      const double pa = pressure(z[0]), pb = pressure(z[k]), pc = pressure(z[k + 1]);
      area += A;
      force += A * (pa + pb + pc) / 3.0;
      // Integral of p x over a triangle with p linear: A/12 (sum p_i x_i + (sum p_i)(sum x_i)).
      moment += A / 12.0 * (pa * a + pb * b + pc * c + (pa + pb + pc) * (a + b + c));
    }
    if (!(force > 0)) continue;
    const Eigen::Vector3d centre = moment / force;  // where the pressure acts
    const Eigen::Vector3d v = motion.velocity + motion.omega.cross(centre - motion.reference);
    const double vn = v.dot(f.n);  // [m/s] into the soil
    auto nearest = [&](double x, double y) {
      const int li = std::clamp(int(std::floor((x - win.x0) * inv + 0.5)), 0, win.nx - 1);
      const int lj = std::clamp(int(std::floor((y - win.y0) * inv + 0.5)), 0, win.ny - 1);
      return std::uint32_t(win.index(li, lj));
    };
    const std::uint32_t node = nearest(centre.x() + d * nh.x(), centre.y() + d * nh.y());
    if (s.rate[node] == kUnset) {
      s.touched.push_back(node);
      s.normals.push_back(nh);
      // Where the face travels along itself: the reference point's velocity, not the face's
      // own, so that a rolling wheel's side wall travels with its axle (its disc turns in its
      // own plane, the wall's shape stays). Zero when it does not travel along itself.
      Eigen::Vector2d vt(motion.velocity.x(), motion.velocity.y());
      vt -= vt.dot(nh) * nh;
      s.along.push_back(vt.norm() > 1e-12 ? Eigen::Vector2d(vt.normalized()) : Eigen::Vector2d::Zero());
    }
    s.rate[node] = std::max(s.rate[node], vn);
    s.faces.push_back({node, force, moment, f.n});
    out.area += area;
    ++out.faces;
  }

  // Pass 2: each pushed node's displacement, carried over from the last step's window, and the
  // mobilised forces. The soil a face pushes moves with it: a face that has advanced to the next
  // row of nodes finds that row untouched and takes the displacement of the row it stood
  // against before; otherwise j would restart every cell of advance and the force would depend
  // on the grid. Never from downstream along the face: that would hand the soil the face has
  // passed to the fresh soil at its leading edge, and j would grow without end. A node with no
  // such neighbour is fresh soil: j from 0.
  SidewallState& next = s.next;
  next.win = win;
  next.j.assign(n, kUntouched);
  const Window& last = state.win;
  const bool carried = state.j.size() == last.size();
  auto previous = [&](std::uint32_t node) {
    const std::int64_t a = win.i0 + win.li(node) - last.i0, b = win.j0 + win.lj(node) - last.j0;
    return carried && a >= 0 && b >= 0 && a < last.nx && b < last.ny ? state.j[last.index(int(a), int(b))] : kUntouched;
  };
  for (std::size_t t = 0; t < s.touched.size(); ++t) {
    const std::uint32_t node = s.touched[t];
    double j = previous(node);
    if (j == kUntouched) {
      // Of the neighbours behind the node (toward the face) and not downstream of it along the
      // face (where the soil the face has passed lies), the touched one nearest to one cell
      // straight back along -n.
      const Eigen::Vector2d& nh = s.normals[t];
      const Eigen::Vector2d& along = s.along[t];
      const int li = win.li(node), lj = win.lj(node);
      double best = 1e300;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const Eigen::Vector2d o(di, dj);
          if (!(o.dot(nh) < -1e-12) || o.dot(along) < -1e-12) continue;
          const int a = li + di, b = lj + dj;
          if (a < 0 || b < 0 || a >= win.nx || b >= win.ny) continue;
          const double jn = previous(std::uint32_t(win.index(a, b)));
          const double miss = (o + nh).squaredNorm();
          if (jn != kUntouched && miss < best) best = miss, j = jn;
        }
    }
    next.j[node] = std::max(0.0, std::max(j, 0.0) + s.rate[node] * dt);
    s.rate[node] = 1.0 - std::exp(-next.j[node] / soil.shearK);  // from here on: the node's mobilisation
  }
  for (const SidewallScratch::Face& f : s.faces) {
    const double mobilised = s.rate[f.node];
    if (!(mobilised > 0)) continue;
    // The soil pushes back along -n: force -n F, moment (x_p - reference) x (-n F).
    const Eigen::Vector3d F = -mobilised * f.force * f.n;
    out.total.force += F;
    out.total.moment += (mobilised * f.moment - mobilised * f.force * motion.reference).cross(-f.n);
  }
  std::swap(state, next);
  return out;
}

}  // namespace scm::kernels
