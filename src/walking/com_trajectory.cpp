#include "humanoid_mldof/walking/com_trajectory.h"

#include <algorithm>
#include <cmath>

namespace humanoid_mldof {
namespace walking {

double CoMTrajectory::maxZmpTrackingError() const {
  double worst = 0.0;
  for (std::size_t i = 0; i < zmp_cart.size(); ++i)
    worst = std::max(worst, (zmp_cart[i] - zmp_ref[i]).norm());
  return worst;
}

double comHeight(const model::RobotModel& model, double waist_height) {
  return model.centerOfMass(model.standingPosture(waist_height)).z() + waist_height;
}

CoMTrajectory generateCoM(const FootstepPlan& plan, const model::RobotModel& model,
                          const WalkingConfig& config) {
  PreviewGainCache cache(config);
  return generateCoM(plan, model, config, &cache);
}

CoMTrajectory generateCoM(const FootstepPlan& plan, const model::RobotModel& model,
                          const WalkingConfig& config, PreviewGainCache* cache) {
  config.validate("walking config");
  const int K = plan.num_ticks;
  const int n = K + 1;
  const int N = config.previewSamples();
  const double dt = config.dt, g = config.gravity;

  // ZMP reference over the motion and the preview horizon beyond it (final value held).
  std::vector<Eigen::Vector2d> ref(n + N);
  for (int i = 0; i < n + N; ++i) ref[i] = plan.zmpReferenceAtTick(std::min(i, K));

  // CoM height per tick (the model's standing posture at the waist height; FK only when the
  // waist moves), its second derivative, and the cart-table's effective height.
  std::vector<double> waist(n), zc(n), zdd(n, 0.0), zd(n, 0.0);
  double last_h = std::nan(""), last_zc = 0.0;
  for (int i = 0; i < n; ++i) {
    waist[i] = plan.waistHeightAtTick(i);
    if (waist[i] != last_h) {
      last_h = waist[i];
      last_zc = comHeight(model, last_h);
    }
    zc[i] = last_zc;
  }
  for (int i = 1; i + 1 < n; ++i) {
    zd[i] = (zc[i + 1] - zc[i - 1]) / (2.0 * dt);
    zdd[i] = (zc[i + 1] - 2.0 * zc[i] + zc[i - 1]) / (dt * dt);
  }

  CoMTrajectory out;
  out.dt = dt;
  out.com.resize(n);
  out.com_vel.resize(n);
  out.com_acc.resize(n);
  out.zmp_ref.assign(ref.begin(), ref.begin() + n);
  out.zmp_cart.resize(n);
  out.support.resize(n);
  out.waist_height = waist;

  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  Eigen::RowVector3d c_unused;
  cartTableModel(1.0, dt, g, &A, &b, &c_unused);

  // Per axis (x, y): state [c, c', c''] starting at rest over the initial ZMP reference.
  Eigen::Vector3d x[2] = {Eigen::Vector3d(ref[0].x(), 0, 0), Eigen::Vector3d(ref[0].y(), 0, 0)};
  double sum_e[2] = {0.0, 0.0};
  const PreviewGains* gains = nullptr;
  auto control = [&](const PreviewGains& G, int i, int axis, double S) {
    double u = -G.Gi * S - G.Gx.dot(x[axis]);
    const double* gp = G.Gp.data();
    for (int j = 1; j <= N; ++j) u -= gp[j - 1] * ref[i + j][axis];
    return u;
  };
  for (int i = 0; i < n; ++i) {
    const double z_eff = zc[i] * g / (g + zdd[i]);
    const PreviewGains& G = cache->get(z_eff);
    double u[2];
    for (int a = 0; a < 2; ++a) {
      const double p = x[a](0) - z_eff / g * x[a](2);
      out.zmp_cart[i][a] = p;
      sum_e[a] += p - ref[i][a];
      if (!gains) {
        // Start at rest: initialise the error integral so that the jerk is zero (the truncated
        // preview sum does not cancel Gx x exactly away from the origin).
        u[a] = 0.0;
        sum_e[a] = control(G, i, a, 0.0) / G.Gi;
      } else if (gains != &G) {
        // Bumpless switch: keep the jerk of the old gains at this tick, re-initialise the
        // error integral so that the new gains continue from it.
        u[a] = control(*gains, i, a, sum_e[a]);
        sum_e[a] = 0.0;
        sum_e[a] = -(u[a] - control(G, i, a, 0.0)) / G.Gi;
      } else {
        u[a] = control(G, i, a, sum_e[a]);
      }
    }
    gains = &G;
    out.com[i] = Eigen::Vector3d(x[0](0), x[1](0), zc[i]);
    out.com_vel[i] = Eigen::Vector3d(x[0](1), x[1](1), zd[i]);
    out.com_acc[i] = Eigen::Vector3d(x[0](2), x[1](2), zdd[i]);
    out.support[i] = plan.supportAtTick(i);
    for (int a = 0; a < 2; ++a) x[a] = A * x[a] + b * u[a];
  }
  out.gain_sets = cache->size();
  return out;
}

}  // namespace walking
}  // namespace humanoid_mldof
