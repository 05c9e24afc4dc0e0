#include "humanoid_mldof/walking/preview_control.h"

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "humanoid_mldof/walking/walking_error.h"

namespace humanoid_mldof {
namespace walking {

void cartTableModel(double zc, double dt, double gravity, Eigen::Matrix3d* A, Eigen::Vector3d* b,
                    Eigen::RowVector3d* c) {
  *A << 1, dt, dt * dt / 2, 0, 1, dt, 0, 0, 1;
  *b << dt * dt * dt / 6, dt * dt / 2, dt;
  *c << 1, 0, -zc / gravity;
}

namespace {

// One step of the Riccati recursion: Ric(P) = At'P At - At'P bt (R + bt'P bt)^-1 bt'P At + Qt.
Eigen::Matrix4d riccati(const Eigen::Matrix4d& P, const Eigen::Matrix4d& At,
                        const Eigen::Vector4d& bt, const Eigen::Matrix4d& Qt, double R) {
  const Eigen::RowVector4d btPAt = bt.transpose() * P * At;
  const double s = R + bt.dot(P * bt);
  Eigen::Matrix4d next = At.transpose() * P * At - btPAt.transpose() * btPAt / s + Qt;
  return 0.5 * (next + next.transpose());  // keep it symmetric against round-off drift
}

}  // namespace

PreviewGains computePreviewGains(double zc, const WalkingConfig& config) {
  if (!std::isfinite(zc) || zc <= 0.0)
    throw WalkingError("preview control: CoM height must be positive and finite (got " +
                       std::to_string(zc) + ")");
  PreviewGains g;
  g.zc = zc;
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  Eigen::RowVector3d c;
  cartTableModel(zc, config.dt, config.gravity, &A, &b, &c);
  g.At.setZero();
  g.At(0, 0) = 1.0;
  g.At.block<1, 3>(0, 1) = c * A;
  g.At.block<3, 3>(1, 1) = A;
  g.bt(0) = c * b;
  g.bt.tail<3>() = b;
  g.Qt.setZero();
  g.Qt(0, 0) = config.Qe;
  g.Qt.block<3, 3>(1, 1) = config.Qx * Eigen::Matrix3d::Identity();
  g.R = config.R;

  // Structured doubling (SDA): H_k converges quadratically to the DARE solution, then the
  // plain Riccati recursion polishes it until it stops changing.
  Eigen::Matrix4d Ak = g.At, Gk = g.bt * g.bt.transpose() / g.R, Hk = g.Qt;
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  int it = 0;
  for (; it < 64; ++it) {
    const Eigen::Matrix4d W = (I + Gk * Hk).inverse();
    const Eigen::Matrix4d AW = Ak * W;
    const Eigen::Matrix4d H_next = Hk + Ak.transpose() * Hk * W * Ak;
    Gk = Gk + AW * Gk * Ak.transpose();
    Ak = AW * Ak;
    const double change = (H_next - Hk).norm();
    Hk = 0.5 * (H_next + H_next.transpose());
    if (change <= 1e-14 * Hk.norm()) break;
  }
  Eigen::Matrix4d P = Hk;
  if (!P.allFinite()) P = g.Qt;  // fall back to the plain recursion from Qt
  const int max_iterations = 200000;
  for (int k = 0;; ++k, ++it) {
    if (k == max_iterations)
      throw WalkingError("preview control: the Riccati iteration did not converge for z_c = " +
                         std::to_string(zc));
    const Eigen::Matrix4d next = riccati(P, g.At, g.bt, g.Qt, g.R);
    const double change = (next - P).norm();
    P = next;
    if (change <= 1e-13 * P.norm()) break;
  }
  g.P = P;
  g.riccati_iterations = it + 1;

  const double s = g.R + g.bt.dot(P * g.bt);
  const Eigen::RowVector4d K = g.bt.transpose() * P * g.At / s;
  g.Gi = K(0);
  g.Gx = K.tail<3>();
  const Eigen::Matrix4d Ac = g.At - g.bt * K;
  const int N = config.previewSamples();
  g.Gp.resize(N);
  g.Gp(0) = -g.Gi;
  Eigen::Vector4d X = -Ac.transpose() * P * Eigen::Vector4d::UnitX();
  for (int j = 1; j < N; ++j) {
    g.Gp(j) = g.bt.dot(X) / s;
    X = Ac.transpose() * X;
  }
  return g;
}

double dareResidual(const PreviewGains& g) {
  return (g.P - riccati(g.P, g.At, g.bt, g.Qt, g.R)).norm() / g.P.norm();
}

double closedLoopSpectralRadius(const PreviewGains& g) {
  Eigen::RowVector4d K;
  K << g.Gi, g.Gx;
  const Eigen::Matrix4d Ac = g.At - g.bt * K;
  return Ac.eigenvalues().cwiseAbs().maxCoeff();
}

std::size_t PreviewGainCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cache_.size();
}

const PreviewGains& PreviewGainCache::get(double zc) {
  const long key = std::lround(zc / config_.gain_height_quantum);
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = cache_.find(key);
  if (it == cache_.end()) {
    auto g = std::make_unique<PreviewGains>(
        computePreviewGains(key * config_.gain_height_quantum, config_));
    it = cache_.emplace(key, std::move(g)).first;
  }
  return *it->second;
}

}  // namespace walking
}  // namespace humanoid_mldof
