#include "mvp/calibration/track_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include <ceres/ceres.h>

#include "fit_support.hpp"
#include "mvp/core/error.hpp"
#include "mvp/core/types.hpp"

namespace mvp {
namespace {

using fit_support::need_increasing;
using fit_support::need_rows;
using cplx = std::complex<double>;

/// Median of |r| for a 2-D Gaussian residual of σ = 1 per axis (sqrt(2 ln 2)).
constexpr double kRayleighMedian = 1.1774100225154747;

double scalar(double x) { return x; }
template <typename T, int N>
double scalar(const ceres::Jet<T, N>& x) { return x.a; }

/// The track's segment that holds time q (clamped to the ends), as the index of its first sample.
Eigen::Index segment_of(const Eigen::VectorXd& t, double q) {
  const auto* end = t.data() + t.size();
  const auto* it = std::upper_bound(t.data(), end, q);
  Eigen::Index k = static_cast<Eigen::Index>(it - t.data()) - 1;
  return std::clamp<Eigen::Index>(k, 0, t.size() - 2);
}

/// Whether the fix at reference time tau can use the track at tau + delta (inside it, with no gap
/// longer than max_gap around).
bool overlaps(const Eigen::VectorXd& t, double q, double max_gap) {
  if (!(q >= t[0] && q <= t[t.size() - 1])) return false;
  const Eigen::Index k = segment_of(t, q);
  return t[k + 1] - t[k] <= max_gap;
}

/// One fix's whitened residual: (p_ref − s R(θ) p_track(τ + δ) − T) / σ.
struct FixResidual {
  const Eigen::VectorXd* t;   // track times (empty pointer: untimed, use row `row`)
  const Eigen::MatrixXd* p;   // track positions
  double tau;
  Eigen::Index row;
  double ref_n, ref_e, sigma;

  template <typename T>
  bool operator()(const T* theta, const T* scale, const T* trans, const T* delta, T* r) const {
    T pn, pe;
    if (t == nullptr) {
      pn = T((*p)(row, 0));
      pe = T((*p)(row, 1));
    } else {
      const T q = T(tau) + delta[0];
      const Eigen::Index k = segment_of(*t, scalar(q));
      const T f = (q - T((*t)[k])) / T((*t)[k + 1] - (*t)[k]);
      pn = T((*p)(k, 0)) + f * T((*p)(k + 1, 0) - (*p)(k, 0));
      pe = T((*p)(k, 1)) + f * T((*p)(k + 1, 1) - (*p)(k, 1));
    }
    using std::cos;
    using std::sin;
    const T c = cos(theta[0]), s = sin(theta[0]);
    r[0] = (T(ref_n) - (scale[0] * (c * pn - s * pe) + trans[0])) / T(sigma);
    r[1] = (T(ref_e) - (scale[0] * (s * pn + c * pe) + trans[1])) / T(sigma);
    return true;
  }
};

/// The pairs at one time offset: reference rows used and the track interpolated there.
struct Pairs {
  std::vector<Eigen::Index> rows;
  std::vector<cplx> track, ref;
};

Pairs pairs_at(const HorizontalTrack& track, const HorizontalTrack& ref, bool timed, double delta,
               double max_gap) {
  Pairs out;
  const Eigen::Index n = ref.ne_m.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    cplx a;
    if (!timed) {
      a = cplx(track.ne_m(j, 0), track.ne_m(j, 1));
    } else {
      const double q = ref.time_s[j] + delta;
      if (!overlaps(track.time_s, q, max_gap)) continue;
      const Eigen::Index k = segment_of(track.time_s, q);
      const double f = (q - track.time_s[k]) / (track.time_s[k + 1] - track.time_s[k]);
      a = cplx(track.ne_m(k, 0) + f * (track.ne_m(k + 1, 0) - track.ne_m(k, 0)),
               track.ne_m(k, 1) + f * (track.ne_m(k + 1, 1) - track.ne_m(k, 1)));
    }
    out.rows.push_back(j);
    out.track.push_back(a);
    out.ref.push_back(cplx(ref.ne_m(j, 0), ref.ne_m(j, 1)));
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// The similarity b ≈ k a + T (k = s e^{iθ}) by iteratively reweighted complex least squares
/// (Cauchy weights at 2.5 robust σ); returns the median residual norm.
struct Similarity {
  cplx k{1.0, 0.0}, T{0.0, 0.0};
  double median_residual = kNaN;
};

Similarity fit_similarity(const Pairs& p) {
  const std::size_t m = p.track.size();
  std::vector<double> w(m, 1.0), r(m);
  Similarity best;
  for (int iter = 0; iter < 6; ++iter) {
    double sw = 0.0;
    cplx ma(0.0, 0.0), mb(0.0, 0.0);
    for (std::size_t i = 0; i < m; ++i) {
      sw += w[i];
      ma += w[i] * p.track[i];
      mb += w[i] * p.ref[i];
    }
    ma /= sw;
    mb /= sw;
    cplx num(0.0, 0.0);
    double den = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const cplx a = p.track[i] - ma, b = p.ref[i] - mb;
      num += w[i] * std::conj(a) * b;
      den += w[i] * std::norm(a);
    }
    Similarity s;
    s.k = den > 0.0 ? num / den : cplx(1.0, 0.0);
    s.T = mb - s.k * ma;
    for (std::size_t i = 0; i < m; ++i) r[i] = std::abs(p.ref[i] - (s.k * p.track[i] + s.T));
    s.median_residual = median(r);
    best = s;
    const double sigma = std::max(s.median_residual / kRayleighMedian, 1e-9);
    for (std::size_t i = 0; i < m; ++i) {
      const double u = r[i] / (2.5 * sigma);
      w[i] = 1.0 / (1.0 + u * u);
    }
  }
  return best;
}

void check(const HorizontalTrack& track, const HorizontalTrack& ref, const TrackAlignmentOptions& o, bool timed) {
  need_rows(track.ne_m.rows(), track.ne_m.rows(), track.ne_m.cols(), 2, "track.ne_m");
  need_rows(ref.ne_m.rows(), ref.ne_m.rows(), ref.ne_m.cols(), 2, "reference.ne_m");
  for (const auto* tr : {&track, &ref}) {
    const std::string name = tr == &track ? "track" : "reference";
    for (Eigen::Index i = 0; i < tr->ne_m.rows(); ++i)
      for (int c = 0; c < 2; ++c)
        if (!std::isfinite(tr->ne_m(i, c)))
          throw InputError(name + ".ne_m[" + std::to_string(i) + "]", format_number(tr->ne_m(i, c)),
                           "expected finite north, east, m (drop the rows without a position)");
  }
  if (timed) {
    need_rows(track.time_s.size(), track.ne_m.rows(), 1, 1, "track.time_s");
    need_rows(ref.time_s.size(), ref.ne_m.rows(), 1, 1, "reference.time_s");
    need_increasing(track.time_s, "track.time_s");
    need_increasing(ref.time_s, "reference.time_s");
    if (track.time_s.size() < 2)
      throw InputError("track.time_s", std::to_string(track.time_s.size()) + " samples", "expected at least 2");
  } else if (track.ne_m.rows() != ref.ne_m.rows()) {
    throw InputError("reference.ne_m", std::to_string(ref.ne_m.rows()) + " rows",
                     "expected as many as the track (" + std::to_string(track.ne_m.rows()) +
                         ") when untimed: rows pair by index");
  }
  if (track.time_s.size() > 0 && ref.time_s.size() == 0)
    throw InputError("reference.time_s", "(empty)", "expected times when the track has them");
  if (ref.time_s.size() > 0 && track.time_s.size() == 0)
    throw InputError("track.time_s", "(empty)", "expected times when the reference has them");
  if (!(o.max_time_offset_s > 0.0) || !std::isfinite(o.max_time_offset_s))
    throw InputError("max_time_offset_s", format_number(o.max_time_offset_s), "expected > 0 s");
  if (!(o.max_track_gap_s > 0.0))
    throw InputError("max_track_gap_s", format_number(o.max_track_gap_s), "expected > 0 s");
  if (!(o.loss_scale > 0.0) || !std::isfinite(o.loss_scale))
    throw InputError("loss_scale", format_number(o.loss_scale), "expected > 0 (units of sigma)");
  if (!(o.noise_m >= 0.0) || !std::isfinite(o.noise_m))
    throw InputError("noise_m", format_number(o.noise_m), "expected >= 0 m (0: estimated)");
  if (!(o.outlier_sigmas > 0.0))
    throw InputError("outlier_sigmas", format_number(o.outlier_sigmas), "expected > 0");
  if (o.min_pairs < 3) throw InputError("min_pairs", std::to_string(o.min_pairs), "expected >= 3");
}

/// The time offset whose robust similarity leaves the smallest median residual: a grid over
/// ±max_time_offset_s at a step of a tenth of the reference's median interval (at most 2001 points).
double search_time_offset(const HorizontalTrack& track, const HorizontalTrack& ref, const TrackAlignmentOptions& o) {
  std::vector<double> dt(static_cast<std::size_t>(std::max<Eigen::Index>(ref.time_s.size() - 1, 0)));
  for (std::size_t i = 0; i < dt.size(); ++i) dt[i] = ref.time_s[static_cast<Eigen::Index>(i) + 1] - ref.time_s[static_cast<Eigen::Index>(i)];
  const double step = std::max(0.1 * (dt.empty() ? 1.0 : median(dt)), o.max_time_offset_s / 1000.0);
  double best = 0.0, best_cost = std::numeric_limits<double>::infinity();
  for (double d = -o.max_time_offset_s; d <= o.max_time_offset_s + 1e-12; d += step) {
    const Pairs p = pairs_at(track, ref, true, d, o.max_track_gap_s);
    if (static_cast<int>(p.rows.size()) < o.min_pairs) continue;
    const double c = fit_similarity(p).median_residual;
    if (c < best_cost) {
      best_cost = c;
      best = d;
    }
  }
  return best;
}

}  // namespace

TrackAlignment align_tracks(const HorizontalTrack& track, const HorizontalTrack& reference,
                            const TrackAlignmentOptions& o) {
  const bool timed = track.time_s.size() > 0 || reference.time_s.size() > 0;
  check(track, reference, o, timed);
  const bool estimate_delta = timed && o.estimate_time_offset;
  const double delta0 = estimate_delta ? search_time_offset(track, reference, o) : 0.0;
  const Pairs p = pairs_at(track, reference, timed, delta0, o.max_track_gap_s);
  if (static_cast<int>(p.rows.size()) < o.min_pairs)
    throw InputError("reference", std::to_string(p.rows.size()) + " fixes overlapping the track",
                     "expected at least " + std::to_string(o.min_pairs) +
                         (timed ? " (check the time columns share a clock within max_time_offset_s, and "
                                  "max_track_gap_s)"
                                : ""));
  double spread = 0.0;
  {
    cplx mean(0.0, 0.0);
    for (const cplx& x : p.track) mean += x;
    mean /= static_cast<double>(p.track.size());
    for (const cplx& x : p.track) spread += std::norm(x - mean);
    spread = std::sqrt(spread / static_cast<double>(p.track.size()));
  }
  if (!(spread > 1e-9))
    throw InputError("track", "spans " + format_number(spread) + " m over the fixes",
                     "expected a track that moves (a rotation and scale need motion)");
  const Similarity start = fit_similarity(p);

  TrackAlignment a;
  a.pairs = static_cast<int>(p.rows.size());
  a.time_offset_estimated = estimate_delta;
  a.noise_m = o.noise_m > 0.0 ? o.noise_m : std::max(start.median_residual / kRayleighMedian, 1e-6);

  double theta = std::arg(start.k), scale = std::abs(start.k), delta = delta0;
  double trans[2] = {start.T.real(), start.T.imag()};
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  const auto loss = fit_support::make_loss(o.loss, o.loss_scale);
  for (Eigen::Index j : p.rows) {
    auto* cost = new ceres::AutoDiffCostFunction<FixResidual, 2, 1, 1, 2, 1>(
        new FixResidual{timed ? &track.time_s : nullptr, &track.ne_m, timed ? reference.time_s[j] : 0.0, j,
                        reference.ne_m(j, 0), reference.ne_m(j, 1), a.noise_m});
    problem.AddResidualBlock(cost, loss.get(), &theta, &scale, trans, &delta);
  }
  problem.SetParameterLowerBound(&scale, 0, 1e-6);
  if (estimate_delta) {
    problem.SetParameterLowerBound(&delta, 0, -o.max_time_offset_s);
    problem.SetParameterUpperBound(&delta, 0, o.max_time_offset_s);
  } else {
    problem.SetParameterBlockConstant(&delta);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  a.iterations = static_cast<int>(summary.iterations.size());
  a.termination = summary.BriefReport();
  a.rotation_rad = std::remainder(theta, 2.0 * kPi);
  a.scale = scale;
  a.translation_m = Eigen::Vector2d(trans[0], trans[1]);
  a.time_offset_s = estimate_delta ? delta : 0.0;

  // Residuals after: outliers, RMS, the inliers' reduced chi-square.
  const Eigen::Index nref = reference.ne_m.rows();
  a.residual_m = Eigen::VectorXd::Constant(nref, kNaN);
  a.outlier = Eigen::VectorXi::Zero(nref);
  const Pairs after = pairs_at(track, reference, timed, a.time_offset_s, o.max_track_gap_s);
  const cplx k = std::polar(a.scale, a.rotation_rad), T(trans[0], trans[1]);
  std::vector<double> norms;
  double ss_in = 0.0, ss_before = 0.0;
  int inliers = 0;
  for (std::size_t i = 0; i < after.rows.size(); ++i) {
    const double r = std::abs(after.ref[i] - (k * after.track[i] + T));
    a.residual_m[after.rows[i]] = r;
    norms.push_back(r);
    if (r > o.outlier_sigmas * a.noise_m) {
      a.outlier[after.rows[i]] = 1;
      ++a.outliers;
    } else {
      ss_in += r * r;
      ++inliers;
    }
  }
  // Before: the identity at δ = 0 (the tracks as logged).
  const Pairs raw = pairs_at(track, reference, timed, 0.0, o.max_track_gap_s);
  for (std::size_t i = 0; i < raw.rows.size(); ++i) ss_before += std::norm(raw.ref[i] - raw.track[i]);
  a.rms_before_m = raw.rows.empty() ? kNaN : std::sqrt(ss_before / static_cast<double>(raw.rows.size()));
  a.rms_after_m = inliers > 0 ? std::sqrt(ss_in / inliers) : kNaN;
  a.median_after_m = median(norms);

  // Covariance of (θ, s, T, δ), scaled by the inliers' reduced chi-square when above 1.
  const int nparam = estimate_delta ? 5 : 4;
  const int dof = 2 * inliers - nparam;
  a.chi2_scale = dof > 0 ? std::max(1.0, ss_in / (a.noise_m * a.noise_m) / dof) : 1.0;
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance cov(co);
  std::vector<const double*> blocks = {&theta, &scale, trans};
  if (estimate_delta) blocks.push_back(&delta);
  Eigen::Matrix<double, 5, 5> C = Eigen::Matrix<double, 5, 5>::Zero();
  if (cov.Compute(blocks, &problem)) {
    Eigen::Matrix<double, 5, 5, Eigen::RowMajor> full = Eigen::Matrix<double, 5, 5, Eigen::RowMajor>::Zero();
    cov.GetCovarianceMatrix(blocks, full.data());
    // GetCovarianceMatrix packs the blocks' rows densely: nparam × nparam.
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> packed(full.data(), nparam, nparam);
    C.topLeftCorner(nparam, nparam) = packed * a.chi2_scale;
  } else {
    C.setConstant(kNaN);
  }
  a.rotation_std_rad = std::sqrt(C(0, 0));
  a.scale_std = std::sqrt(C(1, 1));
  a.translation_std_m = Eigen::Vector2d(std::sqrt(C(2, 2)), std::sqrt(C(3, 3)));
  a.time_offset_std_s = estimate_delta ? std::sqrt(C(4, 4)) : 0.0;
  a.correlation.setIdentity();
  for (int i = 0; i < nparam; ++i)
    for (int j = 0; j < nparam; ++j)
      if (i != j) a.correlation(i, j) = C(i, j) / std::sqrt(C(i, i) * C(j, j));
  return a;
}

Eigen::MatrixXd apply_alignment(const TrackAlignment& a, const Eigen::MatrixXd& ne_m) {
  if (ne_m.cols() != 2)
    throw InputError("ne_m", "(" + std::to_string(ne_m.rows()) + ", " + std::to_string(ne_m.cols()) + ")",
                     "expected shape (n, 2)");
  const double c = std::cos(a.rotation_rad), s = std::sin(a.rotation_rad);
  Eigen::MatrixXd out(ne_m.rows(), 2);
  for (Eigen::Index i = 0; i < ne_m.rows(); ++i) {
    out(i, 0) = a.scale * (c * ne_m(i, 0) - s * ne_m(i, 1)) + a.translation_m[0];
    out(i, 1) = a.scale * (s * ne_m(i, 0) + c * ne_m(i, 1)) + a.translation_m[1];
  }
  return out;
}

}  // namespace mvp
