#include "humanoid_mldof/walking/com_trajectory.h"

#include <algorithm>
#include <cmath>
#include <set>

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

namespace {

// The upper body's posture moves the CoM height off that of the half-sitting upper body (a bent
// chest lowers it by centimetres): adds the shift at each tick's posture (start_posture and
// the joint motions; the upper body is rigid on base_link, so the legs do not matter).
void addUpperBodyHeight(const FootstepPlan& plan, const model::RobotModel& model,
                        std::vector<double>* zc) {
  if (plan.start_posture.size() != static_cast<Eigen::Index>(model.numJoints())) return;
  const model::JointVector hs = model.halfSitting();
  std::vector<bool> leg(model.numJoints(), false);
  for (model::Side side : {model::Side::Left, model::Side::Right})
    for (int j : model.legJoints(side)) leg[static_cast<std::size_t>(j)] = true;
  const double hs_z = model.centerOfMass(hs).z();
  auto shift = [&](const model::JointVector& posture) {
    model::JointVector q = hs;
    for (std::size_t j = 0; j < leg.size(); ++j)
      if (!leg[j]) q[static_cast<Eigen::Index>(j)] = posture[static_cast<Eigen::Index>(j)];
    return model.centerOfMass(q).z() - hs_z;
  };
  double dz = shift(plan.start_posture);
  if (dz == 0.0 && plan.joint_motions.empty()) return;
  const int n = static_cast<int>(zc->size());
  int p = 0;
  const int num_phases = static_cast<int>(plan.phases.size());
  for (int i = 0; i < n; ++i) {
    while (p + 1 < num_phases && i >= plan.phases[p].tick_end) ++p;
    const bool moving = plan.phases[p].jointMotion() ||
                        (p > 0 && plan.phases[p - 1].jointMotion() && i == plan.phases[p].tick_begin);
    if (moving) dz = shift(plan.postureAtTick(i));
    (*zc)[i] += dz;
  }
}

}  // namespace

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

  // CoM height per tick: the model's standing posture at the waist height. During a waist
  // change, f(h) = comHeight(h) - h is interpolated through Chebyshev nodes (f is smooth, nearly
  // linear in h) instead of one FK per tick; elsewhere one FK per distinct height.
  std::vector<double> waist(n), zc(n), zdd(n, 0.0), zd(n, 0.0);
  double last_h = std::nan(""), last_zc = 0.0;
  for (int i = 0; i < n; ++i) waist[i] = plan.waistHeightAtTick(i);
  for (const Phase& ph : plan.phases) {
    if (ph.tick_end <= ph.tick_begin && K > 0) continue;
    const int end = ph.tick_end == K ? n : ph.tick_end;  // the last phase owns the last sample
    if (!ph.waistChange()) {
      for (int i = ph.tick_begin; i < end; ++i) {
        if (waist[i] != last_h) {
          last_h = waist[i];
          last_zc = comHeight(model, last_h);
        }
        zc[i] = last_zc;
      }
      continue;
    }
    constexpr int kNodes = 7;
    const double mid = 0.5 * (ph.waist_begin + ph.waist_end);
    const double half = 0.5 * (ph.waist_end - ph.waist_begin);
    double node[kNodes], fval[kNodes], weight[kNodes];
    for (int k = 0; k < kNodes; ++k) {
      const double a = M_PI * (2 * k + 1) / (2 * kNodes);
      node[k] = mid + half * std::cos(a);
      fval[k] = comHeight(model, node[k]) - node[k];
      weight[k] = (k % 2 ? -1.0 : 1.0) * std::sin(a);
    }
    for (int i = ph.tick_begin; i < end; ++i) {
      const double h = waist[i];
      double num = 0.0, den = 0.0, f = 0.0;
      bool at_node = false;
      for (int k = 0; k < kNodes && !at_node; ++k) {
        if (h == node[k]) {
          f = fval[k];
          at_node = true;
        } else {
          const double w = weight[k] / (h - node[k]);
          num += w * fval[k];
          den += w;
        }
      }
      zc[i] = h + (at_node ? f : num / den);
    }
    last_h = std::nan("");
  }
  addUpperBodyHeight(plan, model, &zc);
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
  std::set<const PreviewGains*> used;
  // Preview term -sum_j Gp(j) p_ref(i + j) of both axes, and the full control law.
  auto preview = [&](const PreviewGains& G, int i) {
    Eigen::Vector2d acc(0.0, 0.0);
    const double* gp = G.Gp.data();
    const Eigen::Vector2d* r = &ref[i + 1];
    for (int j = 0; j < N; ++j) acc -= gp[j] * r[j];
    return acc;
  };
  auto control = [&](const PreviewGains& G, const Eigen::Vector2d& pre, int axis, double S) {
    return -G.Gi * S - G.Gx.dot(x[axis]) + pre[axis];
  };
  for (int i = 0; i < n; ++i) {
    const double z_eff = zc[i] * g / (g + zdd[i]);
    const PreviewGains& G = cache->get(z_eff);
    const Eigen::Vector2d pre = preview(G, i);
    const Eigen::Vector2d pre_old = gains && gains != &G ? preview(*gains, i) : pre;
    double u[2];
    for (int a = 0; a < 2; ++a) {
      const double p = x[a](0) - z_eff / g * x[a](2);
      out.zmp_cart[i][a] = p;
      sum_e[a] += p - ref[i][a];
      if (!gains) {
        // Start at rest: initialise the error integral so that the jerk is zero (the truncated
        // preview sum does not cancel Gx x exactly away from the origin).
        u[a] = 0.0;
        sum_e[a] = control(G, pre, a, 0.0) / G.Gi;
      } else if (gains != &G) {
        // Bumpless switch: keep the jerk of the old gains at this tick, re-initialise the
        // error integral so that the new gains continue from it.
        u[a] = control(*gains, pre_old, a, sum_e[a]);
        sum_e[a] = 0.0;
        sum_e[a] = -(u[a] - control(G, pre, a, 0.0)) / G.Gi;
      } else {
        u[a] = control(G, pre, a, sum_e[a]);
      }
    }
    gains = &G;
    used.insert(&G);
    out.com[i] = Eigen::Vector3d(x[0](0), x[1](0), zc[i]);
    out.com_vel[i] = Eigen::Vector3d(x[0](1), x[1](1), zd[i]);
    out.com_acc[i] = Eigen::Vector3d(x[0](2), x[1](2), zdd[i]);
    out.support[i] = plan.supportAtTick(i);
    for (int a = 0; a < 2; ++a) x[a] = A * x[a] + b * u[a];
  }
  out.gain_sets = used.size();
  return out;
}

}  // namespace walking
}  // namespace humanoid_mldof
