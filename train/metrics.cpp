#include "train/metrics.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "nn/loss.h"

namespace stickbot::train {

namespace {
constexpr double kDeg = 180.0 / M_PI;
constexpr double kConstantStdDeg = 0.5;
double nan() { return std::numeric_limits<double>::quiet_NaN(); }
}  // namespace

double angle_diff_deg(double pred, double truth) { return nn::wrap_angle(pred - truth) * kDeg; }

AngleMetrics angle_metrics(const nn::Mat<float>& pred, const nn::Mat<float>& truth, const nn::Mat<float>& weights) {
  AngleMetrics m;
  const nn::Index L = truth.rows(), N = truth.cols();
  m.frames = long(N);
  auto used = [&](nn::Index l, nn::Index n) {
    return (weights.size() == 0 || weights(l, n) > 0) && std::isfinite(truth(l, n)) && std::isfinite(pred(l, n));
  };
  double abs_sum = 0;
  long abs_count = 0;
  int non_constant = 0;
  for (nn::Index l = 0; l < L; ++l) {
    LimbMetrics lm;
    double s = 0, c = 0;
    for (nn::Index n = 0; n < N; ++n)
      if (used(l, n)) { s += std::sin(truth(l, n)); c += std::cos(truth(l, n)); ++lm.frames; }
    if (lm.frames == 0) {
      lm.constant = true;
      lm.mse_deg2 = lm.rmse_deg = lm.mae_deg = lm.r2 = nan();
      m.limbs.push_back(lm);
      continue;
    }
    const double mean = std::atan2(s, c);
    double ss_res = 0, ss_tot = 0, abs_err = 0;
    double tmin = 1e300, tmax = -1e300, pmin = 1e300, pmax = -1e300;
    for (nn::Index n = 0; n < N; ++n) {
      if (!used(l, n)) continue;
      const double e = angle_diff_deg(pred(l, n), truth(l, n));
      const double dt = nn::wrap_angle(double(truth(l, n)) - mean) * kDeg;
      const double dp = nn::wrap_angle(double(pred(l, n)) - mean) * kDeg;
      ss_res += e * e;
      ss_tot += dt * dt;
      abs_err += std::abs(e);
      tmin = std::min(tmin, dt); tmax = std::max(tmax, dt);
      pmin = std::min(pmin, dp); pmax = std::max(pmax, dp);
    }
    const double n = double(lm.frames);
    lm.mse_deg2 = ss_res / n;
    lm.rmse_deg = std::sqrt(lm.mse_deg2);
    lm.mae_deg = abs_err / n;
    lm.rom_true_deg = tmax - tmin;
    lm.rom_pred_deg = pmax - pmin;
    lm.constant = std::sqrt(ss_tot / n) < kConstantStdDeg;
    lm.r2 = lm.constant ? nan() : 1.0 - ss_res / ss_tot;
    if (!lm.constant) {
      ++non_constant;
      m.rmse_deg_mean += lm.rmse_deg;
      m.r2_mean += lm.r2;
      m.mse_deg2_mean += lm.mse_deg2;
      abs_sum += abs_err;
      abs_count += lm.frames;
    }
    m.limbs.push_back(lm);
  }
  if (non_constant > 0) {
    m.rmse_deg_mean /= non_constant;
    m.r2_mean /= non_constant;
    m.mse_deg2_mean /= non_constant;
    m.mplae_deg = abs_sum / double(abs_count);
  } else {
    m.rmse_deg_mean = m.r2_mean = m.mse_deg2_mean = m.mplae_deg = nan();
  }
  return m;
}

namespace {
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json to_json(const AngleMetrics& m, const std::vector<std::string>& names) {
  nlohmann::json per = nlohmann::json::object();
  for (size_t l = 0; l < m.limbs.size(); ++l) {
    const LimbMetrics& x = m.limbs[l];
    per[l < names.size() ? names[l] : std::to_string(l)] = {
        {"rmse_deg", num(x.rmse_deg)}, {"r2", num(x.r2)}, {"mse", num(x.mse_deg2)}, {"mae_deg", num(x.mae_deg)},
        {"rom_true_deg", num(x.rom_true_deg)}, {"rom_pred_deg", num(x.rom_pred_deg)}, {"frames", x.frames},
        {"constant", x.constant}};
  }
  return {{"rmse_deg_mean", num(m.rmse_deg_mean)}, {"r2_mean", num(m.r2_mean)}, {"mse_deg2_mean", num(m.mse_deg2_mean)},
          {"mplae_deg", num(m.mplae_deg)}, {"frames", m.frames}, {"per_limb", per}};
}

namespace {
template <class Align>
double joint_error(const nn::Mat<float>& pred, const nn::Mat<float>& truth, std::vector<double>* per_joint, Align&& align) {
  const nn::Index J = truth.rows() / 3, N = truth.cols();
  std::vector<double> acc(size_t(J), 0.0);
  double total = 0;
  for (nn::Index n = 0; n < N; ++n) {
    const Eigen::Matrix3Xd p = Eigen::Map<const Eigen::Matrix3Xf>(pred.col(n).data(), 3, J).cast<double>();
    const Eigen::Matrix3Xd t = Eigen::Map<const Eigen::Matrix3Xf>(truth.col(n).data(), 3, J).cast<double>();
    const Eigen::Matrix3Xd a = align(p, t);
    for (nn::Index j = 0; j < J; ++j) {
      const double e = (a.col(j) - t.col(j)).norm();
      acc[size_t(j)] += e;
      total += e;
    }
  }
  if (per_joint) {
    per_joint->resize(size_t(J));
    for (nn::Index j = 0; j < J; ++j) (*per_joint)[size_t(j)] = N ? 1000.0 * acc[size_t(j)] / double(N) : nan();
  }
  return N && J ? 1000.0 * total / double(N * J) : nan();
}
}  // namespace

double mpjpe_mm(const nn::Mat<float>& pred, const nn::Mat<float>& truth, std::vector<double>* per_joint) {
  return joint_error(pred, truth, per_joint, [](const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd&) { return p; });
}

double pa_mpjpe_mm(const nn::Mat<float>& pred, const nn::Mat<float>& truth, std::vector<double>* per_joint) {
  return joint_error(pred, truth, per_joint, [](const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& t) { return procrustes_align(p, t); });
}

double n_mpjpe_mm(const nn::Mat<float>& pred, const nn::Mat<float>& truth, std::vector<double>* per_joint) {
  return joint_error(pred, truth, per_joint, [](const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& t) -> Eigen::Matrix3Xd {
    const double pp = p.squaredNorm();
    return pp > 0 ? Eigen::Matrix3Xd(((p.array() * t.array()).sum() / pp) * p) : p;
  });
}

Eigen::Matrix3Xd procrustes_align(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  const Eigen::Vector3d ma = a.rowwise().mean(), mb = b.rowwise().mean();
  const Eigen::Matrix3Xd A = a.colwise() - ma, B = b.colwise() - mb;
  const double va = A.squaredNorm();
  if (va <= 0) return mb.replicate(1, a.cols());  // a single point: only the translation is defined
  const Eigen::Matrix3d H = B * A.transpose();  // sum b a^T
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;  // no reflections
  const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  const double s = (svd.singularValues().asDiagonal() * D).trace() / va;
  return (s * R * A).colwise() + mb;
}

OlsModel OlsModel::fit(const nn::Mat<float>& x, const nn::Mat<float>& y, const nn::Mat<float>& w) {
  const nn::Index F = x.rows(), N = x.cols(), O = y.rows();
  nn::Mat<double> Xa(F + 1, N);
  Xa.topRows(F) = x.cast<double>();
  Xa.row(F).setOnes();
  OlsModel m;
  m.W.resize(O, F + 1);
  const double ridge = 1e-6 * double(N);
  const bool weighted = w.size() && (w.array() != 1.f).any();
  if (!weighted) {
    nn::Mat<double> A = Xa * Xa.transpose();
    A.diagonal().array() += ridge;
    const Eigen::LDLT<nn::Mat<double>> ldlt(A);
    m.W = ldlt.solve(Xa * y.cast<double>().transpose()).transpose();
    return m;
  }
  for (nn::Index o = 0; o < O; ++o) {  // weighted least squares, one output at a time
    const nn::Vec<double> wo = w.row(o).transpose().cast<double>();
    nn::Mat<double> A = Xa * wo.asDiagonal() * Xa.transpose();
    A.diagonal().array() += ridge;
    const nn::Vec<double> b = Xa * (wo.array() * y.row(o).transpose().cast<double>().array()).matrix();
    m.W.row(o) = Eigen::LDLT<nn::Mat<double>>(A).solve(b).transpose();
  }
  return m;
}

nn::Mat<float> OlsModel::predict(const nn::Mat<float>& x) const {
  const nn::Index F = W.cols() - 1;
  return ((W.leftCols(F) * x.cast<double>()).colwise() + W.col(F)).cast<float>();
}

}  // namespace stickbot::train
