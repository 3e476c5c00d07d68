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
  ell_ = p_.length_scales.front();
  offset_ = p_.prior_offset;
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

double DesignerModel::fit_with(double ell) {
  ell_ = ell;
  const std::size_t n = obs_.size();
  chol_.assign(n * n, 0.0);
  alpha_.assign(n, 0.0);
  if (n == 0) return 0.0;
  // K + noise² I, then its Cholesky factor in place (lower triangle).
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j <= i; ++j)
      chol_[i * n + j] = covariance(obs_[i], obs_[j]) + (i == j ? p_.noise_sd * p_.noise_sd : 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    double s = chol_[j * n + j];
    for (std::size_t k = 0; k < j; ++k) s -= chol_[j * n + k] * chol_[j * n + k];
    const double d = std::sqrt(std::max(s, 1e-12));
    chol_[j * n + j] = d;
    for (std::size_t i = j + 1; i < n; ++i) {
      double t = chol_[i * n + j];
      for (std::size_t k = 0; k < j; ++k) t -= chol_[i * n + k] * chol_[j * n + k];
      chol_[i * n + j] = t / d;
    }
  }
  // alpha = L^-T L^-1 r, r = residuals from the prior mean.
  std::vector<double> z(n);
  for (std::size_t i = 0; i < n; ++i) {
    double r = obs_[i].rating - (offset_ + p_.prior_gain * obs_[i].prior);
    for (std::size_t k = 0; k < i; ++k) r -= chol_[i * n + k] * z[k];
    z[i] = r / chol_[i * n + i];
  }
  double fit = 0, logdet = 0;
  for (std::size_t i = 0; i < n; ++i) {
    fit += z[i] * z[i];
    logdet += std::log(chol_[i * n + i]);
  }
  for (std::size_t ii = n; ii-- > 0;) {
    double t = z[ii];
    for (std::size_t k = ii + 1; k < n; ++k) t -= chol_[k * n + ii] * alpha_[k];
    alpha_[ii] = t / chol_[ii * n + ii];
  }
  return -0.5 * fit - logdet - 0.5 * static_cast<double>(n) * std::log(2.0 * kPi);
}

void DesignerModel::fit(std::vector<Observation> obs) {
  obs_ = std::move(obs);
  best_ = 0;
  double sum = 0;
  for (const auto& o : obs_) {
    if (!(o.rating >= 1 && o.rating <= 10)) throw std::invalid_argument("designer model: rating outside 1..10");
    best_ = std::max(best_, static_cast<double>(o.rating));
    sum += o.rating - p_.prior_gain * o.prior;
  }
  // The prior's offset: this designer's typical rating once the surrogate's part is
  // taken out, shrunk towards prior_offset (a designer who rates everything 3-5 is not
  // promised 7s far from the faces already seen).
  offset_ = (sum + p_.offset_weight * p_.prior_offset) / (static_cast<double>(obs_.size()) + p_.offset_weight);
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
  Prediction out;
  out.mean = offset_ + p_.prior_gain * prior;
  const double sf2 = p_.signal_sd * p_.signal_sd;
  const std::size_t n = obs_.size();
  if (n == 0) {
    out.sd = p_.signal_sd;
    return out;
  }
  // k*, mean += k*·alpha, var = sf² - |L^-1 k*|².
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double k = kernel(x, obs_[i].x);
    out.mean += k * alpha_[i];
    v[i] = k;
  }
  double q = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double t = v[i];
    for (std::size_t k = 0; k < i; ++k) t -= chol_[i * n + k] * v[k];
    v[i] = t / chol_[i * n + i];
    q += v[i] * v[i];
  }
  out.sd = std::sqrt(std::max(sf2 - q, 1e-9));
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
