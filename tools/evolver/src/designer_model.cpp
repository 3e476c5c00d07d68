// designer_model.cpp — GP regression of one designer's ratings (see designer_model.hpp).
#include "mien/evolver/designer_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mien::evolver {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

DesignerModel::DesignerModel(DesignerModelParams p) : p_(std::move(p)) {
  if (p_.length_scales.empty()) throw std::invalid_argument("designer model: no length scale");
  if (!(p_.offset_sd > 0) || !(p_.gain_sd > 0)) throw std::invalid_argument("designer model: prior s.d. must be > 0");
  ell_ = p_.length_scales.front();
  fit({});
}

double DesignerModel::kernel(std::span<const float> a, std::span<const float> b) const {
  double d2 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = static_cast<double>(a[i]) - b[i];
    d2 += d * d;
  }
  return p_.signal_sd * p_.signal_sd * std::exp(-d2 / (2.0 * ell_ * ell_));
}

double DesignerModel::covariance(const Observation& a, const Observation& b) const {
  return kernel(a.x, b.x) + (a.eight == b.eight ? p_.eight_sd * p_.eight_sd : 0.0);
}

std::vector<double> DesignerModel::solve(std::vector<double> v) const {
  const std::size_t n = obs_.size();
  for (std::size_t i = 0; i < n; ++i) {  // L z = v
    double t = v[i];
    for (std::size_t k = 0; k < i; ++k) t -= chol_[i * n + k] * v[k];
    v[i] = t / chol_[i * n + i];
  }
  for (std::size_t i = n; i-- > 0;) {  // L^T x = z
    double t = v[i];
    for (std::size_t k = i + 1; k < n; ++k) t -= chol_[k * n + i] * v[k];
    v[i] = t / chol_[i * n + i];
  }
  return v;
}

double DesignerModel::fit_with(double ell) {
  ell_ = ell;
  const std::size_t n = obs_.size();
  const double b[2] = {p_.prior_offset, p_.prior_gain};
  const double binv[2] = {1.0 / (p_.offset_sd * p_.offset_sd), 1.0 / (p_.gain_sd * p_.gain_sd)};
  chol_.assign(n * n, 0.0);
  // K + noise² I, then its Cholesky factor in place (lower triangle).
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j <= i; ++j)
      chol_[i * n + j] = covariance(obs_[i], obs_[j]) + (i == j ? p_.noise_sd * p_.noise_sd : 0.0);
  double logdet = 0;  // log |K + noise² I|
  for (std::size_t j = 0; j < n; ++j) {
    double s = chol_[j * n + j];
    for (std::size_t k = 0; k < j; ++k) s -= chol_[j * n + k] * chol_[j * n + k];
    const double d = std::sqrt(std::max(s, 1e-12));
    chol_[j * n + j] = d;
    logdet += 2.0 * std::log(d);
    for (std::size_t i = j + 1; i < n; ++i) {
      double t = chol_[i * n + j];
      for (std::size_t k = 0; k < j; ++k) t -= chol_[i * n + k] * chol_[j * n + k];
      chol_[i * n + j] = t / d;
    }
  }
  // The basis H (rows 1 and the surrogate score), K^-1 y and W = K^-1 H^T.
  std::vector<double> y(n), h0(n, 1.0), h1(n);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = obs_[i].rating;
    h1[i] = obs_[i].prior;
  }
  const auto ky = solve(y), w0 = solve(h0), w1 = solve(h1);
  w_.assign(2 * n, 0.0);
  double hkh[4] = {}, hky[2] = {};
  for (std::size_t i = 0; i < n; ++i) {
    w_[2 * i] = w0[i];
    w_[2 * i + 1] = w1[i];
    hkh[0] += h0[i] * w0[i];
    hkh[1] += h0[i] * w1[i];
    hkh[3] += h1[i] * w1[i];
    hky[0] += h0[i] * ky[i];
    hky[1] += h1[i] * ky[i];
  }
  hkh[2] = hkh[1];
  // A = B^-1 + H K^-1 H^T; beta = A^-1 (H K^-1 y + B^-1 b) (eq. 2.42).
  const double a[4] = {binv[0] + hkh[0], hkh[1], hkh[2], binv[1] + hkh[3]};
  const double det = a[0] * a[3] - a[1] * a[2];
  a_inv_[0] = a[3] / det;
  a_inv_[1] = -a[1] / det;
  a_inv_[2] = -a[2] / det;
  a_inv_[3] = a[0] / det;
  const double rhs[2] = {hky[0] + binv[0] * b[0], hky[1] + binv[1] * b[1]};
  beta_[0] = a_inv_[0] * rhs[0] + a_inv_[1] * rhs[1];
  beta_[1] = a_inv_[2] * rhs[0] + a_inv_[3] * rhs[1];
  alpha_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) alpha_[i] = ky[i] - w0[i] * beta_[0] - w1[i] * beta_[1];
  // log p(y) with the coefficients integrated out (eq. 2.43): y ~ N(H^T b, K + H^T B H),
  // by the matrix determinant lemma and the Woodbury identity.
  double quad = 0;
  for (std::size_t i = 0; i < n; ++i) quad += (y[i] - b[0] - b[1] * h1[i]) * (ky[i] - w0[i] * b[0] - w1[i] * b[1]);
  const double u[2] = {hky[0] - hkh[0] * b[0] - hkh[1] * b[1], hky[1] - hkh[2] * b[0] - hkh[3] * b[1]};
  quad -= u[0] * (a_inv_[0] * u[0] + a_inv_[1] * u[1]) + u[1] * (a_inv_[2] * u[0] + a_inv_[3] * u[1]);
  const double logdet_all = logdet + std::log(det) - std::log(binv[0]) - std::log(binv[1]);
  return -0.5 * quad - 0.5 * logdet_all - 0.5 * static_cast<double>(n) * std::log(2.0 * kPi);
}

void DesignerModel::fit(std::vector<Observation> obs) {
  obs_ = std::move(obs);
  best_ = 0;
  for (const auto& o : obs_) {
    if (!(o.rating >= 1 && o.rating <= 10)) throw std::invalid_argument("designer model: rating outside 1..10");
    best_ = std::max(best_, static_cast<double>(o.rating));
  }
  if (obs_.size() < 8) {
    fit_with(p_.length_scales.front());
    return;
  }
  double best_ll = -std::numeric_limits<double>::infinity(), best_ell = p_.length_scales.front();
  for (double ell : p_.length_scales) {
    const double ll = fit_with(ell);
    if (ll > best_ll) {
      best_ll = ll;
      best_ell = ell;
    }
  }
  fit_with(best_ell);
}

Prediction DesignerModel::predict(std::span<const float> x, float prior) const {
  // mean = h*·beta + k*·alpha; var = sf² - k*^T K^-1 k* + R^T A^-1 R, R = h* - H K^-1 k*
  // (eq. 2.42).
  Prediction out;
  out.mean = beta_[0] + beta_[1] * prior;
  const std::size_t n = obs_.size();
  std::vector<double> v(n);
  double r[2] = {1.0, prior};
  for (std::size_t i = 0; i < n; ++i) {
    const double k = kernel(x, obs_[i].x);
    out.mean += k * alpha_[i];
    r[0] -= w_[2 * i] * k;
    r[1] -= w_[2 * i + 1] * k;
    v[i] = k;
  }
  double q = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double t = v[i];
    for (std::size_t k = 0; k < i; ++k) t -= chol_[i * n + k] * v[k];
    v[i] = t / chol_[i * n + i];
    q += v[i] * v[i];
  }
  const double coef = r[0] * (a_inv_[0] * r[0] + a_inv_[1] * r[1]) + r[1] * (a_inv_[2] * r[0] + a_inv_[3] * r[1]);
  out.sd = std::sqrt(std::max(p_.signal_sd * p_.signal_sd - q + coef, 1e-9));
  return out;
}

double DesignerModel::expected_improvement(const Prediction& p, double best) {
  if (p.sd <= 1e-9) return std::max(0.0, p.mean - best);
  const double z = (p.mean - best) / p.sd;
  const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
  const double cdf = 0.5 * std::erfc(-z / std::sqrt(2.0));
  return (p.mean - best) * cdf + p.sd * pdf;
}

}  // namespace mien::evolver
