// subcell, traced (docs/equations.md §3, design card): the footprint's contour located exactly instead
// of sampled. The body is piecewise planar and the soil bilinear between the nodes, so the
// region where the body is below the soil, {zb(x, y) < h(x, y)}, is bounded by two kinds
// of curve: zero lines, where the lowest triangle's plane crosses the soil (a chord in each
// piece triangle x soil cell), and silhouettes, mesh edges where the lowest surface folds
// away (a probe's rim, a wheel's side). Starting from a node edge whose ends the node rays
// classify differently, the contour is followed from piece to piece through the mesh's
// edge adjacency, without rays; each closed loop is then rasterised into the nodes' dual
// cells exactly (signed coverage and first moments per cell, as font rasterisers do), so
// the area a_i of every cell and the contour length inside it come from the same polygon.
// Checks: one ray at the middle of every 8th chord (it must meet the chord's triangle) and
// one just outside every 4th silhouette run (it must not meet the body below the soil), cast
// in packets after the trace; every node edge must be crossed an odd number of times by the
// loops exactly when its nodes differ. Anything else returns false, and the caller uses
// the sampled lattice (footprint_subcell.cpp) for that body and step.
#include <tbb/blocked_range.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/footprint.hpp"

namespace scm::kernels {
namespace {

using V2 = Eigen::Vector2d;

double cross(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }

// A triangle of the posed mesh in window coordinates (x, y from the window's node (0, 0)).
struct Posed {
  std::int32_t id = -1;
  V2 p[3];
  double z[3] = {0, 0, 0};
  double gx = 0.0, gy = 0.0;  // plane slope: z = z[0] + gx (x - x0) + gy (y - y0)
  double area2 = 0.0;         // signed twice-area of the projection (> 0: counter-clockwise)
  bool flat = true;           // the projection is degenerate (a vertical face)
  double zAt(const V2& q) const { return z[0] + gx * (q.x() - p[0].x()) + gy * (q.y() - p[0].y()); }
};

// Polygon edge tags: 0-2 the triangle's own edge k (vertex k to k+1), 10-13 the cell's
// sides x = lo, x = hi, y = lo, y = hi.
constexpr int kLeft = 10, kRight = 11, kBottom = 12, kTop = 13;
int opposite(int side) { return side == kLeft ? kRight : side == kRight ? kLeft : side == kBottom ? kTop : kBottom; }

constexpr int kMaxPoly = 10;
struct Piece {
  int n = 0;
  V2 q[kMaxPoly];
  int tag[kMaxPoly];
  double f[kMaxPoly];
  double bend = 0.0;  // the soil's twist / d^2 [1/m]: f along a segment e gains bend e_x e_y s (1 - s)
};

// Where f = zT - h crosses zero on the segment from p to p + e, with f(0) = fa, f(1) = fb of
// opposite signs: the plane minus the bilinear is fa + (fb - fa) s + bend e_x e_y s (1 - s)
// along it, exactly linear only along a grid axis or on untwisted soil. The one root in [0, 1].
double zeroOnSegment(double fa, double fb, const V2& e, double bend) {
  const double k = bend * e.x() * e.y();
  const double lin = fa / (fa - fb);
  if (!(std::abs(k) > 1e-12 * (std::abs(fa) + std::abs(fb)))) return lin;
  // k s^2 - (fb - fa + k) s - fa = 0, solved without cancellation.
  const double b = -(fb - fa + k), disc = b * b + 4.0 * k * fa;
  if (!(disc >= 0)) return lin;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  const double r1 = q / k, r2 = q != 0 ? -fa / q : r1;
  const bool in1 = r1 >= 0.0 && r1 <= 1.0, in2 = r2 >= 0.0 && r2 <= 1.0;
  return in1 && (!in2 || std::abs(r1 - lin) <= std::abs(r2 - lin)) ? r1 : in2 ? r2 : lin;
}

enum class Fail { None, Seed, Match, Window, Fan, Steps, Orientation, Verify, Parity, Coverage };

}  // namespace

struct TraceScratch::Impl {
  struct Point {
    V2 x;
    std::int32_t tri;  // triangle of the segment that ends here
  };
  struct Check {
    V2 x;
    std::int32_t tri;  // chord: the triangle the ray must meet; -1: silhouette, the ray must stay out
    double z;          // chord: the height expected there [m]
    double slope;      // chord: the triangle's steepest slope (a float ray's height error grows with it)
  };
  std::vector<Point> loop;
  std::vector<V2> traced;             // every loop's points, loop after loop
  std::vector<std::uint32_t> starts;  // where each loop begins in `traced`
  std::vector<Check> checks;
  std::vector<std::uint8_t> hpar, vpar, hseed, vseed;  // per node edge: crossings (mod 2), used as seed
  std::vector<double> part, cover, pmx, pmy, cmy, len;  // rasteriser accumulators per dual cell
  std::vector<std::int32_t> cellTri;
  std::vector<std::uint8_t> nodeNear;  // a loop passes within reach of the node
  std::vector<double> split;
  std::vector<std::uint32_t> partial;  // cells for a centroid ray
  std::vector<V2> centroid;
  // Triangles posed this call, by id: a triangle is looked at again and again (by the seed,
  // each fold test from either side, each cell its chord crosses), posed once. 132 bytes per
  // triangle of the mesh, allocated at the first trace; a table in the order of posing (8
  // bytes per triangle plus the contour's) was 5 % slower on the rover's footprint.
  std::vector<Posed> posed;
  std::vector<std::uint32_t> posedStamp;
  std::uint32_t stamp = 0;
};

TraceScratch::TraceScratch() : impl(std::make_unique<Impl>()) {}
TraceScratch::~TraceScratch() = default;
TraceScratch::TraceScratch(TraceScratch&&) noexcept = default;
TraceScratch& TraceScratch::operator=(TraceScratch&&) noexcept = default;

namespace {

class Tracer {
 public:
  Tracer(const RayCaster& rc, const RayFrame& frame, const SurfaceMesh& mesh, FootprintField& f, TraceScratch::Impl& s,
         double sagitta)
      : rc_(rc), frame_(frame), mesh_(mesh), f_(f), w_(f.win), s_(s), R_(frame.rotation.R) {
    d_ = w_.d;
    invD_ = 1.0 / d_;
    invD2_ = invD_ * invD_;
    tol_ = 1e-7 * d_;
    sagitta_ = sagitta * d_;
    maxSteps_ = 64 + 16 * std::int64_t(w_.size());
  }

  TraceReport run();

 private:
  const RayCaster& rc_;
  const RayFrame& frame_;
  const SurfaceMesh& mesh_;
  FootprintField& f_;
  const Window& w_;
  TraceScratch::Impl& s_;
  Eigen::Matrix3d R_;
  double d_, tol_;
  double sagitta_;  // the zero curve's largest departure from its chords [m]
  double invD_, invD2_;  // 1 / d, 1 / d^2: the hot paths multiply (cells are still found by dividing, exactly)
  std::int64_t steps_ = 0, maxSteps_;
  TraceReport report_;

  const Posed& pose(std::int32_t t) const {
    Posed& P = s_.posed[std::size_t(t)];
    if (s_.posedStamp[std::size_t(t)] == s_.stamp) return P;
    s_.posedStamp[std::size_t(t)] = s_.stamp;
    P.id = t;
    P.gx = P.gy = 0.0;
    const auto& tri = mesh_.triangles[std::size_t(t)];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d v = frame_.position + R_ * mesh_.vertices[tri[std::size_t(k)]];
      P.p[k] = V2(v.x() - w_.x0, v.y() - w_.y0);
      P.z[k] = v.z();
    }
    const V2 e1 = P.p[1] - P.p[0], e2 = P.p[2] - P.p[0];
    P.area2 = cross(e1, e2);
    P.flat = !(std::abs(P.area2) > 1e-12 * (e1.squaredNorm() + e2.squaredNorm()));
    if (!P.flat) {
      const double dz1 = P.z[1] - P.z[0], dz2 = P.z[2] - P.z[0];
      P.gx = (dz1 * e2.y() - dz2 * e1.y()) / P.area2;
      P.gy = (e1.x() * dz2 - e2.x() * dz1) / P.area2;
    }
    return P;
  }

  // The surface folds away across edge k of T (into N across its edge j): N's projection is
  // degenerate or lies on T's side of the edge. An open border counts as a fold.
  // N: n posed (left as is when n < 0), for the caller to go on with.
  bool fold(const Posed& T, int k, std::int32_t n, int j, Posed& N) const {
    if (n < 0) return true;
    N = pose(n);
    if (N.flat) return true;
    const V2 e0 = T.p[k], e = T.p[(k + 1) % 3] - e0;
    const double sT = cross(e, T.p[(k + 2) % 3] - e0), sN = cross(e, N.p[(j + 2) % 3] - e0);
    return sT * sN >= 0.0;
  }

  // Soil height, bilinear in primal cell (ci, cj) [m].
  double soil(int ci, int cj, const V2& q) const {
    const double u = q.x() * invD_ - ci, v = q.y() * invD_ - cj;
    const std::size_t n00 = w_.index(ci, cj);
    const double h00 = f_.h[n00], h10 = f_.h[n00 + 1];
    const double h01 = f_.h[n00 + std::size_t(w_.nx)], h11 = f_.h[n00 + std::size_t(w_.nx) + 1];
    return (1 - v) * ((1 - u) * h00 + u * h10) + v * ((1 - u) * h01 + u * h11);
  }
  double soilAnywhere(const V2& q) const {
    const int ci = std::clamp(int(std::floor(q.x() / d_)), 0, w_.nx - 2);
    const int cj = std::clamp(int(std::floor(q.y() / d_)), 0, w_.ny - 2);
    return soil(ci, cj, q);
  }
  // h00 - h10 - h01 + h11 of primal cell (ci, cj) [m]: the bilinear's uv coefficient.
  double twistAt(int ci, int cj) const {
    const std::size_t n00 = w_.index(ci, cj);
    return f_.h[n00] - f_.h[n00 + 1] - f_.h[n00 + std::size_t(w_.nx)] + f_.h[n00 + std::size_t(w_.nx) + 1];
  }
  bool cellOk(int ci, int cj) const { return ci >= 0 && cj >= 0 && ci <= w_.nx - 2 && cj <= w_.ny - 2; }

  // proj(T) clipped to primal cell (ci, cj), counter-clockwise, with f = zT - h at its vertices.
  Piece piece(const Posed& T, int ci, int cj) const {
    Piece a, b;
    if (T.area2 > 0) {
      for (int k = 0; k < 3; ++k) a.q[k] = T.p[k], a.tag[k] = k;
    } else {  // reversed: p0, p2, p1 with edges 2 (p2->p0 reversed), 1, 0
      a.q[0] = T.p[0], a.q[1] = T.p[2], a.q[2] = T.p[1];
      a.tag[0] = 2, a.tag[1] = 1, a.tag[2] = 0;
    }
    a.n = 3;
    const double lo[2] = {ci * d_, cj * d_}, hi[2] = {(ci + 1) * d_, (cj + 1) * d_};
    auto clip = [](const Piece& in, Piece& out, int axis, double bound, bool keepAbove, int tag) {
      out.n = 0;
      for (int i = 0; i < in.n; ++i) {
        const V2& S = in.q[i];
        const V2& E = in.q[i + 1 < in.n ? i + 1 : 0];
        const bool sIn = keepAbove ? S[axis] >= bound : S[axis] <= bound;
        const bool eIn = keepAbove ? E[axis] >= bound : E[axis] <= bound;
        auto cut = [&] {
          V2 I = S + (bound - S[axis]) / (E[axis] - S[axis]) * (E - S);
          I[axis] = bound;
          return I;
        };
        if (sIn) {
          if (out.n >= kMaxPoly) return;
          out.q[out.n] = S, out.tag[out.n++] = in.tag[i];
          if (!eIn && out.n < kMaxPoly) out.q[out.n] = cut(), out.tag[out.n++] = tag;
        } else if (eIn) {
          if (out.n >= kMaxPoly) return;
          out.q[out.n] = cut(), out.tag[out.n++] = in.tag[i];
        }
      }
    };
    // Clipped only against the bounds it crosses (a clip that keeps every vertex changes nothing).
    Piece* cur = &a;
    Piece* other = &b;
    auto clipIfCrossed = [&](int axis, double bound, bool keepAbove, int tag) {
      for (int i = 0; i < cur->n; ++i)
        if (keepAbove ? !(cur->q[i][axis] >= bound) : !(cur->q[i][axis] <= bound)) {
          clip(*cur, *other, axis, bound, keepAbove, tag);
          std::swap(cur, other);
          return;
        }
    };
    clipIfCrossed(0, lo[0], true, kLeft);
    clipIfCrossed(0, hi[0], false, kRight);
    clipIfCrossed(1, lo[1], true, kBottom);
    clipIfCrossed(1, hi[1], false, kTop);
    Piece& P = *cur;
    for (int k = 0; k < P.n; ++k) P.f[k] = T.zAt(P.q[k]) - soil(ci, cj, P.q[k]);
    P.bend = twistAt(ci, cj) * invD2_;
    return P;
  }

  static int next(const Piece& P, int k) { return k + 1 < P.n ? k + 1 : 0; }  // (no integer division: a hot path)
  static V2 transition(const Piece& P, int k, double* t = nullptr) {
    const int k1 = next(P, k);
    const double s = zeroOnSegment(P.f[k], P.f[k1], P.q[k1] - P.q[k], P.bend);
    if (t) *t = s;
    return P.q[k] + s * (P.q[k1] - P.q[k]);
  }
  static bool isEntry(const Piece& P, int k) { return P.f[k] < 0 && P.f[next(P, k)] >= 0; }
  static bool isExit(const Piece& P, int k) { return P.f[k] >= 0 && P.f[next(P, k)] < 0; }

  void append(const V2& x, std::int32_t tri) { s_.loop.push_back({x, tri}); }
  void refine(const Posed& T, int ci, int cj, const V2& a, const V2& b, int depth);
  // One chord in kChordCheck and one silhouette run in kEdgeCheck is checked: a part hidden
  // under the traced surface spans many of them (a grouser's flank, the rim between grousers).
  static constexpr int kChordCheck = 8, kEdgeCheck = 4;
  int chords_ = 0, edges_ = 0;
  void checkChord(const V2& a, const V2& b, const Posed& T) {
    if (chords_++ % kChordCheck != 0) return;
    // The chord's middle, nudged towards T's centroid: a chord along T's edge (a wheel's side
    // right above a row of nodes) would otherwise send the ray along the edge.
    const V2 c = (T.p[0] + T.p[1] + T.p[2]) / 3.0, mid = 0.5 * (a + b), to = c - mid;
    const double reach = to.norm();
    const V2 m = reach > 0 ? V2(mid + std::min(1e-4 * d_, 0.5 * reach) / reach * to) : mid;
    s_.checks.push_back({m, T.id, T.zAt(m), std::hypot(T.gx, T.gy)});
  }
  void checkSilhouette(const V2& a, const V2& b) {
    if (edges_++ % kEdgeCheck != 0) return;
    const V2 e = b - a;
    const double len = e.norm();
    if (!(len > tol_)) return;
    const V2 right(e.y() / len, -e.x() / len);
    s_.checks.push_back({0.5 * (a + b) + 1e-4 * d_ * right, -1, 0.0, 0.0});
  }

  // The contour state between pieces.
  struct State {
    bool silhouette = false;
    Posed T;
    int ci = 0, cj = 0;  // mode Z: the primal cell of the next piece
    int arrival = -1;    // mode Z: the tag of the edge it enters through
    int edge = 0;        // mode S: T's edge
    V2 x;                // where the contour is
  };
  Fail traceLoop(State st);
  Fail seed(std::size_t a, std::size_t b, State& st);
  Fail stepZ(State& st, const State& start, bool& closed);
  Fail stepS(State& st, const State& start, bool first, bool& closed);
  Fail rasterise();
  bool onContour(std::size_t node) const;
  bool onContour(const V2& x) const;
  template <class At, class Use>
  bool castAt(std::size_t n, At&& at, Use&& use);
  Fail verify();
  void centroids();
};

// Walks the node edge from inside node a to outside node b through the triangles under
// it until the body leaves the soil (a zero) or the surface folds away (a silhouette).
Fail Tracer::seed(std::size_t a, std::size_t b, State& st) {
  const V2 A(w_.li(a) * d_, w_.lj(a) * d_), B(w_.li(b) * d_, w_.lj(b) * d_);
  const V2 e = B - A;
  const double ha = f_.h[a], hb = f_.h[b];
  std::int32_t t = f_.prim[a];
  if (t < 0) return Fail::Seed;
  double t0 = 0.0;
  Posed T = pose(t), N;
  for (int guard = 0; guard < 256; ++guard) {
    if (T.flat) return Fail::Seed;
    // Leaving proj(T): the smallest t > t0 at which the segment crosses an edge outwards.
    double tExit = std::numeric_limits<double>::infinity();
    int kExit = -1;
    const double sign = T.area2 > 0 ? 1.0 : -1.0;
    for (int k = 0; k < 3; ++k) {
      const V2 p0 = T.p[k], ed = T.p[(k + 1) % 3] - p0;
      const double rate = sign * cross(ed, e);  // d/dt of the inside measure
      if (!(rate < 0)) continue;
      const double tk = -sign * cross(ed, A - p0) / rate;
      if (tk > t0 - 1e-12 && tk < tExit) tExit = tk, kExit = k;
    }
    if (kExit < 0) return Fail::Seed;
    // b right under T's edge (a wheel's side above a row of nodes): its ray may miss by a
    // rounding; the contour then passes through b.
    const double slack = 1e3 * tol_ / e.norm();
    if (tExit >= 1.0 && tExit < 1.0 + slack) tExit = 1.0;
    const double tEnd = std::min(tExit, 1.0);
    auto fAt = [&](double tt) { return T.zAt(A + tt * e) - (ha + tt * (hb - ha)); };  // h is linear on a node edge
    const double f0 = fAt(t0), f1 = fAt(tEnd);
    if (f1 >= 0) {
      const double tz = f0 >= 0 ? t0 : t0 + (tEnd - t0) * f0 / (f0 - f1);
      st.silhouette = false;
      st.T = T;
      st.x = A + tz * e;
      // The contour leaves with the inside on its left: towards the cell on the left of a -> b.
      const V2 left(-e.y(), e.x());
      const V2 probe = 0.5 * (A + B) + 0.5 * d_ * left.normalized();  // inside the cell beside a -> b
      st.ci = int(std::floor(probe.x() / d_));
      st.cj = int(std::floor(probe.y() / d_));
      if (!cellOk(st.ci, st.cj)) return Fail::Window;
      st.arrival = e.x() > 0 ? kBottom : e.x() < 0 ? kTop : e.y() > 0 ? kRight : kLeft;
      return Fail::None;
    }
    if (tExit > 1.0) return Fail::Seed;  // still under the soil at b: b's ray met another part
    const std::int32_t n = mesh_.neighbour[std::size_t(t)][std::size_t(kExit)];
    const int j = mesh_.neighbourEdge[std::size_t(t)][std::size_t(kExit)];
    if (!fold(T, kExit, n, j, N)) {
      t = n;
      T = N;
      t0 = tExit;
      continue;
    }
    st.silhouette = true;
    st.T = T;
    st.edge = kExit;
    st.x = A + tExit * e;
    return Fail::None;
  }
  return Fail::Seed;
}

// Mode Z: enter the piece (T, cell) at st.x, follow the chord to where it leaves the piece.
Fail Tracer::stepZ(State& st, const State& start, bool& closed) {
  const Piece P = piece(st.T, st.ci, st.cj);
  if (P.n < 3) return Fail::Match;
  int entry = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2 && entry < 0; ++pass)
    for (int k = 0; k < P.n; ++k) {
      if (!isEntry(P, k) || (pass == 0 && P.tag[k] != st.arrival)) continue;
      const double dist = (transition(P, k) - st.x).norm();
      if (dist < best) best = dist, entry = k;
    }
  if (entry < 0 || best > 1e3 * tol_) return Fail::Match;
  int exit = -1;
  for (int m = 1; m < P.n; ++m) {
    const int k = entry >= m ? entry - m : entry - m + P.n;  // m < P.n
    if (isExit(P, k)) {
      exit = k;
      break;
    }
  }
  if (exit < 0) return Fail::Match;
  const V2 X = transition(P, exit);
  refine(st.T, st.ci, st.cj, st.x, X, 0);
  checkChord(st.x, X, st.T);
  append(X, st.T.id);
  st.x = X;
  const int tag = P.tag[exit];
  if (tag >= kLeft) {
    st.ci += tag == kLeft ? -1 : tag == kRight ? 1 : 0;
    st.cj += tag == kBottom ? -1 : tag == kTop ? 1 : 0;
    if (!cellOk(st.ci, st.cj)) return Fail::Window;
    st.arrival = opposite(tag);
  } else {
    const std::int32_t n = mesh_.neighbour[std::size_t(st.T.id)][std::size_t(tag)];
    const int j = mesh_.neighbourEdge[std::size_t(st.T.id)][std::size_t(tag)];
    Posed N;
    if (!fold(st.T, tag, n, j, N)) {
      st.T = N;
      st.arrival = j;
    } else {
      st.silhouette = true;
      st.edge = tag;
      return Fail::None;
    }
  }
  closed = !start.silhouette && st.T.id == start.T.id && st.ci == start.ci && st.cj == start.cj &&
           (st.x - start.x).norm() < 1e3 * tol_;
  return Fail::None;
}

// On twisted soil (bilinear with h00 + h11 != h10 + h01) the zero line inside a piece is a
// hyperbola, not the chord: add its points where it crosses the chord's perpendicular
// bisector (a quadratic along that line) until the sagitta is below sagitta_ (1e-4 d by
// default).
void Tracer::refine(const Posed& T, int ci, int cj, const V2& a, const V2& b, int depth) {
  const std::size_t n00 = w_.index(ci, cj);
  const double twist = f_.h[n00] - f_.h[n00 + 1] - f_.h[n00 + std::size_t(w_.nx)] + f_.h[n00 + std::size_t(w_.nx) + 1];
  const V2 chord = b - a;
  // The bilinear's departure from a plane along the chord is twist dx dy / (4 d^2) at most:
  // below sagitta_ / 100 (1e-6 d by default), nothing to add.
  if (depth >= 3 || !(std::abs(twist * chord.x() * chord.y()) > 4e-2 * sagitta_ * d_ * d_)) return;
  const double len = chord.norm(), invLen = 1.0 / len;
  const V2 M = 0.5 * (a + b), nrm(-chord.y() * invLen, chord.x() * invLen);
  // f(s) = f(M) + f1 s + f2 s^2 along M + s nrm.
  const double f0 = T.zAt(M) - soil(ci, cj, M);
  const double uM = M.x() * invD_ - ci, vM = M.y() * invD_ - cj;
  const double h10 = f_.h[n00 + 1] - f_.h[n00], h01 = f_.h[n00 + std::size_t(w_.nx)] - f_.h[n00];
  const double dh = (h10 * nrm.x() + h01 * nrm.y() + twist * (uM * nrm.y() + vM * nrm.x())) * invD_;
  const double f1 = T.gx * nrm.x() + T.gy * nrm.y() - dh, f2 = -twist * nrm.x() * nrm.y() * invD2_;
  double sRoot;
  if (std::abs(f2) * len < 1e-12 * std::abs(f1)) {
    if (f1 == 0) return;
    sRoot = -f0 / f1;
  } else {
    const double disc = f1 * f1 - 4 * f2 * f0;
    if (disc < 0) return;
    const double q = -0.5 * (f1 + std::copysign(std::sqrt(disc), f1));
    const double r1 = q / f2, r2 = q != 0 ? f0 / q : r1;
    sRoot = std::abs(r1) < std::abs(r2) ? r1 : r2;
  }
  // A sagitta below 1e-4 d changes the cell's area by ~1e-4 of it: enough.
  if (!(std::abs(sRoot) < 0.5 * len) || std::abs(sRoot) < sagitta_) return;
  const V2 C = M + sRoot * nrm;
  // Each half's sagitta is about a quarter of this one (the curve's curvature hardly changes
  // across a chord): below 3 sagitta_ here, the halves need no further point.
  const bool deeper = std::abs(sRoot) >= 3.0 * sagitta_;
  if (deeper) refine(T, ci, cj, a, C, depth + 1);
  append(C, T.id);
  if (deeper) refine(T, ci, cj, C, b, depth + 1);
}

// Mode S: follow T's fold edge (inside on the left) from st.x until the body leaves the
// soil on it (back to mode Z) or the edge ends (on to the next fold edge round the vertex).
Fail Tracer::stepS(State& st, const State& start, bool first, bool& closed) {
  const Posed& T = st.T;
  const int k = st.edge;
  const int ca = T.area2 > 0 ? k : (k + 1) % 3, cb = T.area2 > 0 ? (k + 1) % 3 : k;  // travel corner a -> b
  const V2 a = T.p[ca], E = T.p[cb], dir = E - a;
  const double len2 = dir.squaredNorm();
  if (!(len2 > 0)) return Fail::Orientation;
  double s0 = (st.x - a).dot(dir) / len2;  // where on the edge the contour is
  // The seed of a silhouette loop lies on this edge ahead: the loop closes there.
  double sClose = 2.0;
  if (start.silhouette && start.T.id == T.id && start.edge == k && !first) {
    const double ss = (start.x - a).dot(dir) / len2;
    if (ss >= s0 - 1e-9 && ss <= 1.0 + 1e-9) sClose = std::clamp(ss, s0, 1.0);
  }
  V2 runStart = st.x;
  while (true) {
    if (++steps_ > maxSteps_) return Fail::Steps;
    const V2 X = a + s0 * dir;
    // The cell ahead of X along the edge, and where the edge leaves it.
    const V2 ahead = a + std::min(1.0, s0 + 1e-9) * dir;
    const int ci = int(std::floor(ahead.x() / d_)), cj = int(std::floor(ahead.y() / d_));
    if (!cellOk(ci, cj)) return Fail::Window;
    double s1 = 1.0;
    for (int axis = 0; axis < 2; ++axis) {
      if (dir[axis] == 0) continue;
      const double bound = (dir[axis] > 0 ? (axis ? cj : ci) + 1 : (axis ? cj : ci)) * d_;
      const double sb = (bound - a[axis]) / dir[axis];
      if (sb > s0 && sb < s1) s1 = sb;
    }
    const double sEnd = std::min(s1, sClose);
    const V2 Y = a + sEnd * dir;
    const double f0 = T.zAt(X) - soil(ci, cj, X), f1 = T.zAt(Y) - soil(ci, cj, Y);
    if (f1 >= 0) {  // the body leaves the soil on the edge: the contour turns into T
      const double sz = f0 >= 0 ? s0 : s0 + (sEnd - s0) * zeroOnSegment(f0, f1, (sEnd - s0) * dir, twistAt(ci, cj) * invD2_);
      const V2 Z = a + sz * dir;
      checkSilhouette(runStart, Z);
      append(Z, T.id);
      st.silhouette = false;
      st.x = Z;
      st.ci = ci;
      st.cj = cj;
      st.arrival = k;
      closed = false;
      return Fail::None;
    }
    if (sEnd == sClose) {  // back at the seed
      checkSilhouette(runStart, Y);
      append(Y, T.id);
      closed = true;
      return Fail::None;
    }
    if (s1 < 1.0) {
      s0 = s1;
      continue;
    }
    break;
  }
  // The edge ends at vertex E: turn round it through the triangles of the lowest surface
  // to the next fold edge.
  checkSilhouette(runStart, E);
  append(E, T.id);
  const std::uint32_t vertex = mesh_.corner[std::size_t(T.id)][std::size_t(cb)];
  std::int32_t cur = T.id;
  int e = k == cb ? (cb + 2) % 3 : cb;  // T's other edge at E
  Posed C = T, N;
  for (int guard = 0;; ++guard) {
    if (guard > 64) return Fail::Fan;
    const std::int32_t n = mesh_.neighbour[std::size_t(cur)][std::size_t(e)];
    const int j = mesh_.neighbourEdge[std::size_t(cur)][std::size_t(e)];
    if (fold(C, e, n, j, N)) {
      st.T = C;
      st.edge = e;
      break;
    }
    cur = n;
    C = N;
    int c = -1;
    for (int q = 0; q < 3; ++q)
      if (mesh_.corner[std::size_t(n)][std::size_t(q)] == vertex) c = q;
    if (c < 0) return Fail::Fan;
    e = j == c ? (c + 2) % 3 : c;
  }
  const int na = st.T.area2 > 0 ? st.edge : (st.edge + 1) % 3;
  if (mesh_.corner[std::size_t(st.T.id)][std::size_t(na)] != vertex) return Fail::Orientation;
  st.x = st.T.p[na];
  closed = false;
  return Fail::None;
}

Fail Tracer::traceLoop(State st) {
  s_.loop.clear();
  const State start = st;
  append(st.x, st.T.id);
  bool closed = false, first = true;
  while (!closed) {
    if (++steps_ > maxSteps_) return Fail::Steps;
    const Fail r = st.silhouette ? stepS(st, start, first, closed) : stepZ(st, start, closed);
    if (r != Fail::None) return r;
    first = false;
  }
  ++report_.loops;
  report_.points += int(s_.loop.size());
  s_.starts.push_back(std::uint32_t(s_.traced.size()));
  for (const auto& p : s_.loop) s_.traced.push_back(p.x);
  return rasterise();
}

// A node on the traced contour itself (a probe's rim vertex right above it) is in or out by
// a rounding: its edges' parity does not decide anything there.
// Also a node whose ray meets the body within a fraction of a micrometre of the soil (a
// wheel resting on soil it pressed last step): its state is a rounding either way.
bool Tracer::onContour(std::size_t node) const {
  return s_.nodeNear[node] || std::abs(f_.zb[node] - f_.h[node]) < 1e-7 + 1e-5 * d_;
}

bool Tracer::onContour(const V2& x) const {
  const double reach = 1e3 * tol_;
  for (std::size_t l = 0; l < s_.starts.size(); ++l) {
    const std::size_t b = s_.starts[l], e = l + 1 < s_.starts.size() ? s_.starts[l + 1] : s_.traced.size();
    for (std::size_t k = b; k < e; ++k) {
      const V2 p = s_.traced[k], q = s_.traced[k + 1 < e ? k + 1 : b], pq = q - p;
      const double t = pq.squaredNorm() > 0 ? std::clamp((x - p).dot(pq) / pq.squaredNorm(), 0.0, 1.0) : 0.0;
      if ((p + t * pq - x).norm() < reach) return true;
    }
  }
  return false;
}

// Exact coverage of the closed loop in the dual cells, by signed area accumulation: a
// segment piece in dual column m of a row adds its signed height dv to every cell left
// of it (the cover, summed from the right at the end) and the trapezoid to its left
// inside column m; likewise the first moments (for the covered part's centroid). Also the
// length per cell and the node-edge crossings (mod 2) for the parity check.
Fail Tracer::rasterise() {
  const std::size_t np = s_.loop.size();
  if (np < 3) return Fail::Coverage;
  const int nx = w_.nx, ny = w_.ny;
  const double reach = 1e3 * tol_ / d_;  // [cells]
  // One piece of a segment inside dual cell (i, j), from (ua, va) to (ub, vb) in cell units
  // (u = x/d + 1/2: node (i, j) sits at the cell's centre (i + 1/2, j + 1/2)).
  auto piece = [&](int i, int j, double ua, double va, double ub, double vb, double length, std::int32_t tri) {
    if (i < 0 || j < 0 || i >= nx || j >= ny) return false;
    const std::size_t n = w_.index(i, j);
    const double dv = vb - va, du = ub - ua, a = ua - i;
    s_.part[n] += dv * (0.5 * (ua + ub) - i);
    s_.cover[n] += dv;
    s_.pmx[n] += dv * (0.5 * ((ua * ua + ua * ub + ub * ub) / 3.0 - double(i) * i));
    s_.pmy[n] += dv * (va * a + 0.5 * (va * du + dv * a) + dv * du / 3.0);
    s_.cmy[n] += 0.5 * (vb * vb - va * va);
    s_.len[n] += length;
    s_.cellTri[n] = tri;
    // Crossings of the node's own grid lines x = i d (u = i + 1/2) and y = j d, half-open:
    // the node edges below or above it, left or right of it, for the parity check.
    const double cu = i + 0.5, cv = j + 0.5;
    if ((ua < cu) != (ub < cu)) {
      const double vc = va + (cu - ua) * dv / du;
      const int at = vc < cv ? j - 1 : j;  // the edge (i, at) - (i, at + 1)
      if (at < 0 || at >= ny - 1) return false;
      s_.vpar[std::size_t(at) * std::size_t(nx) + std::size_t(i)] ^= 1;
    }
    if ((va < cv) != (vb < cv)) {
      const double uc = ua + (cv - va) * du / dv;
      const int at = uc < cu ? i - 1 : i;  // the edge (at, j) - (at + 1, j)
      if (at < 0 || at >= nx - 1) return false;
      s_.hpar[std::size_t(j) * std::size_t(nx - 1) + std::size_t(at)] ^= 1;
    }
    // Is the piece within reach of the node?
    if (!s_.nodeNear[n] && std::min(ua, ub) < cu + reach && std::max(ua, ub) > cu - reach &&
        std::min(va, vb) < cv + reach && std::max(va, vb) > cv - reach) {
      const V2 pa(ua - cu, va - cv), ab(du, dv);
      const double t = ab.squaredNorm() > 0 ? std::clamp(-pa.dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      if ((pa + t * ab).norm() < reach) s_.nodeNear[n] = 1;
    }
    return true;
  };
  // A point in cell units, by division (exact for a point on a cell's side), once per point.
  auto units = [&](const V2& P) { return V2(P.x() / d_ + 0.5, P.y() / d_ + 0.5); };
  V2 next0 = units(s_.loop[0].x);
  for (std::size_t k = 0; k < np; ++k) {
    const std::size_t k1 = k + 1 < np ? k + 1 : 0;
    const V2 P0 = s_.loop[k].x, P1 = s_.loop[k1].x;
    const std::int32_t tri = s_.loop[k1].tri;
    const V2 c1 = units(P1);
    const double u0 = next0.x(), v0 = next0.y(), u1 = c1.x(), v1 = c1.y();
    next0 = c1;
    const double segLen = (P1 - P0).norm();
    const int i0 = int(std::floor(u0)), j0 = int(std::floor(v0));
    if (i0 == int(std::floor(u1)) && j0 == int(std::floor(v1))) {  // inside one cell: most pieces
      if (!piece(i0, j0, u0, v0, u1, v1, segLen, tri)) return Fail::Window;
      continue;
    }
    // Split at the dual cells' boundaries; both families of crossings come in increasing t.
    s_.split.clear();
    s_.split.push_back(0.0);
    auto next = [](double c0, double c1, int& line) {  // the next crossing's t, or 2 when none
      if (c1 == c0) return 2.0;
      const double t = (line - c0) / (c1 - c0);
      line += c1 > c0 ? 1 : -1;
      return t < 1 ? t : 2.0;
    };
    int lu = u1 > u0 ? int(std::floor(u0)) + 1 : int(std::ceil(u0)) - 1, lv = v1 > v0 ? int(std::floor(v0)) + 1 : int(std::ceil(v0)) - 1;
    double tu = next(u0, u1, lu), tv = next(v0, v1, lv);
    while (tu < 1.5 || tv < 1.5) {
      const double t = std::min(tu, tv);
      if (t > 0 && t < 1 && t > s_.split.back()) s_.split.push_back(t);
      if (tu <= tv) tu = next(u0, u1, lu);
      else tv = next(v0, v1, lv);
    }
    s_.split.push_back(1.0);
    for (std::size_t q = 0; q + 1 < s_.split.size(); ++q) {
      const double ta = s_.split[q], tb = s_.split[q + 1];
      if (!(tb > ta)) continue;
      const double ua = u0 + ta * (u1 - u0), ub = u0 + tb * (u1 - u0);
      const double va = v0 + ta * (v1 - v0), vb = v0 + tb * (v1 - v0);
      if (!piece(int(std::floor(0.5 * (ua + ub))), int(std::floor(0.5 * (va + vb))), ua, va, ub, vb, (tb - ta) * segLen, tri))
        return Fail::Window;
    }
  }
  return Fail::None;
}

// Upward rays at n window points, in packets: at(i) the point (window coordinates [m]),
// use(i, z, prim) each hit height (inf on a miss) [m] and triangle; stops when use is false.
template <class At, class Use>
bool Tracer::castAt(std::size_t n, At&& at, Use&& use) {
  const float oz = frame_.originZ(), tfar = frame_.tfar();
  const double zorigin = frame_.position.z() + double(oz);
  alignas(64) float ox[RayCaster::kPacket], oy[RayCaster::kPacket], t[RayCaster::kPacket];
  std::int32_t prim[RayCaster::kPacket];
  for (std::size_t c0 = 0; c0 < n; c0 += RayCaster::kPacket) {
    const int count = int(std::min<std::size_t>(RayCaster::kPacket, n - c0));
    for (int k = 0; k < count; ++k) {
      const V2& x = at(c0 + std::size_t(k));
      ox[k] = float(w_.x0 + x.x() - frame_.position.x());
      oy[k] = float(w_.y0 + x.y() - frame_.position.y());
    }
    rc_.castUp(frame_.rotation, count, ox, oy, oz, tfar, t, prim);
    report_.rays += count;
    for (int k = 0; k < count; ++k)
      if (!use(c0 + std::size_t(k), zorigin + double(t[k]), prim[k])) return false;
  }
  return true;
}

Fail Tracer::verify() {
  const double ztol = 1e-6 + 1e-5 * d_;
  const bool ok = castAt(
      s_.checks.size(), [&](std::size_t i) -> const V2& { return s_.checks[i].x; },
      [&](std::size_t i, double z, std::int32_t prim) {
        const auto& c = s_.checks[i];
        if (c.tri >= 0)  // a chord: its triangle is the lowest surface there
          // Float rays are good to ~1e-7 m across; on a steep face that is a height error.
          return !(prim < 0 || z < c.z - ztol - 1e-6 * c.slope);
        return !(prim >= 0 && z < soilAnywhere(c.x) - ztol);  // beyond a silhouette: out of the soil
      });
  return ok ? Fail::None : Fail::Verify;
}

constexpr double kSteepSlope = 5.67;  // tan(80 deg)

// The body's height and normal over the covered part of each partly covered cell: one ray
// at the part's centroid (in packets); where it misses the soil (a part that is not
// convex), the plane of the triangle the contour passed there.
void Tracer::centroids() {
  castAt(
      s_.partial.size(), [&](std::size_t i) -> const V2& { return s_.centroid[i]; },
      [&](std::size_t i, double z, std::int32_t prim) {
        const std::size_t n = s_.partial[i];
        const V2& x = s_.centroid[i];
        if (prim >= 0 && z < soilAnywhere(x)) {
          f_.zcell[n] = z;
          f_.ncell[n] = rc_.soilNormal(frame_.rotation, prim);
        } else if (!f_.inside[n] && s_.cellTri[n] >= 0) {
          // The plane of the triangle the contour passed, over the centroid, kept to the
          // triangle's own heights. Not a near-vertical face (a wheel's side wall tilted a
          // little, steeper than 80 deg): extrapolated across the cell it would put the body
          // metres below the soil and press sideways; such a sliver keeps its node's own ray.
          const Posed T = pose(s_.cellTri[n]);
          if (T.flat || std::hypot(T.gx, T.gy) < kSteepSlope) {
            const double lo = std::min({T.z[0], T.z[1], T.z[2]}), hi = std::max({T.z[0], T.z[1], T.z[2]});
            f_.zcell[n] = T.flat ? T.z[0] : std::clamp(T.zAt(x), lo, hi);
            f_.ncell[n] = rc_.soilNormal(frame_.rotation, s_.cellTri[n]);
          }
        }
        // Nothing found over the part (the node's own ray missed too): no height to press with.
        if (!std::isfinite(f_.zcell[n])) f_.area[n] = 0.0;
        return true;
      });
}

TraceReport Tracer::run() {
  const int nx = w_.nx, ny = w_.ny;
  const std::size_t n = w_.size();
  report_ = {};
  if (nx < 2 || ny < 2) {
    report_.ok = true;
    return report_;
  }
  if (s_.posed.size() != mesh_.triangles.size() || ++s_.stamp == 0) {  // a new mesh, or the stamps wrapped
    s_.posed.resize(mesh_.triangles.size());
    s_.posedStamp.assign(mesh_.triangles.size(), 0);
    s_.stamp = 1;
  }
  for (auto* v : {&s_.part, &s_.cover, &s_.pmx, &s_.pmy, &s_.cmy, &s_.len}) v->assign(n, 0.0);
  s_.cellTri.assign(n, -1);
  s_.nodeNear.assign(n, 0);
  s_.hpar.assign(std::size_t(nx - 1) * std::size_t(ny), 0);
  s_.hseed.assign(s_.hpar.size(), 0);
  s_.vpar.assign(std::size_t(nx) * std::size_t(ny - 1), 0);
  s_.vseed.assign(s_.vpar.size(), 0);
  s_.checks.clear();
  s_.traced.clear();
  s_.starts.clear();
  auto fail = [&](Fail why) {
    report_.ok = false;
    report_.failure = int(why);
    return report_;
  };
  // Seeds: node edges whose ends differ and that no loop has crossed yet.
  for (int lj = 0; lj < ny; ++lj)
    for (int li = 0; li < nx; ++li) {
      const std::size_t k = w_.index(li, lj);
      for (int axis = 0; axis < 2; ++axis) {
        if (axis == 0 ? li + 1 >= nx : lj + 1 >= ny) continue;
        const std::size_t m = axis == 0 ? k + 1 : k + std::size_t(nx);
        if (f_.inside[k] == f_.inside[m]) continue;
        const std::size_t e = axis == 0 ? std::size_t(lj) * std::size_t(nx - 1) + std::size_t(li) : k;
        auto& par = axis == 0 ? s_.hpar : s_.vpar;
        auto& used = axis == 0 ? s_.hseed : s_.vseed;
        if (par[e] || used[e]) continue;
        used[e] = 1;
        State st;
        const std::size_t a = f_.inside[k] ? k : m, b = f_.inside[k] ? m : k;
        if (s_.nodeNear[a] || s_.nodeNear[b]) continue;  // a loop passes through one of its nodes
        if (const Fail r = seed(a, b, st); r != Fail::None) return fail(r);
        // A loop already passes here, through a node (see onContour).
        const double reach = 1e3 * tol_;
        const V2 A(w_.li(a) * d_, w_.lj(a) * d_), B(w_.li(b) * d_, w_.lj(b) * d_);
        if ((st.x - A).norm() < reach ? onContour(a) : (st.x - B).norm() < reach ? onContour(b) : onContour(st.x)) continue;
        if (const Fail r = traceLoop(st); r != Fail::None) return fail(r);
      }
    }
  // Every node edge crossed an odd number of times exactly when its nodes differ.
  for (int lj = 0; lj < ny; ++lj)
    for (int li = 0; li < nx; ++li) {
      const std::size_t k = w_.index(li, lj);
      const std::size_t right = k + 1, up = k + std::size_t(nx);
      if (li + 1 < nx && s_.hpar[std::size_t(lj) * std::size_t(nx - 1) + std::size_t(li)] != (f_.inside[k] ^ f_.inside[right]) &&
          !onContour(k) && !onContour(right))
        return fail(Fail::Parity);
      if (lj + 1 < ny && s_.vpar[k] != (f_.inside[k] ^ f_.inside[up]) && !onContour(k) && !onContour(up))
        return fail(Fail::Parity);
    }
  if (const Fail r = verify(); r != Fail::None) return fail(r);

  // Coverage and moments per cell: the cover summed from the right along each row.
  const double cell = d_ * d_;
  s_.partial.clear();
  s_.centroid.clear();
  for (int lj = 0; lj < ny; ++lj) {
    double cover = 0.0, coverMy = 0.0;
    for (int li = nx - 1; li >= 0; --li) {
      const std::size_t k = w_.index(li, lj);
      const double A = s_.part[k] + cover;
      const double mx = s_.pmx[k] + (li + 0.5) * cover, my = s_.pmy[k] + coverMy;
      cover += s_.cover[k];
      coverMy += s_.cmy[k];
      if (A < -1e-6 || A > 1.0 + 1e-6) return fail(Fail::Coverage);
      double a = std::clamp(A, 0.0, 1.0);
      // Only cells at the nodes' own boundary (a node or one of its 8 neighbours inside), as
      // the sampled lattice refines: elsewhere a contour between nodes that all stand clear
      // of the body is the bilinear ramp of a rut wall reaching in under the body's edge.
      // (Looked at only where it changes something: a cell with coverage or contour whose node
      // is outside.)
      auto nextToInside = [&] {
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int a2 = li + di, b2 = lj + dj;
            if (a2 >= 0 && b2 >= 0 && a2 < nx && b2 < ny && f_.inside[w_.index(a2, b2)]) return true;
          }
        return false;
      };
      if (!f_.inside[k] && (a > 0.0 || s_.len[k] != 0.0) && !nextToInside()) a = 0.0, s_.len[k] = 0.0;
      if (a < 1e-9) a = 0.0;  // a rounding sliver: no ray can find the body over it
      f_.area[k] = a * cell;
      f_.contour[k] = s_.len[k];
      f_.zcell[k] = f_.zb[k];
      f_.ncell[k] = f_.normal[k];
      if (a > 0.0 && (a < 1.0 - 1e-12 || !f_.inside[k])) {
        s_.partial.push_back(std::uint32_t(k));
        s_.centroid.push_back(A > 1e-12 ? V2((mx / A - 0.5) * d_, (my / A - 0.5) * d_) : V2(li * d_, lj * d_));
      }
    }
    if (std::abs(cover) > 1e-6) return fail(Fail::Coverage);  // every row's loops close
  }
  centroids();
  report_.ok = true;
  return report_;
}

}  // namespace

TraceReport tracedAreas(const RayCaster& rc, const RayFrame& frame, const SurfaceMesh& mesh, FootprintField& f,
                        TraceScratch& scratch, double sagitta) {
  Tracer tracer(rc, frame, mesh, f, *scratch.impl, sagitta);
  return tracer.run();
}

}  // namespace scm::kernels
