// ZMP preview control (Kajita et al. 2003) on the cart-table model, per horizontal axis.
//
// State x = [c, c', c''] (CoM position, velocity, acceleration), input u = jerk, period T:
//   x(k+1) = A x(k) + b u(k),  p(k) = c x(k),  c = [1, 0, -z_c/g].
// Augmented (incremental) system with state [e(k); dx(k)]:
//   At = [[1, cA], [0, A]],  bt = [cb; b],  Qt = diag(Qe, Qx I3),  R.
// P solves the DARE  P = At' P At - At' P bt (R + bt' P bt)^-1 bt' P At + Qt  (iterated to
// convergence at start-up, no tabulated gains). Gains [Gi, Gx] = (R + bt'Pbt)^-1 bt' P At,
// preview gains Gp(1) = -Gi, Gp(j) = (R + bt'Pbt)^-1 bt' X(j-1), X(1) = -Ac' P [1 0 0 0]',
// X(j) = Ac' X(j-1), Ac = At - bt [Gi Gx]. Control:
//   u(k) = -Gi sum_{i<=k} e(i) - Gx x(k) - sum_{j=1..N} Gp(j) p_ref(k+j).
#pragma once

#include <map>
#include <memory>
#include <mutex>

#include <Eigen/Core>

#include "humanoid_mldof/walking/walking_config.h"

namespace humanoid_mldof {
namespace walking {

struct PreviewGains {
  double zc = 0.0;  // CoM height the gains are for [m]
  double Gi = 0.0;
  Eigen::RowVector3d Gx = Eigen::RowVector3d::Zero();
  Eigen::VectorXd Gp;                           // Gp(j), j = 1..N stored at index j-1
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();  // DARE solution
  int riccati_iterations = 0;
  // The augmented system the gains were designed for (kept for tests and diagnostics).
  Eigen::Matrix4d At = Eigen::Matrix4d::Zero();
  Eigen::Vector4d bt = Eigen::Vector4d::Zero();
  Eigen::Matrix4d Qt = Eigen::Matrix4d::Zero();
  double R = 0.0;
};

/// Cart-table discrete model for CoM height zc.
void cartTableModel(double zc, double dt, double gravity, Eigen::Matrix3d* A, Eigen::Vector3d* b,
                    Eigen::RowVector3d* c);

/// Solves the DARE of the augmented system and derives the gains. Throws WalkingError when zc
/// is not positive/finite or the iteration does not converge.
PreviewGains computePreviewGains(double zc, const WalkingConfig& config);

/// Relative DARE residual ||P - Ric(P)||_F / ||P||_F of a solution.
double dareResidual(const PreviewGains& gains);
/// Spectral radius of the closed loop At - bt [Gi Gx].
double closedLoopSpectralRadius(const PreviewGains& gains);

/// Gain schedule over the CoM height: gains for each distinct height (rounded to
/// config.gain_height_quantum) are computed once and cached by value. Thread-safe (a node
/// generates walks on several threads with one generator); the references stay valid.
class PreviewGainCache {
 public:
  explicit PreviewGainCache(const WalkingConfig& config) : config_(config) {}
  /// Gains for the quantised zc (computed on first use).
  const PreviewGains& get(double zc);
  std::size_t size() const;

 private:
  WalkingConfig config_;
  mutable std::mutex mutex_;
  std::map<long, std::unique_ptr<PreviewGains>> cache_;
};

}  // namespace walking
}  // namespace humanoid_mldof
