#include "scenarios/identification.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace scm {

BekkerFit identifyBekker(const std::vector<PlateCurve>& plates) {
  const std::size_t np = plates.size();
  if (np < 2) throw std::invalid_argument("identification needs at least two plates");
  std::size_t rows = 0;
  for (const auto& c : plates)
    for (std::size_t k = 0; k < c.z.size(); ++k) rows += c.z[k] > 0 && c.p[k] > 0;
  // Unknowns: ln K_1 .. ln K_np, n. Linear least squares (QR, well-conditioned here).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(Eigen::Index(rows), Eigen::Index(np + 1));
  Eigen::VectorXd y = Eigen::VectorXd::Zero(Eigen::Index(rows));
  Eigen::Index r = 0;
  for (std::size_t i = 0; i < np; ++i)
    for (std::size_t k = 0; k < plates[i].z.size(); ++k) {
      if (!(plates[i].z[k] > 0 && plates[i].p[k] > 0)) continue;
      A(r, Eigen::Index(i)) = 1.0;
      A(r, Eigen::Index(np)) = std::log(plates[i].z[k]);
      y(r) = std::log(plates[i].p[k]);
      ++r;
    }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
  BekkerFit fit;
  fit.n = x(Eigen::Index(np));
  // K_b = kc (1/b) + kphi: a straight line in 1/b; for two plates this is exactly
  // kc = (K1 - K2) b1 b2 / (b2 - b1), kphi = (K2 b2 - K1 b1) / (b2 - b1).
  Eigen::MatrixXd B(Eigen::Index(np), 2);
  Eigen::VectorXd K = Eigen::VectorXd::Zero(Eigen::Index(np));
  for (std::size_t i = 0; i < np; ++i) {
    fit.K.push_back(std::exp(x(Eigen::Index(i))));
    B(Eigen::Index(i), 0) = 1.0 / plates[i].b;
    B(Eigen::Index(i), 1) = 1.0;
    K(Eigen::Index(i)) = fit.K.back();
  }
  const Eigen::Vector2d kk = B.colPivHouseholderQr().solve(K);
  fit.kc = kk(0);
  fit.kphi = kk(1);
  return fit;
}

}  // namespace scm
