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
  double prior_gain = 2.0;     // prior mean = offset + prior_gain × surrogate score in [0,1]
  double prior_offset = 3.0;   // the offset before any rating; later the fitted one
  double offset_weight = 2.0;  // pseudo-observations behind prior_offset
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
  double offset() const { return offset_; }
  double best_rating() const { return best_; }

 private:
  double kernel(std::span<const float> a, std::span<const float> b) const;
  double covariance(const Observation& a, const Observation& b) const;
  double fit_with(double ell);  // returns the log marginal likelihood

  DesignerModelParams p_;
  std::vector<Observation> obs_;
  double ell_ = 0.35;
  double offset_ = 3.0;
  double best_ = 0;
  std::vector<double> chol_;   // lower Cholesky factor of K + noise² I, row-major n×n
  std::vector<double> alpha_;  // (K + noise² I)^-1 (y - prior mean)
};

}  // namespace mien::evolver
