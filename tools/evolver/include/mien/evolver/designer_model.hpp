// mien/evolver/designer_model.hpp — the `mien` strategy's per-run model of this
// designer's ratings: Gaussian-process regression (Rasmussen & Williams 2006, ch. 2,
// algorithm 2.1) over the candidates' apex poses and onset, with the emotion's
// surrogate as its prior mean. The prior says "looks like the emotion"; the GP learns
// what *this* designer wants from every rating given so far. Candidates are chosen by
// expected improvement (Jones, Schonlau & Welch 1998) over the best rating so far.
//
// The model is a pure function of its observations (features + prior + rating), which
// the strategy keeps in its population snapshot: a resumed run or a restarted studio
// refits exactly the same model.
#pragma once

#include <span>
#include <vector>

namespace mien::evolver {

struct DesignerModelParams {
  double signal_sd = 3.0;      // GP signal s.d., in rating points (wide: explores more)
  double noise_sd = 1.0;       // a designer's rating noise (whole ratings, changing minds)
  // Ratings are partly relative to the eight they were given in (the best of a poor
  // eight still gets a 4): a random offset per eight, of this s.d., shared by its
  // eight ratings and absent from predictions for a new eight.
  double eight_sd = 3.0;
  // The prior mean is offset + gain × surrogate score in [0,1], both fitted to this
  // designer's ratings as explicit basis functions with a Gaussian prior on their
  // coefficients (Rasmussen & Williams 2006, section 2.7, eqs. 2.41-2.43): a designer
  // who rates everything 3-5 is not promised 7s far from the faces already seen, and
  // one who rates faces well that the surrogate calls unlike the emotion (the surrogate
  // is a classifier trained on synthetic faces, not this designer) weakens its pull.
  double prior_offset = 3.0;   // the offset's prior mean, rating points
  double offset_sd = 1.5;      // ... and s.d.
  double prior_gain = 2.0;     // the surrogate's gain's prior mean, rating points
  double gain_sd = 1.0;        // ... and s.d.
  // Length scales tried (maximum marginal likelihood once >= 8 observations);
  // the first is used before that.
  std::vector<double> length_scales = {0.5, 0.35, 0.25};
};

struct Observation {
  std::vector<float> x;   // features (DesignerModel::features)
  float prior = 0;        // surrogate score in [0,1]
  float rating = 0;       // 1..10
  int eight = 0;          // the shown eight it was rated in (its generation)
};

struct Prediction {
  double mean = 0;        // expected rating
  double sd = 0;          // posterior s.d. (without rating noise)
};

class DesignerModel {
 public:
  explicit DesignerModel(DesignerModelParams p = {});

  // Refits on all observations (replacing earlier ones).
  void fit(std::vector<Observation> obs);
  Prediction predict(std::span<const float> x, float prior) const;
  // Expected improvement of a prediction over `best` (rating points).
  static double expected_improvement(const Prediction& p, double best);

  std::size_t size() const { return obs_.size(); }
  double length_scale() const { return ell_; }
  double offset() const { return beta_[0]; }  // fitted offset
  double gain() const { return beta_[1]; }    // fitted surrogate gain
  double best_rating() const { return best_; }

 private:
  double kernel(std::span<const float> a, std::span<const float> b) const;
  double covariance(const Observation& a, const Observation& b) const;
  double fit_with(double ell);  // returns the log marginal likelihood
  std::vector<double> solve(std::vector<double> v) const;  // (K + noise² I)^-1 v

  DesignerModelParams p_;
  std::vector<Observation> obs_;
  double ell_ = 0.35;
  double beta_[2] = {3.0, 2.0};  // fitted (offset, gain): the posterior mean of eq. 2.42
  double a_inv_[4] = {};        // (B^-1 + H K^-1 H^T)^-1, 2x2 row-major: the coefficients' posterior covariance
  std::vector<double> w_;       // K^-1 H^T, n×2 row-major (for the predictive variance, eq. 2.42)
  double best_ = 0;
  std::vector<double> chol_;   // lower Cholesky factor of K + noise² I, row-major n×n
  std::vector<double> alpha_;  // (K + noise² I)^-1 (y - H^T beta)
};

}  // namespace mien::evolver
