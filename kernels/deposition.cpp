#include "kernels/deposition.hpp"

#include <fftw3.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <mutex>
#include <new>
#include <optional>

namespace scm::kernels {

// ---------------------------------------------------------------------------------------
// FFT convolution with the kernel 1/|e|^2 over a zero-padded box (the sinkage part of (10)).
// Plans are made once per padded size with FFTW_ESTIMATE (no timing, so the same plan, and
// the same numbers, on every run) and executed single-threaded on fftw_malloc'd buffers.
class DepositionFft {
 public:
  struct Size {
    int px = 0, py = 0;
    fftw_plan forward = nullptr, backward = nullptr;
    fftw_complex* kernel = nullptr;  // spectrum of 1/|e|^2, scaled by 1/(px py)
  };

  ~DepositionFft() {
    std::lock_guard<std::mutex> lock(planner());
    for (Size& s : sizes_) release(s);
    fftw_free(real_);
    fftw_free(spectrum_);
  }

  // Grows the buffers and finds (or makes) the plans for a px x py box.
  const Size& size(int px, int py) {
    reserve(std::size_t(px) * std::size_t(py), std::size_t(py) * std::size_t(px / 2 + 1));
    for (const Size& s : sizes_)
      if (s.px == px && s.py == py) return s;
    std::lock_guard<std::mutex> lock(planner());
    if (sizes_.size() >= kMaxSizes) {
      release(sizes_.front());
      sizes_.erase(sizes_.begin());
    }
    Size s;
    s.px = px;
    s.py = py;
    s.forward = fftw_plan_dft_r2c_2d(py, px, real_, spectrum_, FFTW_ESTIMATE);
    s.backward = fftw_plan_dft_c2r_2d(py, px, spectrum_, real_, FFTW_ESTIMATE);
    const std::size_t nc = std::size_t(py) * std::size_t(px / 2 + 1);
    s.kernel = fftw_alloc_complex(nc);
    if (!s.forward || !s.backward || !s.kernel) throw std::bad_alloc();
    // The kernel on the periodic box: offsets wrap at half the size. Only offsets up to the
    // box's data extent (under half the padded size) are ever paired, so the wrap is exact.
    const double scale = 1.0 / (double(px) * double(py));
    for (int y = 0; y < py; ++y) {
      const double ey = y <= py / 2 ? y : y - py;
      for (int x = 0; x < px; ++x) {
        const double ex = x <= px / 2 ? x : x - px;
        const double r2 = ex * ex + ey * ey;
        real_[std::size_t(y) * px + x] = r2 > 0 ? scale / r2 : 0.0;  // eq (10)
      }
    }
    fftw_execute_dft_r2c(s.forward, real_, spectrum_);
    std::memcpy(s.kernel, spectrum_, nc * sizeof(fftw_complex));
    sizes_.push_back(s);
    return sizes_.back();
  }

  double* real() { return real_; }

  // real <- real (*) kernel, over the whole box.
  void convolve(const Size& s) {
    fftw_execute_dft_r2c(s.forward, real_, spectrum_);
    const std::size_t nc = std::size_t(s.py) * std::size_t(s.px / 2 + 1);
    for (std::size_t q = 0; q < nc; ++q) {
      const double a = spectrum_[q][0], b = spectrum_[q][1];
      const double c = s.kernel[q][0], d = s.kernel[q][1];
      spectrum_[q][0] = a * c - b * d;
      spectrum_[q][1] = a * d + b * c;
    }
    fftw_execute_dft_c2r(s.backward, spectrum_, real_);
  }

 private:
  static constexpr std::size_t kMaxSizes = 8;

  // FFTW's planner is global and not thread-safe; executing plans is.
  static std::mutex& planner() {
    static std::mutex m;
    return m;
  }
  static void release(Size& s) {
    fftw_destroy_plan(s.forward);
    fftw_destroy_plan(s.backward);
    fftw_free(s.kernel);
  }
  // Buffers only grow; fftw_malloc keeps the alignment the plans were made for.
  void reserve(std::size_t nr, std::size_t nc) {
    if (nr > realSize_) {
      fftw_free(real_);
      real_ = fftw_alloc_real(nr);
      realSize_ = nr;
    }
    if (nc > spectrumSize_) {
      fftw_free(spectrum_);
      spectrum_ = fftw_alloc_complex(nc);
      spectrumSize_ = nc;
    }
    if (!real_ || !spectrum_) throw std::bad_alloc();
  }

  std::vector<Size> sizes_;
  double* real_ = nullptr;
  fftw_complex* spectrum_ = nullptr;
  std::size_t realSize_ = 0, spectrumSize_ = 0;
};

DepositionFftHolder& DepositionFftHolder::operator=(DepositionFftHolder&& o) noexcept {
  if (this != &o) {
    delete p_;
    p_ = o.p_;
    o.p_ = nullptr;
  }
  return *this;
}
DepositionFftHolder::~DepositionFftHolder() { delete p_; }
DepositionFft& DepositionFftHolder::get() {
  if (!p_) p_ = new DepositionFft();
  return *p_;
}

namespace {

// Work per parallel task, in (donor, border) pairs (~0.6 ns each): below this a task costs
// more than it saves. 16384 made the 5 mm wheel's deposition 84 us per step on 2 threads
// against 58 us serial (scripts/throughput.py --against, bench-wheel-full-5mm, fastest of 4):
// a task's tables are read on the other core's cold cache. Only the largest direct sums split.
constexpr std::size_t kPairsPerTask = std::size_t(1) << 17;

// Smallest even n >= m whose prime factors are 2, 3, 5 and 7 (sizes FFTW does fast).
int fftSize(int m) {
  for (int n = std::max(2, m + (m & 1));; n += 2) {
    int q = n;
    for (int p : {2, 3, 5, 7})
      while (q % p == 0) q /= p;
    if (q == 1) return n;
  }
}

// Cost of the sinkage sums on one core, fitted to BM_DepositionPath (vertical normal, r 10-80
// nodes, bench/README.md): direct ~0.6 ns per (donor, border) pair (both passes), FFT ~1.27 ns
// per P log2 P for the four transforms of the P-point padded box. Crossover near r = 18 (a
// disc of ~1000 donors and ~150 border nodes). The choice depends on sizes only, never on
// the thread count, so the deposits do not either (the direct sums scale with threads and
// the FFT does not, so on 2 threads the true crossover lies somewhat higher).
constexpr double kDirectNsPerPair = 0.6;
constexpr double kFftNsPerPointLog = 1.27;
bool fftIsCheaper(std::size_t donors, std::size_t border, int px, int py) {
  const double p = double(px) * double(py);
  return kFftNsPerPointLog * p * std::log2(p) < kDirectNsPerPair * double(donors) * double(border);
}

// The bulldozing weight cos^m alpha / |d|^2 from c = g.u, g the table's halved vector:
// (c + |c|)^m is (2c)^m for c > 0 and 0 otherwise without a branch, so that the loops vectorise (GCC does
// not if-convert a select whose arm it would fill with multiplications). A border node at
// right angles to the face (cos alpha = 0 but for rounding, |c| ~ 1e-17) is not ahead of
// it: c must reach kAhead, or rounding alone would decide whether such a node takes a
// donor's whole bulldozed part when no other node lies ahead (the old kernel's c > 0 did).
// kAhead is cos alpha > 2e-13 |d|^(2/m), far above the rounding of c and far below any
// weight that matters (< 1e-13 of the nearest node's).
constexpr double kAhead = 1e-13;
template <int M>
inline double bullWeight(double c) {
  const double p = c + std::fabs(c), p2 = p * p;
  const double w = M == 1 ? p : M == 3 ? p2 * p : p2 * p2 * p;
  // w where c >= kAhead, else 0, by the sign bit of c - kAhead (a compare would not vectorise).
  const std::uint64_t behind = std::bit_cast<std::uint64_t>(c - kAhead) >> 63;
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(w) & (behind - 1));
}

inline int padded(int len) { return (len + 3) & ~3; }

// Groups donors (scan order; node(q) is the window index of the q-th) into runs along x and
// gives each a slot: a run's slots start at a multiple of 4 and span padded(len). Returns
// the number of slots.
template <class Node>
std::size_t makeRuns(const Window& w, std::size_t n, Node node, std::vector<DepositionRun>& runs,
                     std::vector<std::uint32_t>& slot) {
  runs.clear();
  slot.resize(n);
  std::size_t slots = 0;
  for (std::size_t q = 0; q < n; ++q) {
    const int x = w.li(node(q)), y = w.lj(node(q));
    if (runs.empty() || runs.back().y != y || runs.back().x + runs.back().len != x) {
      if (!runs.empty()) slots += std::size_t(padded(runs.back().len));
      runs.push_back({x, y, 0, int(slots)});
    }
    slot[q] = std::uint32_t(runs.back().first + runs.back().len++);
  }
  return runs.empty() ? 0 : slots + std::size_t(padded(runs.back().len));
}

// Offsets up to (tx, ty): the extent of the box holding donors and border. Only grows.
void makeTable(int tx, int ty, int exponent, DepositionTable& t) {
  if (t.tx >= tx && t.ty >= ty && t.exponent == exponent) return;
  t.tx = std::max(t.tx, tx);
  t.ty = std::max(t.ty, ty);
  t.exponent = exponent;
  // 3 entries of slack at the end: a run's padding slots read past its last offset.
  const std::size_t n = std::size_t(2 * t.tx + 1) * std::size_t(2 * t.ty + 1) + 3;
  t.k.assign(n, 0.0);
  t.gx.assign(n, 0.0);
  t.gy.assign(n, 0.0);
  for (int ey = -t.ty; ey <= t.ty; ++ey)
    for (int ex = -t.tx; ex <= t.tx; ++ex) {
      if (!ex && !ey) continue;
      const double r2 = double(ex) * ex + double(ey) * ey, r = std::sqrt(r2);
      const std::size_t q = t.index(ex, ey);
      t.k[q] = 1.0 / r2;  // eq (10): 1/|d|^2, d in grid steps (the spacing cancels)
      // eq (11): cos^m alpha / |d|^2 = (g . u)^m for g = (d/|d|) |d|^(-2/m), d = -e; halved
      // so that the positive part is (c + |c|)^m.
      const double g = 0.5 * std::pow(r, -2.0 / exponent) / r;
      t.gx[q] = -ex * g;
      t.gy[q] = -ey * g;
    }
}

// The inner loops run over one run's slots, a multiple of 4 (padding slots hold zero
// coefficients and directions), so they need no remainder loop; restrict parameters spare
// them GCC's run-time aliasing checks.
inline void addRow(double* __restrict out, const double* __restrict k, int n) {
  for (int j = 0; j < n; ++j) out[j] += k[j];
}

template <int M>
inline void addBullRow(double* __restrict out, const double* __restrict gx, const double* __restrict gy,
                       const double* __restrict ux, const double* __restrict uy, int n) {
  for (int j = 0; j < n; ++j) out[j] += bullWeight<M>(gx[j] * ux[j] + gy[j] * uy[j]);
}

// Four lanes in a fixed order, so a sum does not depend on how the work is split over threads.
inline double dotRow(const double* __restrict c, const double* __restrict k, int n) {
  double l0 = 0, l1 = 0, l2 = 0, l3 = 0;
  for (int j = 0; j < n; j += 4) {
    l0 += c[j] * k[j];
    l1 += c[j + 1] * k[j + 1];
    l2 += c[j + 2] * k[j + 2];
    l3 += c[j + 3] * k[j + 3];
  }
  return (l0 + l1) + (l2 + l3);
}

template <int M>
inline void addBullRowKept(double* __restrict out, double* __restrict kept, const double* __restrict gx,
                           const double* __restrict gy, const double* __restrict ux, const double* __restrict uy, int n) {
  for (int j = 0; j < n; ++j) {
    const double v = bullWeight<M>(gx[j] * ux[j] + gy[j] * uy[j]);
    kept[j] = v;
    out[j] += v;
  }
}

template <int M>
inline double dotBullRow(const double* __restrict b, const double* __restrict gx, const double* __restrict gy,
                         const double* __restrict ux, const double* __restrict uy, int n) {
  double l0 = 0, l1 = 0, l2 = 0, l3 = 0;
  for (int j = 0; j < n; j += 4) {
    l0 += b[j] * bullWeight<M>(gx[j] * ux[j] + gy[j] * uy[j]);
    l1 += b[j + 1] * bullWeight<M>(gx[j + 1] * ux[j + 1] + gy[j + 1] * uy[j + 1]);
    l2 += b[j + 2] * bullWeight<M>(gx[j + 2] * ux[j + 2] + gy[j + 2] * uy[j + 2]);
    l3 += b[j + 3] * bullWeight<M>(gx[j + 3] * ux[j + 3] + gy[j + 3] * uy[j + 3]);
  }
  return (l0 + l1) + (l2 + l3);
}

// S_i = sum over border nodes of 1/|d|^2 (10), for the donors of runs [r0, r1).
void sinkSums(DepositionScratch& s, std::size_t r0, std::size_t r1) {
  const DepositionTable& t = s.table;
  for (std::size_t r = r0; r < r1; ++r) {
    const DepositionRun& run = s.runs[r];
    double* out = s.sum.data() + run.first;
    std::fill(out, out + padded(run.len), 0.0);
    for (std::size_t k = 0; k < s.border.size(); ++k)
      addRow(out, t.k.data() + t.index(run.x - s.bx[k], run.y - s.by[k]), padded(run.len));
  }
}

// B_i = sum over border nodes of cos^m alpha / |d|^2 (cos alpha > 0, else 0), eq (11), for
// the bulldozing runs [r0, r1); with `kept`, each weight is also kept there (border-major).
template <int M>
void bullSums(DepositionScratch& s, std::size_t r0, std::size_t r1, bool kept) {
  const DepositionTable& t = s.table;
  const std::size_t slots = s.bullSum.size();
  for (std::size_t r = r0; r < r1; ++r) {
    const DepositionRun& run = s.bullRuns[r];
    double* out = s.bullSum.data() + run.first;
    std::fill(out, out + padded(run.len), 0.0);
    for (std::size_t k = 0; k < s.border.size(); ++k) {
      const std::size_t q = t.index(run.x - s.bx[k], run.y - s.by[k]);
      const double *gx = t.gx.data() + q, *gy = t.gy.data() + q;
      const double *ux = s.ux.data() + run.first, *uy = s.uy.data() + run.first;
      if (kept)
        addBullRowKept<M>(out, s.bullWeights.data() + k * slots + run.first, gx, gy, ux, uy, padded(run.len));
      else
        addBullRow<M>(out, gx, gy, ux, uy, padded(run.len));
    }
  }
}

// Sum over donors of (sinkage part / S_i) / |d|^2 onto border node k, eq (10).
double sinkDeposit(const DepositionScratch& s, std::size_t k) {
  const DepositionTable& t = s.table;
  double total = 0.0;
  for (const DepositionRun& run : s.runs)
    total += dotRow(s.sinkCoef.data() + run.first, t.k.data() + t.index(run.x - s.bx[k], run.y - s.by[k]),
                    padded(run.len));
  return total;
}

// Sum over bulldozing donors of (bulldozed part / B_i) cos^m alpha / |d|^2 onto border node k, eq (11).
template <int M>
double bullDeposit(const DepositionScratch& s, std::size_t k) {
  const DepositionTable& t = s.table;
  double total = 0.0;
  for (const DepositionRun& run : s.bullRuns) {
    const std::size_t q = t.index(run.x - s.bx[k], run.y - s.by[k]);
    total += dotBullRow<M>(s.bullCoef.data() + run.first, t.gx.data() + q, t.gy.data() + q, s.ux.data() + run.first,
                           s.uy.data() + run.first, padded(run.len));
  }
  return total;
}

// Up to this many (border, slot) weights of (11) are kept from the sums for the deposits
// (2 MB): the deposits then cost a plain dot product per border node instead of recomputing
// each weight. BM_DepositionPath, raked: -19 % at r = 10, -8 % at r = 20, but +4 % at r = 30
// (6 MB kept), where reading them back costs more than recomputing. Whether they are kept
// depends on the sizes only.
constexpr std::size_t kKeptWeights = std::size_t(1) << 18;

template <int M>
void bulldozing(DepositionScratch& s, bool sums) {
  const std::size_t nb = s.border.size(), nd = s.bullDonor.size(), slots = s.bullSum.size();
  if (nd == 0) return;
  const bool kept = nb * slots <= kKeptWeights;
  if (sums) {
    if (kept) s.bullWeights.resize(nb * slots);
    const std::size_t grain = std::max<std::size_t>(1, kPairsPerTask * s.bullRuns.size() / (nd * nb));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, s.bullRuns.size(), grain),
                      [&](const tbb::blocked_range<std::size_t>& r) { bullSums<M>(s, r.begin(), r.end(), kept); });
  } else {
    const std::size_t grain = std::max<std::size_t>(1, kPairsPerTask / nd);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, grain), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k)
        s.real[k] += kept ? dotRow(s.bullCoef.data(), s.bullWeights.data() + k * slots, int(slots)) : bullDeposit<M>(s, k);
    });
  }
}

void bulldozing(DepositionScratch& s, int exponent, bool sums) {
  if (exponent == 1) bulldozing<1>(s, sums);
  else if (exponent == 3) bulldozing<3>(s, sums);
  else bulldozing<5>(s, sums);
}

// Rounds the real deposits to integers summing to `total` exactly: floors, then one more
// unit to the largest fractional parts (ties to the lower border index).
void roundConserving(DepositionScratch& s, std::int64_t total) {
  const std::size_t nb = s.border.size();
  s.floors.resize(nb);
  std::int64_t given = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    s.real[k] = std::max(0.0, s.real[k]);  // an FFT's rounding can dip below 0 far from donors
    s.floors[k] = std::int64_t(std::floor(s.real[k]));
    given += s.floors[k];
  }
  std::int64_t left = total - given;  // in [0, nb] unless the reals were off by whole units
  if (left > std::int64_t(nb)) {
    const std::int64_t each = left / std::int64_t(nb);
    for (std::size_t k = 0; k < nb; ++k) s.floors[k] += each;
    left -= each * std::int64_t(nb);
  }
  for (; left < 0; ++left) --*std::max_element(s.floors.begin(), s.floors.end());
  if (left == 0) return;
  s.order.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) s.order[k] = std::uint32_t(k);
  const auto larger = [&](std::uint32_t a, std::uint32_t b) {
    const double fa = s.real[a] - std::floor(s.real[a]), fb = s.real[b] - std::floor(s.real[b]);
    return fa != fb ? fa > fb : a < b;
  };
  std::nth_element(s.order.begin(), s.order.begin() + (left - 1), s.order.end(), larger);
  for (std::int64_t q = 0; q < left; ++q) ++s.floors[s.order[q]];
}

// The sinkage sums by FFT over the box (origin x0, y0) holding the donors and the border:
// S_i is the border indicator convolved with 1/|e|^2 (the kernel is even, so this correlation
// is a convolution), and the deposits are the coefficients convolved with it.
struct FftBox {
  const Window& w;
  DepositionFft& f;
  const DepositionFft::Size& size;
  int x0, y0;
  std::size_t at(int x, int y) const { return std::size_t(y - y0) * std::size_t(size.px) + std::size_t(x - x0); }
  double* clear() const {
    std::fill(f.real(), f.real() + std::size_t(size.px) * std::size_t(size.py), 0.0);
    return f.real();
  }
};

void sinkSumsByFft(const FftBox& b, DepositionScratch& s) {
  double* real = b.clear();
  for (std::size_t k = 0; k < s.border.size(); ++k) real[b.at(s.bx[k], s.by[k])] = 1.0;
  b.f.convolve(b.size);
  for (std::size_t q = 0; q < s.donors.size(); ++q) s.sum[s.slot[q]] = real[b.at(b.w.li(s.donors[q]), b.w.lj(s.donors[q]))];
}

void sinkDepositsByFft(const FftBox& b, DepositionScratch& s) {
  double* real = b.clear();
  for (std::size_t q = 0; q < s.donors.size(); ++q) real[b.at(b.w.li(s.donors[q]), b.w.lj(s.donors[q]))] = s.sinkCoef[s.slot[q]];
  b.f.convolve(b.size);
  for (std::size_t k = 0; k < s.border.size(); ++k) s.real[k] = real[b.at(s.bx[k], s.by[k])];
}

}  // namespace

std::int64_t depositDisplaced(const Window& w, const std::vector<std::uint8_t>& lowered,
                              const std::vector<std::uint8_t>& room, const std::vector<std::int64_t>& removed,
                              const std::vector<Eigen::Vector3d>& normal, int exponent, DepositionScratch& s,
                              std::vector<std::int64_t>& deposit, DepositionPath path) {
  s.border.clear();
  s.donors.clear();
  s.usedFft = false;
  const std::size_t n = w.size();
  // Nodes 8-adjacent to a lowered node; the border nodes are those not lowered themselves.
  s.near.assign(n, 0);
  std::int64_t total = 0;
  for (int lj = 0; lj < w.ny; ++lj)
    for (int li = 0; li < w.nx; ++li) {
      const std::size_t q = w.index(li, lj);
      if (!lowered[q]) continue;
      if (removed[q] > 0) {
        s.donors.push_back(std::uint32_t(q));
        total += removed[q];
      }
      for (int b = std::max(0, lj - 1); b <= std::min(w.ny - 1, lj + 1); ++b)
        for (int a = std::max(0, li - 1); a <= std::min(w.nx - 1, li + 1); ++a) s.near[w.index(a, b)] = 1;
    }
  for (std::size_t q = 0; q < n; ++q)
    if (s.near[q] && !lowered[q] && room[q]) s.border.push_back(std::uint32_t(q));
  if (s.border.empty())  // the body covers the whole border: deposit under it all the same
    for (std::size_t q = 0; q < n; ++q)
      if (s.near[q] && !lowered[q]) s.border.push_back(std::uint32_t(q));
  const std::size_t nb = s.border.size(), nd = s.donors.size();
  if (nb == 0 || total == 0) return 0;

  s.bx.resize(nb);
  s.by.resize(nb);
  int x0 = w.nx, y0 = w.ny, x1 = -1, y1 = -1;  // box of donors and border
  for (std::size_t k = 0; k < nb; ++k) {
    s.bx[k] = w.li(s.border[k]);
    s.by[k] = w.lj(s.border[k]);
    x0 = std::min(x0, s.bx[k]), x1 = std::max(x1, s.bx[k]);
    y0 = std::min(y0, s.by[k]), y1 = std::max(y1, s.by[k]);
  }
  // Split of each removal, eq (8): cos^2 beta of it sinks, the rest is bulldozed along the
  // normal's horizontal part. Without a horizontal direction it all spreads as sinkage.
  s.sinkUnits.resize(nd);
  s.bullDonor.clear();
  s.bux.clear();
  s.buy.clear();
  s.bullPart.clear();
  for (std::size_t q = 0; q < nd; ++q) {
    const std::uint32_t i = s.donors[q];
    x0 = std::min(x0, w.li(i)), x1 = std::max(x1, w.li(i));
    y0 = std::min(y0, w.lj(i)), y1 = std::max(y1, w.lj(i));
    const Eigen::Vector3d& nu = normal[i];
    const double units = double(removed[i]);
    const double horiz = std::hypot(nu.x(), nu.y());
    const double cos2beta = std::min(1.0, nu.z() * nu.z() / nu.squaredNorm());  // eq (8)
    const double sink = units * cos2beta;
    s.sinkUnits[q] = units;
    if (horiz > 1e-9 && sink < units) {
      s.sinkUnits[q] = sink;
      s.bullDonor.push_back(std::uint32_t(q));
      s.bux.push_back(nu.x() / horiz);
      s.buy.push_back(nu.y() / horiz);
      s.bullPart.push_back(units - sink);
    }
  }
  makeTable(x1 - x0, y1 - y0, exponent, s.table);
  const std::size_t nbull = s.bullDonor.size();
  const std::size_t slots = makeRuns(w, nd, [&](std::size_t q) { return s.donors[q]; }, s.runs, s.slot);
  const std::size_t bullSlots =
      makeRuns(w, nbull, [&](std::size_t q) { return s.donors[s.bullDonor[q]]; }, s.bullRuns, s.bullSlot);
  s.sum.resize(slots);
  s.sinkCoef.assign(slots, 0.0);
  s.ux.assign(bullSlots, 0.0);
  s.uy.assign(bullSlots, 0.0);
  s.bullSum.resize(bullSlots);
  s.bullCoef.assign(bullSlots, 0.0);
  for (std::size_t q = 0; q < nbull; ++q) {
    s.ux[s.bullSlot[q]] = s.bux[q];
    s.uy[s.bullSlot[q]] = s.buy[q];
  }

  // The direct sums cost ~F B; the FFT four transforms of a box twice the data's extent
  // (so that the circular convolution is the linear one).
  const int px = fftSize(2 * (x1 - x0 + 1) - 1), py = fftSize(2 * (y1 - y0 + 1) - 1);
  const bool fft = path == DepositionPath::Fft || (path == DepositionPath::Automatic && fftIsCheaper(nd, nb, px, py));
  s.usedFft = fft;
  std::optional<FftBox> box;
  if (fft) {
    DepositionFft& f = s.fft.get();
    box.emplace(FftBox{w, f, f.size(px, py), x0, y0});
  }

  // Normalisations S_i (10) and B_i (11).
  if (fft) {
    sinkSumsByFft(*box, s);
  } else {
    const std::size_t grain = std::max<std::size_t>(1, kPairsPerTask * s.runs.size() / (nd * nb));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, s.runs.size(), grain),
                      [&](const tbb::blocked_range<std::size_t>& r) { sinkSums(s, r.begin(), r.end()); });
  }
  bulldozing(s, exponent, true);
  // Coefficients: part / normalisation. With no border node ahead of the face (B_i = 0),
  // the bulldozed part spreads like the sinkage part.
  for (std::size_t q = 0; q < nbull; ++q) {
    const std::uint32_t b = s.bullSlot[q];
    if (s.bullSum[b] > 0)
      s.bullCoef[b] = s.bullPart[q] / s.bullSum[b];
    else
      s.sinkUnits[s.bullDonor[q]] += s.bullPart[q];
  }
  for (std::size_t q = 0; q < nd; ++q) s.sinkCoef[s.slot[q]] = s.sinkUnits[q] / s.sum[s.slot[q]];

  // Real deposits per border node.
  s.real.resize(nb);
  if (fft) {
    sinkDepositsByFft(*box, s);
  } else {
    const std::size_t grain = std::max<std::size_t>(1, kPairsPerTask / nd);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, grain), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k) s.real[k] = sinkDeposit(s, k);
    });
  }
  bulldozing(s, exponent, false);

  roundConserving(s, total);
  std::int64_t given = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    deposit[s.border[k]] += s.floors[k];
    given += s.floors[k];
  }
  return given;
}

std::int64_t capDeposit(std::vector<std::int64_t>& deposit, const std::vector<std::int64_t>& capacity,
                        std::vector<std::int64_t>& original) {
  const std::size_t n = deposit.size();
  original = deposit;
  std::int64_t excess = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (deposit[k] <= 0) continue;
    const std::int64_t cap = std::max<std::int64_t>(0, capacity[k]);
    if (deposit[k] > cap) excess += deposit[k] - cap, deposit[k] = cap;
  }
  const std::int64_t moved = excess;
  // Water-filling: each round shares the excess over the receivers with room left, by what
  // they first got (shares rounded down); a round that fills no receiver gives what its
  // rounding left unit by unit in index order. So each round fills a receiver or places
  // everything: at most as many rounds as receivers, in practice two or three.
  while (excess > 0) {
    std::int64_t weight = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (original[k] > 0 && deposit[k] < capacity[k]) weight += original[k];
    if (weight == 0) break;
    std::int64_t placed = 0;
    bool filled = false;
    for (std::size_t k = 0; k < n; ++k) {
      if (!(original[k] > 0 && deposit[k] < capacity[k])) continue;
      const std::int64_t share = std::int64_t((__int128)excess * original[k] / weight);
      const std::int64_t add = std::min(share, capacity[k] - deposit[k]);
      deposit[k] += add, placed += add;
      filled = filled || deposit[k] == capacity[k];
    }
    if (!filled)
      for (std::size_t k = 0; k < n && placed < excess; ++k)
        if (original[k] > 0 && deposit[k] < capacity[k]) {
          const std::int64_t add = std::min(excess - placed, capacity[k] - deposit[k]);
          deposit[k] += add, placed += add;
        }
    excess -= placed;
  }
  if (excess > 0) {  // no room left anywhere: as the uncapped deposit would, in proportion
    std::int64_t weight = 0, placed = 0;
    std::size_t last = n;
    for (std::size_t k = 0; k < n; ++k)
      if (original[k] > 0) weight += original[k], last = k;
    for (std::size_t k = 0; k < n; ++k) {
      if (original[k] <= 0) continue;
      const std::int64_t add = std::int64_t((__int128)excess * original[k] / weight);
      deposit[k] += add, placed += add;
    }
    deposit[last] += excess - placed;
  }
  return moved;
}

}  // namespace scm::kernels
