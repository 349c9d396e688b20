#include "mvp/calibration/sensor_calibration.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "fit_support.hpp"
#include "mvp/core/error.hpp"

namespace mvp {
namespace {

using Mat39 = Eigen::Matrix<double, 3, 9>;
using Mat3x21 = Eigen::Matrix<double, 3, 21>;  // [f (3×9) | g (3×9) | h (3×3)]

// ---- input checks ------------------------------------------------------------------------------

using fit_support::need_increasing;
using fit_support::need_rows;

// ---- the attitude source at any time ---------------------------------------------------------------

class AttitudeInterpolator {
 public:
  explicit AttitudeInterpolator(const AttitudeTrack& a) : a_(a) {
    q_.reserve(static_cast<std::size_t>(a.time_s.size()));
    for (Eigen::Index i = 0; i < a.time_s.size(); ++i)
      q_.push_back(quaternion_from_euler(a.rpy_rad.row(i).transpose()));
    for (std::size_t i = 1; i < q_.size(); ++i)  // same hemisphere for slerp
      if (q_[i].dot(q_[i - 1]) < 0.0) q_[i].coeffs() = -q_[i].coeffs();
  }
  /// R (body → NED) and ω at t; false outside the track.
  bool at(double t, Matrix3& R, Vector3& w) const {
    const Eigen::VectorXd& ts = a_.time_s;
    if (!(t >= ts[0] && t <= ts[ts.size() - 1])) return false;
    const auto it = std::upper_bound(ts.data(), ts.data() + ts.size(), t);
    Eigen::Index k = std::max<Eigen::Index>(0, (it - ts.data()) - 1);
    if (k >= ts.size() - 1) k = ts.size() - 2;
    const double h = ts[k + 1] - ts[k];
    const double a = std::clamp((t - ts[k]) / h, 0.0, 1.0);
    if (h > 1.0) return false;  // a gap in the attitude source
    R = q_[static_cast<std::size_t>(k)].slerp(a, q_[static_cast<std::size_t>(k + 1)]).toRotationMatrix();
    w = (1.0 - a) * a_.rate_rad_s.row(k).transpose() + a * a_.rate_rad_s.row(k + 1).transpose();
    return true;
  }

 private:
  const AttitudeTrack& a_;
  std::vector<Quaternion> q_;
};

// ---- the dead-reckoning integrals, linear in vec(R_m), r_d and δ − δ₀ ------------------------------

Mat39 outer(const Matrix3& A, const Vector3& v) {
  Mat39 f;
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) f(i, 3 * a + b) = A(i, a) * v[b];
  return f;
}

/// Cumulative integrals over each segment of DVL data, in stamp time u, with the attitude taken at
/// the true time u − δ₀:  f = R ⊗ v_d,  g = R[ω]× ⊗ v_d,  h = R[ω]×. The integral of h is exact
/// without the gyro: ∫ R [ω]× dt = ∫ Ṙ dt = R(t) − R(t₀), so the lever arm's velocity ω × r_d
/// integrates to the change of R r_d, free of the gyro's bias (a turn-on bias of 1e-3 rad/s on
/// the DVL's 0.3 m lever arm is 0.3 mm/s, which the pitch would take for forward speed leaking
/// into vertical: 0.02° at 0.75 m/s); g (the time offset's Jacobian only) keeps the gyro's ω.
class DeadReckoning {
 public:
  DeadReckoning(const DvlTrack& dvl, const AttitudeInterpolator& att, double delta0, double max_gap_s) {
    Matrix3 R;
    Vector3 w;
    Matrix3 R_start = Matrix3::Identity();
    for (Eigen::Index k = 0; k < dvl.time_s.size(); ++k) {
      const double u = dvl.time_s[k];
      if (!att.at(u - delta0, R, w)) continue;
      const Vector3 v = dvl.velocity_m_s.row(k).transpose();
      Mat3x21 s;
      s.block<3, 9>(0, 0) = outer(R, v);
      const Matrix3 Rw = R * skew(w);
      s.block<3, 9>(0, 9) = outer(Rw, v);
      s.block<3, 3>(0, 18) = Rw;
      const bool start = u_.empty() || u - u_.back() > max_gap_s;
      if (start) {
        segment_start_.push_back(static_cast<int>(u_.size()));
        cum_.push_back(Mat3x21::Zero());
        R_start = R;
      } else {
        const double dt = u - u_.back();
        cum_.push_back(cum_.back() + 0.5 * dt * (f_.back() + s));
        cum_.back().block<3, 3>(0, 18) = R - R_start;  // exact: ∫ R [ω]× dt = R − R₀
      }
      u_.push_back(u);
      f_.push_back(s);
      seg_.push_back(static_cast<int>(segment_start_.size()) - 1);
    }
  }
  int segments() const { return static_cast<int>(segment_start_.size()); }
  /// The integrals C(x) and integrand F(x) at stamp time x; the segment, or −1 outside the data.
  int at(double x, Mat3x21& C, Mat3x21& F) const {
    if (u_.empty() || x < u_.front() || x > u_.back()) return -1;
    auto it = std::upper_bound(u_.begin(), u_.end(), x);
    std::size_t k = static_cast<std::size_t>(std::max<long>(0, (it - u_.begin()) - 1));
    if (k + 1 >= u_.size()) k = u_.size() - 2;
    if (seg_[k] != seg_[k + 1]) {  // in a gap between segments (or at a segment's last sample)
      if (x == u_[k]) {
        C = cum_[k];
        F = f_[k];
        return seg_[k];
      }
      return -1;
    }
    const double h = u_[k + 1] - u_[k];
    const double d = x - u_[k];
    const Mat3x21 slope = (f_[k + 1] - f_[k]) / h;
    C = cum_[k] + d * f_[k] + 0.5 * d * d * slope;
    F = f_[k] + d * slope;
    // R − R₀ between the samples: linear (its chord error in 0.2 s of a 0.2 rad/s turn is 5e-4 of r_d).
    C.block<3, 3>(0, 18) = cum_[k].block<3, 3>(0, 18) + (d / h) * (cum_[k + 1].block<3, 3>(0, 18) - cum_[k].block<3, 3>(0, 18));
    return seg_[k];
  }
  /// Median DVL sample interval, s.
  double median_dt() const {
    std::vector<double> d;
    for (std::size_t k = 1; k < u_.size(); ++k)
      if (seg_[k] == seg_[k - 1]) d.push_back(u_[k] - u_[k - 1]);
    if (d.empty()) return 0.2;
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    return d[d.size() / 2];
  }

 private:
  std::vector<double> u_;
  std::vector<Mat3x21> f_, cum_;
  std::vector<int> seg_, segment_start_;
};

/// The dead-reckoned displacement (integral of the CG velocity) is linear in the DVL's true mount
/// R_m = R_f R_q, its lever arm r_d and, to first order, in ε = δ − δ₀:
///   P = (C_f m − ε C_g m + ε F_f m) / (1 + s) − C_h r_d,   m = vec(R_m) (row-major),
/// so each residual keeps only the rows it needs of A = C_f and B = F_f − C_g with R_f folded in
/// (A m = A' vec(R_q)): the Jacobians then cost a few dozen operations per residual instead of
/// the 3 × 21 integrals cast to Jets (the fit's time was in them).
template <int Rows>
struct Displacement {
  Eigen::Matrix<double, Rows, 9> A, B;  // against vec(R_q), row-major
  Eigen::Matrix<double, Rows, 3> H;     // C_h: against r_d

  static Displacement from(const Mat3x21& C, const Mat3x21& F, const Matrix3& Rf, int first_row) {
    Displacement d;
    const Eigen::Matrix<double, Rows, 9> a = C.block<Rows, 9>(first_row, 0);
    const Eigen::Matrix<double, Rows, 9> b = F.block<Rows, 9>(first_row, 0) - C.block<Rows, 9>(first_row, 9);
    // A'(i, 3c + b) = Σ_a A(i, 3a + b) R_f(a, c)
    for (int i = 0; i < Rows; ++i)
      for (int c = 0; c < 3; ++c)
        for (int bb = 0; bb < 3; ++bb) {
          double sa = 0.0, sb = 0.0;
          for (int aa = 0; aa < 3; ++aa) {
            sa += a(i, 3 * aa + bb) * Rf(aa, c);
            sb += b(i, 3 * aa + bb) * Rf(aa, c);
          }
          d.A(i, 3 * c + bb) = sa;
          d.B(i, 3 * c + bb) = sb;
        }
    d.H = C.block<Rows, 3>(first_row, 18);
    return d;
  }
  Displacement operator-(const Displacement& o) const {
    Displacement d;
    d.A = A - o.A;
    d.B = B - o.B;
    d.H = H - o.H;
    return d;
  }
  template <typename T>
  Eigen::Matrix<T, Rows, 1> operator()(const T* qe, const T* s, const T* rd, const T* delta, double delta0) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(qe);
    const Eigen::Matrix<T, 3, 3> Rq = q.toRotationMatrix();
    Eigen::Matrix<T, 9, 1> m;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m[3 * a + b] = Rq(a, b);
    const T eps = delta[0] - T(delta0);
    const Eigen::Matrix<T, Rows, 1> am = A.template cast<T>() * m;
    const Eigen::Matrix<T, Rows, 1> bm = B.template cast<T>() * m;
    const Eigen::Matrix<T, 3, 1> r(rd[0], rd[1], rd[2]);
    return (am + eps * bm) / (T(1.0) + s[0]) - H.template cast<T>() * r;
  }
};

struct FixResidual {
  Displacement<2> P;              // north, east
  Eigen::Matrix<double, 2, 3> R;  // the attitude at the fix, its north and east rows
  Eigen::Vector2d ref;
  double sigma, delta0;
  double a = 0.0;  // weight of the later knot of the dead-reckoning error (linear between knots)
  template <typename T>
  bool operator()(const T* qe, const T* s, const T* rd, const T* delta, const T* ra, const T* p0,
                  const T* b0, const T* b1, T* r) const {
    const Eigen::Matrix<T, 2, 1> p = P(qe, s, rd, delta, delta0);
    const Eigen::Matrix<T, 3, 1> arm(ra[0], ra[1], ra[2]);
    const Eigen::Matrix<T, 2, 1> lever = R.cast<T>() * arm;
    for (int i = 0; i < 2; ++i) {
      const T walk = T(1.0 - a) * b0[i] + T(a) * b1[i];
      r[i] = (p0[i] + p[i] + lever[i] + walk - T(ref[i])) / T(sigma);
    }
    return true;
  }
};

/// The dead-reckoning error's random walk between knots: b_k − b_{k−1} ~ N(0, q Δt) per axis.
struct WalkPrior {
  double sigma;
  template <typename T>
  bool operator()(const T* b0, const T* b1, T* r) const {
    r[0] = (b1[0] - b0[0]) / T(sigma);
    r[1] = (b1[1] - b0[1]) / T(sigma);
    return true;
  }
};

struct DepthWindowResidual {
  Displacement<1> dP;  // the vertical displacement over the window (end minus start)
  double lever;        // (R_b r_p − R_a r_p)_z, m
  double dd, sigma, delta0;
  template <typename T>
  bool operator()(const T* qe, const T* s, const T* rd, const T* delta, const T* k, T* r) const {
    const Eigen::Matrix<T, 1, 1> dz = dP(qe, s, rd, delta, delta0);
    r[0] = (T(dd) - (T(1.0) + k[0]) * (dz[0] + T(lever))) / T(sigma);
    return true;
  }
};

struct DepthZeroResidual {
  Matrix3 R;
  Vector3 port;
  double z_ref, depth, sigma_d, sigma_h;
  template <typename T>
  bool operator()(const T* ra, const T* b, const T* k, T* r) const {
    const Eigen::Matrix<T, 3, 1> d = port.cast<T>() - Eigen::Matrix<T, 3, 1>(ra[0], ra[1], ra[2]);
    const T z_port = T(z_ref) + (R.cast<T>() * d)[2];
    const T sigma = ceres::sqrt(T(sigma_d * sigma_d) + (T(1.0) + k[0]) * (T(1.0) + k[0]) * T(sigma_h * sigma_h));
    r[0] = (T(depth) - (T(1.0) + k[0]) * z_port - b[0]) / sigma;
    return true;
  }
};

struct RotationPrior {
  double sigma;
  template <typename T>
  bool operator()(const T* qe, T* r) const {
    const T sign = qe[3] < T(0.0) ? T(-1.0) : T(1.0);
    for (int i = 0; i < 3; ++i) r[i] = T(2.0) * sign * qe[i] / T(sigma);
    return true;
  }
};

template <int N>
struct VectorPrior {
  Eigen::Matrix<double, N, 1> centre;
  double sigma;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int i = 0; i < N; ++i) r[i] = (x[i] - T(centre[i])) / T(sigma);
    return true;
  }
};

using fit_support::make_loss;

/// The parameter blocks.
struct Unknowns {
  double qe[4] = {0.0, 0.0, 0.0, 1.0};  // Eigen order x y z w
  double s = 0.0;
  Vector3 rd = Vector3::Zero();
  double delta = 0.0;
  std::vector<Vector3> ra;
  double b = 0.0, k = 0.0;
  std::vector<Eigen::Vector2d> p0;
  std::vector<Eigen::Vector2d> knots;  // the dead-reckoning error at the knots (Data::knot_*)
};

/// The fixes, depth windows and depth zeros, linearised about δ₀.
struct Data {
  std::vector<FixResidual> fixes;
  std::vector<int> fix_source, fix_segment, fix_index;
  std::vector<int> fix_knot;           // the earlier knot of each fix (global index)
  std::vector<int> knot_segment;       // per knot; the first knot of each segment is held at 0
  double walk_sigma = 0.0;             // 1σ per axis of a knot-to-knot step, m
  std::vector<DepthWindowResidual> windows;
  std::vector<double> window_time;
  std::vector<DepthZeroResidual> zeros;
  std::vector<int> zero_source;
  std::vector<double> zero_time;
  int segments = 0;
};

double interp(const Eigen::VectorXd& t, const Eigen::VectorXd& y, double x, double max_gap, bool& ok) {
  ok = false;
  if (t.size() < 2 || x < t[0] || x > t[t.size() - 1]) return 0.0;
  auto it = std::upper_bound(t.data(), t.data() + t.size(), x);
  Eigen::Index k = std::max<Eigen::Index>(0, (it - t.data()) - 1);
  if (k >= t.size() - 1) k = t.size() - 2;
  if (t[k + 1] - t[k] > max_gap) return 0.0;
  ok = true;
  const double a = (x - t[k]) / (t[k + 1] - t[k]);
  return (1.0 - a) * y[k] + a * y[k + 1];
}

Data linearise(const AttitudeTrack& attitude, const AttitudeInterpolator& att, const DvlTrack& dvl,
               const std::vector<PositionFixes>& refs, const DepthTrack* depth,
               const SensorCalibrationOptions& o, double delta0) {
  Data d;
  const DeadReckoning dr(dvl, att, delta0, o.max_dvl_gap_s);
  d.segments = dr.segments();
  const Matrix3 Rf = dvl.mount.rotation();
  Mat3x21 C, F;
  Matrix3 R;
  Vector3 w;
  for (std::size_t s = 0; s < refs.size(); ++s) {
    const PositionFixes& ref = refs[s];
    for (Eigen::Index j = 0; j < ref.time_s.size(); ++j) {
      const double t = ref.time_s[j];
      const int seg = dr.at(t + delta0, C, F);
      if (seg < 0 || !att.at(t, R, w)) continue;
      FixResidual fr{Displacement<2>::from(C, F, Rf, 0), R.topRows<2>(),
                     ref.position_ned_m.row(j).head<2>().transpose(), ref.horizontal_std_m[j], delta0};
      d.fixes.push_back(fr);
      d.fix_source.push_back(static_cast<int>(s));
      d.fix_segment.push_back(seg);
      d.fix_index.push_back(static_cast<int>(j));
      if (depth && ref.height_std_m.size() == ref.time_s.size() && std::isfinite(ref.height_std_m[j]) &&
          ref.height_std_m[j] > 0.0) {
        bool ok = false;
        const double dm = interp(depth->time_s, depth->depth_m, t, 1.0, ok);
        if (ok) {
          d.zeros.push_back(DepthZeroResidual{R, depth->lever_arm_m, ref.position_ned_m(j, 2) - o.surface_z_m, dm,
                                              depth->noise_m, ref.height_std_m[j]});
          d.zero_source.push_back(static_cast<int>(s));
          d.zero_time.push_back(t);
        }
      }
    }
  }
  (void)attitude;
  // Knots of the dead-reckoning error's random walk, every knot_spacing_s over each segment's
  // fixes: the DVL's and the attitude's white noise integrate into a walk the fixes would
  // otherwise take for a mounting error (and their σ for independent evidence).
  {
    const double spacing = o.knot_spacing_s;
    std::vector<double> first(static_cast<std::size_t>(d.segments), kInf), last(first.size(), -kInf);
    for (std::size_t i = 0; i < d.fixes.size(); ++i) {
      const auto seg = static_cast<std::size_t>(d.fix_segment[i]);
      const double t = refs[static_cast<std::size_t>(d.fix_source[i])].time_s[d.fix_index[i]];
      first[seg] = std::min(first[seg], t);
      last[seg] = std::max(last[seg], t);
    }
    std::vector<int> base(first.size(), 0);
    for (std::size_t seg = 0; seg < first.size(); ++seg) {
      base[seg] = static_cast<int>(d.knot_segment.size());
      const int n = std::isfinite(first[seg]) && spacing > 0.0
                        ? static_cast<int>(std::ceil((last[seg] - first[seg]) / spacing)) + 1 : 1;
      for (int k = 0; k < std::max(1, n); ++k) d.knot_segment.push_back(static_cast<int>(seg));
    }
    for (std::size_t i = 0; i < d.fixes.size(); ++i) {
      const auto seg = static_cast<std::size_t>(d.fix_segment[i]);
      const double t = refs[static_cast<std::size_t>(d.fix_source[i])].time_s[d.fix_index[i]];
      const int n_seg = (seg + 1 < base.size() ? base[seg + 1] : static_cast<int>(d.knot_segment.size())) - base[seg];
      if (n_seg <= 1 || spacing <= 0.0) {
        d.fix_knot.push_back(base[seg]);
        d.fixes[i].a = 0.0;
        continue;
      }
      const double u = (t - first[seg]) / spacing;
      const int k = std::min(n_seg - 2, static_cast<int>(std::floor(u)));
      d.fix_knot.push_back(base[seg] + k);
      d.fixes[i].a = std::clamp(u - k, 0.0, 1.0);
    }
    double speed = 0.0;
    {
      std::vector<double> v;
      for (Eigen::Index k = 0; k < dvl.velocity_m_s.rows(); ++k) v.push_back(dvl.velocity_m_s.row(k).norm());
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      speed = v[v.size() / 2];
    }
    const double dt = dr.median_dt();
    const double q = (dvl.noise_m_s * dvl.noise_m_s + std::pow(speed * attitude.heading_noise_rad, 2)) * dt;
    d.walk_sigma = std::max(1e-6, o.walk_scale * std::sqrt(q * spacing));
  }
  if (depth) {
    const double dt = dr.median_dt();
    const Eigen::VectorXd& td = depth->time_s;
    Eigen::Index i = 0;
    Mat3x21 Ca, Fa, Cb, Fb;
    Matrix3 Ra, Rb;
    while (i < td.size()) {
      Eigen::Index j = i + 1;
      while (j < td.size() && td[j] < td[i] + o.depth_window_s) ++j;
      if (j >= td.size()) break;
      const int sa = dr.at(td[i] + delta0, Ca, Fa);
      const int sb = dr.at(td[j] + delta0, Cb, Fb);
      if (sa >= 0 && sa == sb && td[j] - td[i] < 3.0 * o.depth_window_s && att.at(td[i], Ra, w) && att.at(td[j], Rb, w)) {
        // Speed over the window for the attitude-noise term: |ΔP| / Δt with the file mount.
        const double T = td[j] - td[i];
        const Vector3 dp = ((Cb - Ca).block<3, 9>(0, 0)) * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(
                                                               Matrix3(Rf.transpose()).data());
        const double speed = dp.norm() / T;
        const double var = 2.0 * depth->noise_m * depth->noise_m +
                           (dvl.noise_m_s * dvl.noise_m_s +
                            std::pow(speed * attitude.roll_pitch_noise_rad, 2)) * dt * T;
        d.windows.push_back(DepthWindowResidual{Displacement<1>::from(Cb, Fb, Rf, 2) - Displacement<1>::from(Ca, Fa, Rf, 2),
                                                (Rb * depth->lever_arm_m - Ra * depth->lever_arm_m).z(),
                                                depth->depth_m[j] - depth->depth_m[i], std::sqrt(var), delta0});
        d.window_time.push_back(td[j]);
      }
      i = j + 1;
    }
  }
  return d;
}

struct Built {
  std::unique_ptr<ceres::Problem> problem;
  std::vector<ceres::ResidualBlockId> fix_ids, window_ids, zero_ids;
};

Built build(Data& data, Unknowns& x, const DvlTrack& dvl, const std::vector<PositionFixes>& refs,
            const SensorCalibrationOptions& o, bool calibrate) {
  Built b;
  ceres::Problem::Options po;
  b.problem = std::make_unique<ceres::Problem>(po);
  ceres::Problem& p = *b.problem;
  auto loss = [&]() { return make_loss(o.loss, o.loss_scale).release(); };
  if (x.knots.size() != data.knot_segment.size()) x.knots.assign(data.knot_segment.size(), Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i < data.fixes.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<FixResidual, 2, 4, 1, 3, 1, 3, 2, 2, 2>(new FixResidual(data.fixes[i]));
    const auto k = static_cast<std::size_t>(data.fix_knot[i]);
    const std::size_t k1 = k + 1 < x.knots.size() && data.knot_segment[k + 1] == data.knot_segment[k] ? k + 1 : k;
    b.fix_ids.push_back(p.AddResidualBlock(cost, loss(), x.qe, &x.s, x.rd.data(), &x.delta,
                                           x.ra[static_cast<std::size_t>(data.fix_source[i])].data(),
                                           x.p0[static_cast<std::size_t>(data.fix_segment[i])].data(),
                                           x.knots[k].data(), x.knots[k1].data()));
  }
  for (std::size_t k = 0; k < x.knots.size(); ++k) {
    if (!p.HasParameterBlock(x.knots[k].data())) continue;
    const bool first = k == 0 || data.knot_segment[k - 1] != data.knot_segment[k];
    if (first || !calibrate) {
      p.SetParameterBlockConstant(x.knots[k].data());  // the segment's start is p₀'s
    }
    if (!first && calibrate && p.HasParameterBlock(x.knots[k - 1].data()))
      p.AddResidualBlock(new ceres::AutoDiffCostFunction<WalkPrior, 2, 2, 2>(new WalkPrior{data.walk_sigma}), nullptr,
                         x.knots[k - 1].data(), x.knots[k].data());
  }
  for (auto& w : data.windows) {
    auto* cost = new ceres::AutoDiffCostFunction<DepthWindowResidual, 1, 4, 1, 3, 1, 1>(new DepthWindowResidual(w));
    b.window_ids.push_back(p.AddResidualBlock(cost, loss(), x.qe, &x.s, x.rd.data(), &x.delta, &x.k));
  }
  for (std::size_t i = 0; i < data.zeros.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<DepthZeroResidual, 1, 3, 1, 1>(new DepthZeroResidual(data.zeros[i]));
    b.zero_ids.push_back(p.AddResidualBlock(cost, loss(), x.ra[static_cast<std::size_t>(data.zero_source[i])].data(),
                                            &x.b, &x.k));
  }
  if (p.HasParameterBlock(x.qe)) p.SetManifold(x.qe, new ceres::EigenQuaternionManifold);
  auto fixed = [&](double* block, bool estimate) {
    if (!p.HasParameterBlock(block)) return;
    if (!(calibrate && estimate)) p.SetParameterBlockConstant(block);
  };
  fixed(x.qe, o.dvl_rotation);
  fixed(&x.s, o.dvl_scale);
  fixed(x.rd.data(), o.dvl_lever_arm);
  fixed(&x.delta, o.dvl_time_offset);
  for (auto& r : x.ra) fixed(r.data(), o.reference_lever_arm);
  if (calibrate && !o.vertical_lever_arms) {  // z held: only x, y move
    auto horizontal = [&](double* v) {
      if (p.HasParameterBlock(v) && !p.IsParameterBlockConstant(v)) p.SetManifold(v, new ceres::SubsetManifold(3, {2}));
    };
    horizontal(x.rd.data());
    for (auto& r : x.ra) horizontal(r.data());
  }
  fixed(&x.b, o.depth_offset);
  fixed(&x.k, o.depth_scale);
  if (calibrate) {
    auto bound = [&](double* v, double lim) {
      if (!p.HasParameterBlock(v) || p.IsParameterBlockConstant(v)) return;
      p.SetParameterLowerBound(v, 0, -lim);
      p.SetParameterUpperBound(v, 0, lim);
    };
    bound(&x.s, o.max_scale);
    bound(&x.k, o.max_scale);
    bound(&x.delta, o.max_time_offset_s);
    auto active = [&](double* v) { return p.HasParameterBlock(v) && !p.IsParameterBlockConstant(v); };
    if (active(x.qe))
      p.AddResidualBlock(new ceres::AutoDiffCostFunction<RotationPrior, 3, 4>(new RotationPrior{o.prior_rotation_rad}),
                         nullptr, x.qe);
    auto prior1 = [&](double* v, double sigma) {
      if (!active(v)) return;
      p.AddResidualBlock(new ceres::AutoDiffCostFunction<VectorPrior<1>, 1, 1>(
                             new VectorPrior<1>{Eigen::Matrix<double, 1, 1>::Zero(), sigma}), nullptr, v);
    };
    prior1(&x.s, o.prior_scale);
    prior1(&x.delta, o.prior_time_offset_s);
    prior1(&x.b, o.prior_depth_offset_m);
    prior1(&x.k, o.prior_depth_scale);
    if (active(x.rd.data()))
      p.AddResidualBlock(new ceres::AutoDiffCostFunction<VectorPrior<3>, 3, 3>(
                             new VectorPrior<3>{dvl.mount.position_m, o.prior_lever_arm_m}), nullptr, x.rd.data());
    for (std::size_t i = 0; i < x.ra.size(); ++i)
      if (active(x.ra[i].data()))
        p.AddResidualBlock(new ceres::AutoDiffCostFunction<VectorPrior<3>, 3, 3>(
                               new VectorPrior<3>{refs[i].lever_arm_m, o.prior_lever_arm_m}), nullptr, x.ra[i].data());
  }
  return b;
}

ceres::Solver::Summary solve(ceres::Problem& p, int max_iterations = 100) {
  ceres::Solver::Options so;
  // Sparse: the dead-reckoning walk's knots each touch a few fixes only.
  so.linear_solver_type = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
                                  ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)
                              ? ceres::SPARSE_NORMAL_CHOLESKY
                              : ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = 1e-10;
  so.parameter_tolerance = 1e-10;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &p, &summary);
  return summary;
}

ceres::Covariance::Options covariance_options() {
  ceres::Covariance::Options co;
  // Sparse QR where Ceres has a sparse library (the priors keep the problem full rank), else SVD.
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    co.algorithm_type = ceres::SPARSE_QR;
    co.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
    co.algorithm_type = ceres::SPARSE_QR;
    co.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  } else {
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    co.min_reciprocal_condition_number = 1e-14;
  }
  return co;
}

/// Raw (not robustified) whitened residuals of one block.
Eigen::VectorXd block_residual(ceres::Problem& p, ceres::ResidualBlockId id) {
  const ceres::CostFunction* c = p.GetCostFunctionForResidualBlock(id);
  std::vector<double*> blocks;
  p.GetParameterBlocksForResidualBlock(id, &blocks);
  Eigen::VectorXd r(c->num_residuals());
  c->Evaluate(blocks.data(), r.data(), nullptr);
  return r;
}

}  // namespace

SensorCalibrationResult calibrate_sensors(const AttitudeTrack& attitude, const DvlTrack& dvl,
                                          const std::vector<PositionFixes>& refs, const DepthTrack* depth,
                                          const SensorCalibrationOptions& o) {
  // ---- checks
  const Eigen::Index na = attitude.time_s.size();
  if (na < 2) throw InputError("attitude.time_s", std::to_string(na) + " samples", "expected an attitude source (AHRS) with at least 2 samples");
  need_rows(attitude.rpy_rad.rows(), na, attitude.rpy_rad.cols(), 3, "attitude.rpy_rad");
  need_rows(attitude.rate_rad_s.rows(), na, attitude.rate_rad_s.cols(), 3, "attitude.rate_rad_s");
  need_increasing(attitude.time_s, "attitude.time_s");
  if (!attitude.rpy_rad.allFinite() || !attitude.rate_rad_s.allFinite())
    throw InputError("attitude", "(not finite)", "expected finite attitude and rates");
  const Eigen::Index nd = dvl.time_s.size();
  if (nd < 10) throw InputError("dvl.time_s", std::to_string(nd) + " samples", "expected at least 10 valid DVL bottom-track velocities");
  need_rows(dvl.velocity_m_s.rows(), nd, dvl.velocity_m_s.cols(), 3, "dvl.velocity_m_s");
  need_increasing(dvl.time_s, "dvl.time_s");
  if (!dvl.velocity_m_s.allFinite()) throw InputError("dvl.velocity_m_s", "(not finite)", "expected finite velocities, m/s");
  if (!(dvl.noise_m_s > 0.0 && std::isfinite(dvl.noise_m_s)))
    throw InputError("dvl.noise_m_s", format_number(dvl.noise_m_s), "must be > 0");
  if (refs.empty()) throw InputError("references", "(none)", "expected position fixes (GNSS at the surface or USBL)");
  for (std::size_t s = 0; s < refs.size(); ++s) {
    const PositionFixes& r = refs[s];
    const std::string path = r.name;
    const Eigen::Index n = r.time_s.size();
    need_rows(r.position_ned_m.rows(), n, r.position_ned_m.cols(), 3, path + ".position_ned_m");
    need_rows(r.horizontal_std_m.rows(), n, 1, 1, path + ".horizontal_std_m");
    if (r.height_std_m.size() != 0) need_rows(r.height_std_m.rows(), n, 1, 1, path + ".height_std_m");
    need_increasing(r.time_s, path + ".time_s");
    for (Eigen::Index j = 0; j < n; ++j)
      if (!(r.horizontal_std_m[j] > 0.0 && std::isfinite(r.horizontal_std_m[j])))
        throw InputError(path + ".horizontal_std_m[" + std::to_string(j) + "]", format_number(r.horizontal_std_m[j]), "must be > 0");
  }
  const bool want_depth = o.depth_offset || o.depth_scale;
  if (!(o.depth_window_s > 0.0 && std::isfinite(o.depth_window_s)))
    throw InputError("depth_window_s", format_number(o.depth_window_s), "must be > 0 and finite, s");
  if (depth) {
    need_rows(depth->depth_m.rows(), depth->time_s.size(), 1, 1, "depth.depth_m");
    need_increasing(depth->time_s, "depth.time_s");
    if (!(depth->noise_m > 0.0)) throw InputError("depth.noise_m", format_number(depth->noise_m), "must be > 0");
  } else if (want_depth) {
    throw InputError("depth", "(none)", "the depth offset and scale need the pressure sensor's stream; leave depth out (--only dvl,gnss)");
  }
  const AttitudeInterpolator att(attitude);

  Unknowns x;
  x.rd = dvl.mount.position_m;
  for (const auto& r : refs) x.ra.push_back(r.lever_arm_m);
  SensorCalibrationOptions opt = o;
  if (!depth) opt.depth_offset = opt.depth_scale = false;

  Data data = linearise(attitude, att, dvl, refs, depth, opt, 0.0);
  if (static_cast<double>(data.fixes.size()) < o.min_fixes)
    throw InputError("fixes", std::to_string(data.fixes.size()) + " inside the DVL data",
                     "expected at least " + format_number(o.min_fixes) +
                         " position fixes while the DVL has bottom lock (GNSS at the surface, USBL)");
  {
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInf), hi = -lo;
    for (const auto& f : data.fixes) {
      lo = lo.cwiseMin(f.ref.head<2>());
      hi = hi.cwiseMax(f.ref.head<2>());
    }
    const double span = (hi - lo).norm();
    if (span < 5.0)
      throw InputError("fixes", "span " + format_number(span) + " m",
                       "no motion: the fixes must span at least 5 m (drive a box or figure-eight, mvp-gnc calibration-mission)");
  }
  x.p0.assign(static_cast<std::size_t>(data.segments), Eigen::Vector2d::Zero());
  // p₀ per segment: the mean offset of its fixes at the file's mountings.
  {
    std::vector<Eigen::Vector2d> sum(x.p0.size(), Eigen::Vector2d::Zero());
    std::vector<int> count(x.p0.size(), 0);
    for (std::size_t i = 0; i < data.fixes.size(); ++i) {
      const FixResidual& f = data.fixes[i];
      double r[2];
      const double zero_p0[2] = {0.0, 0.0};
      f(x.qe, &x.s, x.rd.data(), &x.delta, x.ra[static_cast<std::size_t>(data.fix_source[i])].data(), zero_p0, zero_p0,
        zero_p0, r);
      const auto seg = static_cast<std::size_t>(data.fix_segment[i]);
      sum[seg] -= Eigen::Vector2d(r[0], r[1]) * f.sigma;
      ++count[seg];
    }
    for (std::size_t s = 0; s < sum.size(); ++s)
      if (count[s] > 0) x.p0[s] = sum[s] / count[s];
  }

  SensorCalibrationResult out;
  out.segments = data.segments;
  const std::size_t nf = data.fixes.size();
  out.fix_time_s.resize(static_cast<Eigen::Index>(nf));
  out.fix_reference_ne.resize(static_cast<Eigen::Index>(nf), 2);
  out.fix_before_ne.resize(static_cast<Eigen::Index>(nf), 2);
  out.fix_after_ne.resize(static_cast<Eigen::Index>(nf), 2);
  out.fix_segment.resize(static_cast<Eigen::Index>(nf));
  out.fix_source.resize(static_cast<Eigen::Index>(nf));
  // Rows are the fixes of the first linearisation; a later one (about another δ₀) may gain or
  // lose a fix at a segment's edge: rows are matched by (reference, index), a lost one is NaN.
  std::vector<std::pair<int, int>> row_key;
  for (std::size_t i = 0; i < nf; ++i) row_key.emplace_back(data.fix_source[i], data.fix_index[i]);
  auto record_fixes = [&](Built& b, Data& dd, Eigen::MatrixXd& where) {
    where.setConstant(std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < dd.fixes.size(); ++i) {
      const auto it = std::lower_bound(row_key.begin(), row_key.end(), std::make_pair(dd.fix_source[i], dd.fix_index[i]));
      if (it == row_key.end() || *it != std::make_pair(dd.fix_source[i], dd.fix_index[i])) continue;
      const Eigen::VectorXd r = block_residual(*b.problem, b.fix_ids[i]);
      const auto row = static_cast<Eigen::Index>(it - row_key.begin());
      where.row(row) = dd.fixes[i].ref.head<2>().transpose() + r.transpose() * dd.fixes[i].sigma;
    }
  };
  auto record_depth = [&](Built& b, Data& dd, Eigen::VectorXd& win, Eigen::VectorXd& zero) {
    win.resize(static_cast<Eigen::Index>(dd.windows.size()));
    for (std::size_t i = 0; i < dd.windows.size(); ++i)
      win[static_cast<Eigen::Index>(i)] = block_residual(*b.problem, b.window_ids[i])[0] * dd.windows[i].sigma;
    zero.resize(static_cast<Eigen::Index>(dd.zeros.size()));
    for (std::size_t i = 0; i < dd.zeros.size(); ++i) {
      const auto& z = dd.zeros[i];
      const double sigma = std::hypot(z.sigma_d, (1.0 + x.k) * z.sigma_h);
      zero[static_cast<Eigen::Index>(i)] = block_residual(*b.problem, b.zero_ids[i])[0] * sigma;
    }
  };
  // ---- before: the file's mountings, only the segments' starts fitted
  {
    Built b = build(data, x, dvl, refs, opt, false);
    solve(*b.problem, 20);
    record_fixes(b, data, out.fix_before_ne);
    record_depth(b, data, out.depth_window_before_m, out.depth_zero_before_m);
    for (std::size_t i = 0; i < nf; ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      out.fix_time_s[row] = refs[static_cast<std::size_t>(data.fix_source[i])].time_s[data.fix_index[i]];
      out.fix_reference_ne.row(row) = data.fixes[i].ref.head<2>().transpose();
      out.fix_segment[row] = data.fix_segment[i];
      out.fix_source[row] = data.fix_source[i];
    }
  }
  // ---- the calibration, re-linearised about the last time offset
  Built b;
  ceres::Solver::Summary summary;
  for (int it = 0; it < std::max(1, o.time_offset_iterations); ++it) {
    const double delta0 = x.delta;
    if (it > 0) data = linearise(attitude, att, dvl, refs, depth, opt, delta0);
    if (static_cast<int>(x.p0.size()) != data.segments) x.p0.resize(static_cast<std::size_t>(data.segments), Eigen::Vector2d::Zero());
    b = build(data, x, dvl, refs, opt, true);
    summary = solve(*b.problem);
    out.iterations += static_cast<int>(summary.iterations.size());
    if (it > 0 && std::fabs(x.delta - delta0) < 1e-4) break;
    if (!opt.dvl_time_offset) break;
  }
  out.converged = summary.IsSolutionUsable();
  out.message = summary.BriefReport();
  record_depth(b, data, out.depth_window_after_m, out.depth_zero_after_m);
  out.depth_window_time_s = Eigen::Map<Eigen::VectorXd>(data.window_time.data(), static_cast<Eigen::Index>(data.window_time.size()));
  out.depth_zero_time_s = Eigen::Map<Eigen::VectorXd>(data.zero_time.data(), static_cast<Eigen::Index>(data.zero_time.size()));

  // ---- variance factor: the data residuals' reduced χ²
  ceres::Problem& p = *b.problem;
  double chi2 = 0.0;
  int m = 0;
  for (auto* ids : {&b.fix_ids, &b.window_ids, &b.zero_ids})
    for (auto id : *ids) {
      const Eigen::VectorXd r = block_residual(p, id);
      chi2 += r.squaredNorm();
      m += static_cast<int>(r.size());
    }
  // Degrees of freedom: the knots are tied by their priors (as many prior residuals as knot
  // coordinates), so only the other free parameters are subtracted.
  int n_free = 0;
  std::vector<double*> blocks;
  p.GetParameterBlocks(&blocks);
  for (double* blk : blocks) {
    const bool knot = std::any_of(x.knots.begin(), x.knots.end(), [&](const Eigen::Vector2d& v) { return v.data() == blk; });
    if (!p.IsParameterBlockConstant(blk) && !knot) n_free += p.ParameterBlockTangentSize(blk);
  }
  out.variance_factor = m > n_free ? chi2 / (m - n_free) : 1.0;
  auto group_chi2 = [&](const std::vector<ceres::ResidualBlockId>& ids) {
    double c2 = 0.0;
    int mm = 0;
    for (auto id : ids) {
      const Eigen::VectorXd r = block_residual(p, id);
      c2 += r.squaredNorm();
      mm += static_cast<int>(r.size());
    }
    return mm > 0 ? c2 / mm : std::numeric_limits<double>::quiet_NaN();
  };
  out.chi2_fixes = group_chi2(b.fix_ids);
  out.chi2_windows = group_chi2(b.window_ids);
  out.chi2_zeros = group_chi2(b.zero_ids);
  out.depth_window_sigma_m.resize(static_cast<Eigen::Index>(data.windows.size()));
  for (std::size_t i = 0; i < data.windows.size(); ++i) out.depth_window_sigma_m[static_cast<Eigen::Index>(i)] = data.windows[i].sigma;
  const double inflate = std::max(1.0, out.variance_factor);

  // ---- covariance of the calibration blocks (tangent space), the p₀ marginalised
  struct Block { double* ptr; int size; };
  std::vector<Block> cov_blocks;
  auto add_block = [&](double* ptr) {
    if (p.HasParameterBlock(ptr) && !p.IsParameterBlockConstant(ptr))
      cov_blocks.push_back({ptr, p.ParameterBlockTangentSize(ptr)});
  };
  add_block(x.qe);
  add_block(&x.s);
  add_block(x.rd.data());
  add_block(&x.delta);
  for (auto& r : x.ra) add_block(r.data());
  add_block(&x.b);
  add_block(&x.k);
  int nt = 0;
  for (const auto& bl : cov_blocks) nt += bl.size;
  Eigen::MatrixXd cov_t = Eigen::MatrixXd::Zero(nt, nt);
  if (nt > 0) {
    ceres::Covariance covariance(covariance_options());
    std::vector<const double*> ptrs;
    for (const auto& bl : cov_blocks) ptrs.push_back(bl.ptr);
    std::vector<std::pair<const double*, const double*>> pairs;
    for (std::size_t i = 0; i < ptrs.size(); ++i)
      for (std::size_t j = i; j < ptrs.size(); ++j) pairs.emplace_back(ptrs[i], ptrs[j]);
    if (covariance.Compute(pairs, &p)) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> full(nt, nt);
      covariance.GetCovarianceMatrixInTangentSpace(ptrs, full.data());
      cov_t = full * inflate;
    } else {
      out.message += " | covariance failed (rank deficient)";
      cov_t.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  }

  // ---- the reported parameters and their covariance (rotation as roll, pitch, yaw of R_e)
  const Quaternion qhat(x.qe[3], x.qe[0], x.qe[1], x.qe[2]);
  out.dvl_error_rpy_rad = euler_from_quaternion(qhat.normalized());
  out.dvl_mount_orientation = (dvl.mount.orientation * qhat).normalized();
  out.dvl_scale = x.s;
  out.dvl_lever_arm_m = x.rd;
  out.dvl_time_offset_s = x.delta;
  out.reference_lever_arm_m = x.ra;
  out.depth_offset_m = x.b;
  out.depth_scale = x.k;

  std::vector<CalibrationParameter> params;
  auto add = [&](const std::string& name, const std::string& unit, double nominal, double est, double prior, bool est_flag) {
    params.push_back({name, unit, nominal, est, 0.0, prior, est_flag});
  };
  const bool rot = p.HasParameterBlock(x.qe) && !p.IsParameterBlockConstant(x.qe);
  add("dvl.roll", "rad", 0.0, out.dvl_error_rpy_rad.x(), o.prior_rotation_rad, rot);
  add("dvl.pitch", "rad", 0.0, out.dvl_error_rpy_rad.y(), o.prior_rotation_rad, rot);
  add("dvl.yaw", "rad", 0.0, out.dvl_error_rpy_rad.z(), o.prior_rotation_rad, rot);
  auto free_block = [&](double* ptr) { return p.HasParameterBlock(ptr) && !p.IsParameterBlockConstant(ptr); };
  add("dvl.scale", "1", 0.0, x.s, o.prior_scale, free_block(&x.s));
  const char* axis[3] = {"x", "y", "z"};
  auto axis_free = [&](double* ptr, int i) { return free_block(ptr) && (i < p.ParameterBlockTangentSize(ptr)); };
  for (int i = 0; i < 3; ++i)
    add(std::string("dvl.lever_arm_") + axis[i], "m", dvl.mount.position_m[i], x.rd[i], o.prior_lever_arm_m, axis_free(x.rd.data(), i));
  add("dvl.time_offset", "s", 0.0, x.delta, o.prior_time_offset_s, free_block(&x.delta));
  for (std::size_t r = 0; r < refs.size(); ++r)
    for (int i = 0; i < 3; ++i)
      add(refs[r].name + ".lever_arm_" + axis[i], "m", refs[r].lever_arm_m[i], x.ra[r][i], o.prior_lever_arm_m,
          axis_free(x.ra[r].data(), i));
  add("depth.offset", "m", 0.0, x.b, o.prior_depth_offset_m, free_block(&x.b));
  add("depth.scale", "1", 0.0, x.k, o.prior_depth_scale, free_block(&x.k));

  // J: reported parameters × tangent coordinates.
  const auto np = static_cast<Eigen::Index>(params.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(np, nt);
  {
    int col = 0;
    Eigen::Index row = 0;
    auto block_rows = [&](double* ptr, int size, Eigen::Index first_row) {
      if (!free_block(ptr)) return;
      const int tangent = p.ParameterBlockTangentSize(ptr);
      for (int i = 0; i < tangent; ++i) J(first_row + i, col + i) = 1.0;  // a held z is the last axis
      col += tangent;
      (void)size;
    };
    if (rot) {
      // rpy(exp(δ) q̂) by central differences (the manifold's tangent: q ⊕ δ = [cos|δ|, sin|δ| δ/|δ|] q).
      const double h = 1e-6;
      for (int j = 0; j < 3; ++j) {
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        d[j] = h;
        const Quaternion dp(std::cos(h), std::sin(h) * d.x() / h, std::sin(h) * d.y() / h, std::sin(h) * d.z() / h);
        const Quaternion dm(std::cos(h), -std::sin(h) * d.x() / h, -std::sin(h) * d.y() / h, -std::sin(h) * d.z() / h);
        const Vector3 a = euler_from_quaternion((dp * qhat).normalized());
        const Vector3 c = euler_from_quaternion((dm * qhat).normalized());
        Vector3 diff = a - c;
        for (int i = 0; i < 3; ++i) diff[i] = wrap_angle(diff[i]);
        J.block(0, col + j, 3, 1) = diff / (2.0 * h);
      }
      col += 3;
    }
    row = 3;
    block_rows(&x.s, 1, row); row += 1;
    block_rows(x.rd.data(), 3, row); row += 3;
    block_rows(&x.delta, 1, row); row += 1;
    for (auto& r : x.ra) { block_rows(r.data(), 3, row); row += 3; }
    block_rows(&x.b, 1, row); row += 1;
    block_rows(&x.k, 1, row); row += 1;
  }
  const Eigen::MatrixXd cov = J * cov_t * J.transpose();
  out.correlation = Eigen::MatrixXd::Identity(np, np);
  for (Eigen::Index i = 0; i < np; ++i) {
    params[static_cast<std::size_t>(i)].std = params[static_cast<std::size_t>(i)].estimated ? std::sqrt(std::max(0.0, cov(i, i))) : 0.0;
  }
  for (Eigen::Index i = 0; i < np; ++i)
    for (Eigen::Index j = 0; j < np; ++j) {
      const double si = params[static_cast<std::size_t>(i)].std, sj = params[static_cast<std::size_t>(j)].std;
      if (i != j && si > 0.0 && sj > 0.0) out.correlation(i, j) = cov(i, j) / (si * sj);
    }
  out.parameters = std::move(params);
  // ---- after: the pure dead reckoning with the calibrated mountings (the walk set to 0, the
  // segments' starts refitted), as "before" with the file's
  {
    Unknowns after = x;
    for (auto& k : after.knots) k.setZero();
    Built a = build(data, after, dvl, refs, opt, false);
    solve(*a.problem, 20);
    record_fixes(a, data, out.fix_after_ne);
  }
  return out;
}

// ---- the magnetometer ------------------------------------------------------------------------------

namespace {

/// M = L Lᵀ from l = (log L00, log L11, log L22, L10, L20, L21): positive definite for any l.
template <typename T>
Eigen::Matrix<T, 3, 3> spd_from(const T* l) {
  Eigen::Matrix<T, 3, 3> L = Eigen::Matrix<T, 3, 3>::Zero();
  L(0, 0) = ceres::exp(l[0]);
  L(1, 1) = ceres::exp(l[1]);
  L(2, 2) = ceres::exp(l[2]);
  L(1, 0) = l[3];
  L(2, 0) = l[4];
  L(2, 1) = l[5];
  return L * L.transpose();
}

/// |M (m − h)| − 1 over its σ, all in units of the field's intensity F. The sensor's noise is white
/// in m, so |c| = |M (m − h)| has the noise σ |Mᵀ ĉ| (ĉ = c / |c|, first order): whitening by σ alone
/// would reward a small M (a large soft iron) with a smaller residual and bias the fit toward it
/// along every weakly observed direction.
struct EllipsoidResidual {
  Vector3 m;
  double sigma;
  template <typename T>
  bool operator()(const T* h, const T* l, T* r) const {
    const Eigen::Matrix<T, 3, 1> d(T(m.x()) - h[0], T(m.y()) - h[1], T(m.z()) - h[2]);
    const Eigen::Matrix<T, 3, 3> M = spd_from(l);
    const Eigen::Matrix<T, 3, 1> c = M * d;
    const T norm = ceres::sqrt(c.squaredNorm() + T(1e-30));
    const Eigen::Matrix<T, 3, 1> g = M.transpose() * (c / norm);
    r[0] = (norm - T(1.0)) / (T(sigma) * ceres::sqrt(g.squaredNorm() + T(1e-30)));
    return true;
  }
};

/// The raw field m against the model W R_eᵀ R_fᵀ R_kᵀ B(D, I) + h (units of F; W = M⁻¹), whitened
/// by S^-½: the ellipsoid and the rotation together, through the attitude. The residual is in m,
/// where the sensor's white noise is, so the soft iron does not scale the residual it is judged by;
/// S is the sensor's noise plus the attitude's (S_att, body axes) mapped through the field as the
/// parameters give it, J = W R_eᵀ R_fᵀ [R_kᵀ B]×: with S fixed at the start the fit would be an
/// ordinary least squares on a noisy regressor (the attitude), biased toward a smaller response to
/// it, which is the inclination and the horizontal scale.
struct DirectionResidual {
  Vector3 m;
  Matrix3 Rf_t, Rk_t;  // R_fᵀ, R_kᵀ
  Matrix3 S_att;
  double sigma2;  // the sensor's noise variance, units of F²
  double declination;
  template <typename T>
  bool operator()(const T* h, const T* l, const T* qe, const T* incl, T* r) const {
    using M3 = Eigen::Matrix<T, 3, 3>;
    using V3 = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Eigen::Quaternion<T>> q(qe);
    const T ci = ceres::cos(incl[0]);
    const V3 b(ci * T(std::cos(declination)), ci * T(std::sin(declination)), ceres::sin(incl[0]));
    const V3 body = Rk_t.cast<T>() * b;
    const M3 W = spd_from(l).inverse();
    const M3 G = W * q.conjugate().toRotationMatrix() * Rf_t.cast<T>();  // body field to m
    const V3 d(T(m.x()) - h[0], T(m.y()) - h[1], T(m.z()) - h[2]);
    const V3 e = d - G * body;
    M3 sk;
    sk << T(0.0), -body.z(), body.y(), body.z(), T(0.0), -body.x(), -body.y(), body.x(), T(0.0);
    const M3 J = G * sk;
    const M3 S = M3::Identity() * T(sigma2) + J * S_att.cast<T>() * J.transpose();
    // S = L Lᵀ (3 × 3 Cholesky), r = L⁻¹ e.
    const T l00 = ceres::sqrt(S(0, 0));
    const T l10 = S(1, 0) / l00, l20 = S(2, 0) / l00;
    const T l11 = ceres::sqrt(S(1, 1) - l10 * l10);
    const T l21 = (S(2, 1) - l20 * l10) / l11;
    const T l22 = ceres::sqrt(S(2, 2) - l20 * l20 - l21 * l21);
    r[0] = e[0] / l00;
    r[1] = (e[1] - l10 * r[0]) / l11;
    r[2] = (e[2] - l20 * r[0] - l21 * r[1]) / l22;
    return true;
  }
};

/// The covariance of the given blocks in their tangent spaces (NaN when rank deficient).
Eigen::MatrixXd block_covariance(ceres::Problem& p, const std::vector<const double*>& blocks, int size) {
  ceres::Covariance covariance(covariance_options());
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < blocks.size(); ++i)
    for (std::size_t j = i; j < blocks.size(); ++j) pairs.emplace_back(blocks[i], blocks[j]);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> full(size, size);
  if (!covariance.Compute(pairs, &p)) return Eigen::MatrixXd::Constant(size, size, std::numeric_limits<double>::quiet_NaN());
  covariance.GetCovarianceMatrixInTangentSpace(blocks, full.data());
  return full;
}

/// Reduced χ² of some residual blocks, n_free parameters subtracted.
double reduced_chi2(ceres::Problem& p, const std::vector<ceres::ResidualBlockId>& ids, int n_free) {
  double chi2 = 0.0;
  int m = 0;
  for (auto id : ids) {
    const Eigen::VectorXd r = block_residual(p, id);
    chi2 += r.squaredNorm();
    m += static_cast<int>(r.size());
  }
  return m > n_free ? chi2 / (m - n_free) : 1.0;
}

/// The tilt-compensated heading of a body-frame field b with the attitude's roll and pitch, D added.
double magnetic_heading(const Vector3& b_body, double roll, double pitch, double declination) {
  const Vector3 level = Eigen::AngleAxisd(pitch, Vector3::UnitY()) * (Eigen::AngleAxisd(roll, Vector3::UnitX()) * b_body);
  return wrap_angle(std::atan2(-level.y(), level.x()) + declination);
}

/// The start: the linear least squares m_k = G b_k + h with b_k = R_kᵀ B the field in the body
/// frame from the attitude (G = W R_mᵀ, 12 unknowns, convex: no local minimum), then W = (G Gᵀ)^½
/// (the symmetric positive-definite polar factor) and R_mᵀ = W⁻¹ G. An ellipsoid fit alone started
/// from the mean or an algebraic quadric can settle in a wrong minimum when the samples cover a
/// cap of the sphere only (the field 19.5° off the vertical at I = 70.5°, a few tens of degrees of
/// pitch). False when the solve is degenerate.
bool attitude_aided_start(const std::vector<Vector3>& m, const std::vector<Vector3>& b, Vector3& h, Matrix3& M,
                          Matrix3& Rm) {
  const auto n = static_cast<Eigen::Index>(m.size());
  Eigen::MatrixXd X(n, 4), Y(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    X.row(k) << b[static_cast<std::size_t>(k)].transpose(), 1.0;
    Y.row(k) = m[static_cast<std::size_t>(k)].transpose();
  }
  const Eigen::MatrixXd coef = X.colPivHouseholderQr().solve(Y);  // (4, 3)
  if (!coef.allFinite()) return false;
  const Matrix3 G = coef.topRows<3>().transpose();
  h = coef.row(3).transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix3> es(G * G.transpose());
  const Vector3 ev = es.eigenvalues();
  if (!(ev.minCoeff() > 1e-6)) return false;
  const Matrix3 W = es.eigenvectors() * ev.cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
  M = W.inverse();
  const Eigen::JacobiSVD<Matrix3> svd(G.transpose() * M, Eigen::ComputeFullU | Eigen::ComputeFullV);  // ≈ R_m
  Rm = svd.matrixU() * svd.matrixV().transpose();
  if (Rm.determinant() < 0.0) return false;
  return h.allFinite() && M.allFinite();
}

}  // namespace

MagnetometerCalibrationResult calibrate_magnetometer(const AttitudeTrack& attitude, const MagnetometerTrack& mag,
                                                     const MagnetometerCalibrationOptions& o) {
  const Eigen::Index na = attitude.time_s.size();
  if (na < 2) throw InputError("attitude.time_s", std::to_string(na) + " samples", "expected an attitude source (AHRS) with at least 2 samples");
  need_rows(attitude.rpy_rad.rows(), na, attitude.rpy_rad.cols(), 3, "attitude.rpy_rad");
  need_rows(attitude.rate_rad_s.rows(), na, attitude.rate_rad_s.cols(), 3, "attitude.rate_rad_s");
  need_increasing(attitude.time_s, "attitude.time_s");
  const Eigen::Index nm = mag.time_s.size();
  need_rows(mag.field_T.rows(), nm, mag.field_T.cols(), 3, "magnetometer.field_T");
  need_increasing(mag.time_s, "magnetometer.time_s");
  if (!mag.field_T.allFinite()) throw InputError("magnetometer.field_T", "(not finite)", "expected finite fields, T");
  if (!(mag.noise_T > 0.0 && std::isfinite(mag.noise_T)))
    throw InputError("magnetometer.noise_T", format_number(mag.noise_T), "must be > 0 and finite, T");
  if (!(o.field_T > 0.0 && std::isfinite(o.field_T)))
    throw InputError("field_T", format_number(o.field_T), "must be > 0 and finite: the Earth's field intensity, T");
  if (!std::isfinite(o.declination_rad))
    throw InputError("declination_rad", format_number(o.declination_rad), "must be finite, rad");
  const AttitudeInterpolator att(attitude);
  const double F = o.field_T;
  const Matrix3 Rf = mag.mount.rotation();

  MagnetometerCalibrationResult out;
  std::vector<double> t;
  std::vector<Vector3> m;  // units of F
  std::vector<Matrix3> R;
  std::vector<Vector3> rpy;
  {
    Matrix3 Rk;
    Vector3 w;
    for (Eigen::Index k = 0; k < nm; ++k) {
      if (!att.at(mag.time_s[k], Rk, w)) continue;
      t.push_back(mag.time_s[k]);
      m.push_back(mag.field_T.row(k).transpose() / F);
      R.push_back(Rk);
      rpy.push_back(euler_from_quaternion(Quaternion(Rk)));
    }
  }
  const auto n = static_cast<Eigen::Index>(t.size());
  if (n < o.min_samples)
    throw InputError("magnetometer", std::to_string(n) + " samples inside the attitude data",
                     "expected at least " + std::to_string(o.min_samples) + " magnetometer samples while the AHRS reports");

  // ---- stage 1: the ellipsoid, from the attitude-aided linear start
  const Vector3 b_nom(std::cos(o.inclination_rad) * std::cos(o.declination_rad),
                      std::cos(o.inclination_rad) * std::sin(o.declination_rad), std::sin(o.inclination_rad));
  Vector3 h0;
  Matrix3 M0, Rm0 = Rf;
  std::vector<Vector3> b_body(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < b_body.size(); ++i) b_body[i] = R[i].transpose() * b_nom;
  if (!attitude_aided_start(m, b_body, h0, M0, Rm0)) {
    Rm0 = Rf;
    h0.setZero();
    for (const auto& x : m) h0 += x;
    h0 /= static_cast<double>(n);
    double ms = 0.0;
    for (const auto& x : m) ms += (x - h0).squaredNorm();
    M0 = Matrix3::Identity() / std::sqrt(ms / static_cast<double>(n));
  }
  double h[3] = {h0.x(), h0.y(), h0.z()};
  double l[6];
  {
    const Matrix3 L = Eigen::LLT<Matrix3>(M0).matrixL();
    l[0] = std::log(L(0, 0));
    l[1] = std::log(L(1, 1));
    l[2] = std::log(L(2, 2));
    l[3] = L(1, 0);
    l[4] = L(2, 0);
    l[5] = L(2, 1);
  }
  const double sigma_c = mag.noise_T / F;
  ceres::Problem p1;
  std::vector<ceres::ResidualBlockId> ids1;
  for (const auto& x : m)
    ids1.push_back(p1.AddResidualBlock(new ceres::AutoDiffCostFunction<EllipsoidResidual, 1, 3, 6>(
                                           new EllipsoidResidual{x, sigma_c}),
                                       make_loss(o.loss, o.loss_scale).release(), h, l));
  // Weak priors about the nominal (no hard iron, M = I): an unobserved term keeps its prior's σ.
  p1.AddResidualBlock(new ceres::AutoDiffCostFunction<VectorPrior<3>, 3, 3>(new VectorPrior<3>{Vector3::Zero(), 2.0}), nullptr, h);
  p1.AddResidualBlock(new ceres::AutoDiffCostFunction<VectorPrior<6>, 6, 6>(
                          new VectorPrior<6>{Eigen::Matrix<double, 6, 1>::Zero(), 0.3}), nullptr, l);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 100;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary s1;
  ceres::Solve(so, &p1, &s1);
  out.variance_factor_ellipsoid = reduced_chi2(p1, ids1, 9);
  Eigen::MatrixXd cov1 = block_covariance(p1, {h, l}, 9) * std::max(1.0, out.variance_factor_ellipsoid);
  const Matrix3 M = spd_from(l);
  out.correction = M;
  out.soft_iron = M.inverse();
  out.hard_iron_T = Vector3(h[0], h[1], h[2]) * F;

  // ---- stage 2: the rotation to the body and the inclination
  double qe[4] = {0.0, 0.0, 0.0, 1.0};
  {
    const Quaternion q0(Matrix3(Rf.transpose() * Rm0));
    qe[0] = q0.x();
    qe[1] = q0.y();
    qe[2] = q0.z();
    qe[3] = q0.w();
  }
  double incl = o.inclination_rad;
  std::vector<Vector3> c(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    c[i] = M * (m[i] - Vector3(h[0], h[1], h[2]));
  }
  Eigen::MatrixXd cov2 = Eigen::MatrixXd::Zero(13, 13);
  ceres::Solver::Summary s2;
  if (o.rotation) {
    ceres::Problem p2;
    std::vector<ceres::ResidualBlockId> ids2;
    const Matrix3 S_euler = Vector3(attitude.roll_pitch_noise_rad * attitude.roll_pitch_noise_rad,
                                    attitude.roll_pitch_noise_rad * attitude.roll_pitch_noise_rad,
                                    attitude.heading_noise_rad * attitude.heading_noise_rad).asDiagonal();
    for (Eigen::Index k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(k);
      // The attitude's error δ (body axes) moves Rᵀ B by [Rᵀ B]× δ; δ = E(φ, θ) (δφ, δθ, δψ) from the
      // Euler angles' noise (the Euler-rate map), so a heading error at a steep pitch is not taken
      // for one about the body's z; the sensor's noise is white.
      const double sf = std::sin(rpy[i].x()), cf = std::cos(rpy[i].x());
      const double st = std::sin(rpy[i].y()), ct = std::cos(rpy[i].y());
      Matrix3 E;
      E << 1.0, 0.0, -st, 0.0, cf, sf * ct, 0.0, -sf, cf * ct;
      const Matrix3 S_att = E * S_euler * E.transpose();
      ids2.push_back(p2.AddResidualBlock(new ceres::AutoDiffCostFunction<DirectionResidual, 3, 3, 6, 4, 1>(new DirectionResidual{
                                             m[i], Rf.transpose(), R[i].transpose(), S_att, sigma_c * sigma_c, o.declination_rad}),
                                         make_loss(o.loss, o.loss_scale).release(), h, l, qe, &incl));
    }
    p2.SetManifold(qe, new ceres::EigenQuaternionManifold);
    p2.AddResidualBlock(new ceres::AutoDiffCostFunction<RotationPrior, 3, 4>(new RotationPrior{o.prior_rotation_rad}), nullptr, qe);
    p2.AddResidualBlock(new ceres::AutoDiffCostFunction<VectorPrior<1>, 1, 1>(
                            new VectorPrior<1>{Eigen::Matrix<double, 1, 1>::Constant(o.inclination_rad), o.prior_inclination_rad}),
                        nullptr, &incl);
    p2.AddResidualBlock(new ceres::AutoDiffCostFunction<VectorPrior<3>, 3, 3>(new VectorPrior<3>{Vector3::Zero(), 2.0}), nullptr, h);
    p2.AddResidualBlock(new ceres::AutoDiffCostFunction<VectorPrior<6>, 6, 6>(
                            new VectorPrior<6>{Eigen::Matrix<double, 6, 1>::Zero(), 0.3}), nullptr, l);
    ceres::Solve(so, &p2, &s2);
    out.variance_factor_rotation = reduced_chi2(p2, ids2, 13);
    cov2 = block_covariance(p2, {h, l, qe, &incl}, 13) * std::max(1.0, out.variance_factor_rotation);
    // The joint fit refines the iron too: the field after it.
    const Matrix3 Mj = spd_from(l);
    for (Eigen::Index k = 0; k < n; ++k) c[static_cast<std::size_t>(k)] = Mj * (m[static_cast<std::size_t>(k)] - Vector3(h[0], h[1], h[2]));
  }
  out.correction = spd_from(l);
  out.soft_iron = out.correction.inverse();
  out.hard_iron_T = Vector3(h[0], h[1], h[2]) * F;
  out.converged = s1.IsSolutionUsable() && (!o.rotation || s2.IsSolutionUsable());
  out.message = "ellipsoid: " + s1.BriefReport() + (o.rotation ? " | rotation: " + s2.BriefReport() : std::string());
  const Quaternion qhat = Quaternion(qe[3], qe[0], qe[1], qe[2]).normalized();
  out.mount_error_rpy_rad = euler_from_quaternion(qhat);
  out.mount_orientation = (mag.mount.orientation * qhat).normalized();
  out.inclination_rad = incl;

  // ---- the reported parameters: hard iron (T), W − I, the mount error's roll pitch yaw, I
  std::vector<CalibrationParameter> params;
  const char* axis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i)
    params.push_back({std::string("magnetometer.hard_iron_") + axis[i], "T", 0.0, out.hard_iron_T[i], 0.0, 2.0 * F, true});
  const int wi[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  const char* wn[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
  for (int j = 0; j < 6; ++j)
    params.push_back({std::string("magnetometer.soft_iron_") + wn[j], "1", 0.0,
                      out.soft_iron(wi[j][0], wi[j][1]) - (wi[j][0] == wi[j][1] ? 1.0 : 0.0), 0.0, 0.3, true});
  params.push_back({"magnetometer.roll", "rad", 0.0, out.mount_error_rpy_rad.x(), 0.0, o.prior_rotation_rad, o.rotation});
  params.push_back({"magnetometer.pitch", "rad", 0.0, out.mount_error_rpy_rad.y(), 0.0, o.prior_rotation_rad, o.rotation});
  params.push_back({"magnetometer.yaw", "rad", 0.0, out.mount_error_rpy_rad.z(), 0.0, o.prior_rotation_rad, o.rotation});
  params.push_back({"magnetometer.inclination", "rad", o.inclination_rad, incl, 0.0, o.prior_inclination_rad, o.rotation});
  // J: the 13 reported parameters against (h, l) and (δq, I).
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(13, 13);
  J.block<3, 3>(0, 0) = F * Matrix3::Identity();
  {
    const double step = 1e-6;
    for (int j = 0; j < 6; ++j) {
      double lp[6], lm[6];
      std::copy(l, l + 6, lp);
      std::copy(l, l + 6, lm);
      lp[j] += step;
      lm[j] -= step;
      const Matrix3 d = (Matrix3(spd_from(lp).inverse()) - Matrix3(spd_from(lm).inverse())) / (2.0 * step);
      for (int e = 0; e < 6; ++e) J(3 + e, 3 + j) = d(wi[e][0], wi[e][1]);
    }
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d dv = Eigen::Vector3d::Zero();
      dv[j] = step;
      const Quaternion dp(std::cos(step), std::sin(step) * dv.x() / step, std::sin(step) * dv.y() / step, std::sin(step) * dv.z() / step);
      const Quaternion dm = dp.conjugate();
      Vector3 diff = euler_from_quaternion((dp * qhat).normalized()) - euler_from_quaternion((dm * qhat).normalized());
      for (int i = 0; i < 3; ++i) diff[i] = wrap_angle(diff[i]);
      J.block(9, 9 + j, 3, 1) = diff / (2.0 * step);
    }
    J(12, 12) = 1.0;
  }
  Eigen::MatrixXd cov_t = Eigen::MatrixXd::Zero(13, 13);
  if (o.rotation) {
    cov_t = cov2;  // the joint fit's (ellipsoid and rotation through the attitude)
  } else {
    cov_t.topLeftCorner(9, 9) = cov1;
  }
  const Eigen::MatrixXd cov = J * cov_t * J.transpose();
  out.correlation = Eigen::MatrixXd::Identity(13, 13);
  for (Eigen::Index i = 0; i < 13; ++i) {
    auto& pp = params[static_cast<std::size_t>(i)];
    pp.std = pp.estimated ? std::sqrt(std::max(0.0, cov(i, i))) : 0.0;
  }
  for (Eigen::Index i = 0; i < 13; ++i)
    for (Eigen::Index j = 0; j < 13; ++j) {
      const double si = params[static_cast<std::size_t>(i)].std, sj = params[static_cast<std::size_t>(j)].std;
      if (i != j && si > 0.0 && sj > 0.0) out.correlation(i, j) = cov(i, j) / (si * sj);
    }
  out.parameters = std::move(params);

  // ---- per sample: the field before and after, the heading before / after / of the attitude
  out.time_s = Eigen::Map<const Eigen::VectorXd>(t.data(), n);
  out.raw_T.resize(n, 3);
  out.calibrated_T.resize(n, 3);
  out.heading_before_rad.resize(n);
  out.heading_after_rad.resize(n);
  out.heading_reference_rad.resize(n);
  const Matrix3 Rm = out.mount_orientation.toRotationMatrix();
  double rb = 0.0, ra = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    out.raw_T.row(k) = (m[i] * F).transpose();
    out.calibrated_T.row(k) = (c[i] * F).transpose();
    rb += std::pow(m[i].norm() - 1.0, 2);
    ra += std::pow(c[i].norm() - 1.0, 2);
    out.heading_before_rad[k] = magnetic_heading(Rf * m[i], rpy[i].x(), rpy[i].y(), o.declination_rad);
    out.heading_after_rad[k] = magnetic_heading(Rm * c[i], rpy[i].x(), rpy[i].y(), o.declination_rad);
    out.heading_reference_rad[k] = rpy[i].z();
  }
  out.radius_rms_before_T = F * std::sqrt(rb / static_cast<double>(n));
  out.radius_rms_after_T = F * std::sqrt(ra / static_cast<double>(n));
  return out;
}

}  // namespace mvp
