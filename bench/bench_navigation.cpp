// Navigation filter cost: ns per IMU predict, per DVL update (3 rows) and per depth update (1 row)
// of our error-state EKF (fixed-size Eigen, allocation-free), beside the same 18-state maths written
// the textbook way with dynamic Eigen matrices (Eigen::MatrixXd, as robot_localization's filter
// does), on the same inputs in the same run. Median over blocks of calls, ours and the peer's
// blocks alternating so that both see the same machine load; each timed update follows an untimed
// predict.
//   bench_navigation            full run
//   bench_navigation --smoke    a few iterations (part of the test command)
// Lines `RESULT <what> <ns>` are read by bench/run_navigation_bench.py.
#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>
#include <vector>

#include "mvp/navigation/ekf.hpp"

#include "bench_stats.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using bench::median;
using mvp::Vector3;
constexpr int kN = mvp::kNavErrorStates;

Eigen::Matrix3d skew(const Vector3& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

// The same error-state model with heap-sized matrices, Joseph-form update, no gating or replay.
struct DenseEkf {
  Eigen::VectorXd p = Eigen::VectorXd::Zero(3), v = Eigen::VectorXd::Zero(3);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::VectorXd bg = Eigen::VectorXd::Zero(3), ba = Eigen::VectorXd::Zero(3);
  double s = 0.0, bd = 0.0;  // DVL scale factor, depth offset (the heading bias has no row here)
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(kN, kN) * 0.01;
  Eigen::MatrixXd Qc = Eigen::MatrixXd::Identity(kN, kN) * 1e-6;
  Vector3 omega = Vector3::Zero();
  double t = 0.0;

  void predict(double time_s, const Vector3& wm, const Vector3& fm) {
    const double dt = time_s - t;
    const Vector3 w = wm - Vector3(bg), f = fm - Vector3(ba);
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Vector3 a = R * f + Vector3(0, 0, mvp::kGravity);
    p += v * dt + 0.5 * Eigen::VectorXd(a) * dt * dt;
    v += Eigen::VectorXd(a) * dt;
    const double ang = (w * dt).norm();
    const Eigen::Quaterniond dq(Eigen::AngleAxisd(ang, ang > 0 ? Vector3((w * dt) / ang) : Vector3::UnitX()));
    q = (q * dq).normalized();
    Eigen::MatrixXd F = Eigen::MatrixXd::Identity(kN, kN);
    F.block(0, 3, 3, 3) = Eigen::Matrix3d::Identity() * dt;
    F.block(3, 6, 3, 3) = -R * skew(f) * dt;
    F.block(3, 12, 3, 3) = -R * dt;
    F.block(6, 6, 3, 3) = dq.toRotationMatrix().transpose();
    F.block(6, 9, 3, 3) = -Eigen::Matrix3d::Identity() * dt;
    P = F * P * F.transpose() + Qc * dt;
    P = 0.5 * (P + P.transpose());
    omega = w;
    t = time_s;
  }
  void correct(const Eigen::VectorXd& r, const Eigen::MatrixXd& H, const Eigen::MatrixXd& Rz) {
    const Eigen::MatrixXd S = H * P * H.transpose() + Rz;
    const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
    const Eigen::VectorXd dx = K * r;
    const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(kN, kN) - K * H;
    P = IKH * P * IKH.transpose() + K * Rz * K.transpose();
    p += dx.segment(0, 3);
    v += dx.segment(3, 3);
    const Vector3 th = dx.segment(6, 3);
    q = (q * Eigen::Quaterniond(1, 0.5 * th.x(), 0.5 * th.y(), 0.5 * th.z())).normalized();
    bg += dx.segment(9, 3);
    ba += dx.segment(12, 3);
    s += dx(15);
    bd += dx(17);
  }
  void update_dvl(const Vector3& z, const Vector3& arm) {
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Vector3 vb = R.transpose() * Vector3(v);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3, kN);
    const double k = 1.0 + s;
    const Vector3 h0 = vb + omega.cross(arm);
    H.block(0, 3, 3, 3) = k * R.transpose();
    H.block(0, 6, 3, 3) = k * skew(vb);
    H.block(0, 9, 3, 3) = k * skew(arm);
    H.col(15) = h0;
    const Eigen::VectorXd r = z - k * h0;
    correct(r, H, Eigen::MatrixXd::Identity(3, 3) * 1e-4);
  }
  void update_depth(double z, const Vector3& arm) {
    const Eigen::Matrix3d R = q.toRotationMatrix();
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, kN);
    H(0, 2) = 1.0;
    H.block(0, 6, 1, 3) = -R.row(2) * skew(arm);
    H(0, 17) = 1.0;
    Eigen::VectorXd r(1);
    r(0) = z - (p(2) + R.row(2).dot(arm) + bd);
    correct(r, H, Eigen::MatrixXd::Identity(1, 1) * 1e-4);
  }
};

// Median ns per call of two callables timed in alternating blocks (ours, peer, ours, ...), so that
// both see the same machine load.
template <class F, class G>
std::pair<double, double> paired_ns(int blocks, int per_block, F&& ours, G&& peer) {
  std::vector<double> a, b;
  for (int k = 0; k < blocks; ++k) {
    auto t0 = Clock::now();
    for (int i = 0; i < per_block; ++i) ours();
    auto t1 = Clock::now();
    a.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / per_block);
    t0 = Clock::now();
    for (int i = 0; i < per_block; ++i) peer();
    t1 = Clock::now();
    b.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / per_block);
  }
  return {median(a), median(b)};
}

// The same for updates, each preceded by an untimed step (a predict), so that every update meets a
// filter in its steady state rather than one squeezed by thousands of updates at one instant. Each
// update is timed alone (the clock's own cost, some tens of ns, is in both columns).
template <class P1, class F, class P2, class G>
std::pair<double, double> paired_update_ns(int blocks, int per_block, P1&& ours_prep, F&& ours,
                                           P2&& peer_prep, G&& peer) {
  std::vector<double> a, b;
  for (int k = 0; k < blocks; ++k) {
    double sa = 0.0, sb = 0.0;
    for (int i = 0; i < per_block; ++i) {
      ours_prep();
      const auto t0 = Clock::now();
      ours();
      const auto t1 = Clock::now();
      sa += std::chrono::duration<double, std::nano>(t1 - t0).count();
    }
    for (int i = 0; i < per_block; ++i) {
      peer_prep();
      const auto t0 = Clock::now();
      peer();
      const auto t1 = Clock::now();
      sb += std::chrono::duration<double, std::nano>(t1 - t0).count();
    }
    a.push_back(sa / per_block);
    b.push_back(sb / per_block);
  }
  return {median(a), median(b)};
}

}  // namespace

int main(int argc, char** argv) {
  const bool smoke = argc > 1 && std::strcmp(argv[1], "--smoke") == 0;
  const int blocks = smoke ? 3 : 41;
  const int per_block = smoke ? 20 : 2000;

  mvp::EkfSettings settings;
  settings.gating = false;  // same work every call (the peer has no gate either)
  settings.sensor(mvp::NavSensor::dvl).mount = mvp::Pose::from_rpy(Vector3(-0.3, 0.0, 0.1), Vector3::Zero());
  settings.sensor(mvp::NavSensor::depth).mount = mvp::Pose::from_rpy(Vector3(-0.4, 0.0, 0.0), Vector3::Zero());
  mvp::Ekf ekf(settings);
  ekf.initialise(mvp::EkfInitialState{});
  DenseEkf dense;
  const Vector3 arm_dvl(-0.3, 0.0, 0.1), arm_depth(-0.4, 0.0, 0.0);

  double t = 0.0;
  long k = 0;
  auto imu_at = [&](double time_s) {
    mvp::ImuSample s;
    s.time_s = time_s;
    // Near rest, consistent with the zero DVL velocity and zero depth fused below, so that both
    // filters stay in a steady state (inconsistent data drive P towards denormal numbers, slow).
    const double wobble = 1e-3 * std::sin(0.01 * static_cast<double>(k));
    s.angular_rate_rad_s = Vector3(wobble, -wobble, 0.5 * wobble);
    s.specific_force_m_s2 = Vector3(wobble, wobble, -mvp::kGravity);
    return s;
  };
  double sink = 0.0;
  double td = 0.0;
  const auto [ours_predict, dense_predict] = paired_ns(
      blocks, per_block,
      [&] {
        t += 0.005;
        ++k;
        sink += static_cast<double>(ekf.predict(imu_at(t)).status == mvp::Status::ok);
      },
      [&] {
        td += 0.005;
        const mvp::ImuSample s = imu_at(td);
        dense.predict(td, s.angular_rate_rad_s, s.specific_force_m_s2);
      });
  auto ours_step = [&] {
    t += 0.005;
    ++k;
    ekf.predict(imu_at(t));
  };
  auto dense_step = [&] {
    td += 0.005;
    const mvp::ImuSample s = imu_at(td);
    dense.predict(td, s.angular_rate_rad_s, s.specific_force_m_s2);
  };
  mvp::DvlMeasurement dvl;
  dvl.std_m_s = Vector3::Constant(0.01);
  const auto [ours_dvl, dense_dvl] = paired_update_ns(
      blocks, per_block, ours_step,
      [&] {
        dvl.time_s = t;
        sink += ekf.update_dvl(dvl).mahalanobis_sq;
      },
      dense_step, [&] { dense.update_dvl(Vector3::Zero(), arm_dvl); });
  mvp::DepthMeasurement depth;
  depth.pressure_Pa = settings.atmospheric_pressure_Pa;
  const auto [ours_depth, dense_depth] = paired_update_ns(
      blocks, per_block, ours_step,
      [&] {
        depth.time_s = t;
        sink += ekf.update_depth(depth).mahalanobis_sq;
      },
      dense_step, [&] { dense.update_depth(0.0, arm_depth); });

  std::printf("navigation EKF, 18-state error state: median ns per call (%d blocks x %d calls)\n",
              blocks, per_block);
  std::printf("%-14s %12s %22s %8s\n", "call", "ours (ns)", "dense MatrixXd (ns)", "ratio");
  auto row = [](const char* name, double ours, double peer) {
    std::printf("%-14s %12.0f %22.0f %8.2f\n", name, ours, peer, peer / ours);
  };
  row("predict", ours_predict, dense_predict);
  row("update_dvl", ours_dvl, dense_dvl);
  row("update_depth", ours_depth, dense_depth);
  std::printf("RESULT predict %.1f\nRESULT update_dvl %.1f\nRESULT update_depth %.1f\n", ours_predict,
              ours_dvl, ours_depth);
  std::printf("RESULT dense_predict %.1f\nRESULT dense_update_dvl %.1f\nRESULT dense_update_depth %.1f\n",
              dense_predict, dense_dvl, dense_depth);
  std::printf("(checksum %g; final position norms: ours %.3g m, dense %.3g m)\n", sink,
              ekf.position().norm(), dense.p.norm());
  return ekf.position().allFinite() && dense.p.allFinite() ? 0 : 1;
}
