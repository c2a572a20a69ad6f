#pragma once

#include <vector>

namespace nbv {

/// The model probabilities p_k,i = P(M_i | D_1:k, u_1:k-1) (paper Sec. III-C), kept as
/// log-probabilities so that likelihoods of 1e-300 or 0 never give NaN or a stuck zero.
class ModelBelief {
 public:
  /// Eq. (15): P(M_i | D_0, u_0) = P_o,i. `floor` in [0, 1 / num_models): after every update
  /// each probability is raised to at least `floor` (then renormalised), so a model wrongly
  /// ruled out by a bad frame can recover. Throws std::invalid_argument naming the value
  /// when `priors` is empty, has a negative or non-finite entry, does not sum to 1 within
  /// 1e-6, or `floor` is out of range.
  explicit ModelBelief(const std::vector<double>& priors, double floor = 1e-9);

  /// Eq. (7) with Eq. (14): p_k,i = p(D_k | D_1:k-1, M_i) p_k-1,i * eta_1, given the log
  /// marginal likelihoods log p(D_k | D_1:k-1, M_i) (Eq. 10). -inf is allowed (that model
  /// goes to the floor); if every entry is -inf the update carries no information and the
  /// belief is unchanged. Throws std::invalid_argument for a wrong size, NaN or +inf.
  void Update(const std::vector<double>& log_likelihoods);

  /// The posterior log p_k,i + log L_i - log sum (no floor) without changing this belief.
  std::vector<double> PosteriorLog(const std::vector<double>& log_likelihoods) const;

  int num_models() const { return static_cast<int>(log_p_.size()); }
  const std::vector<double>& log_probabilities() const { return log_p_; }
  std::vector<double> Probabilities() const;
  double probability(int i) const;
  int MostLikely() const;
  /// Eq. (4): H = -sum p log2 p (bits).
  double EntropyBits() const;
  double floor() const { return floor_; }

  /// -sum p log2 p of a probability vector (0 log 0 = 0) (bits).
  static double EntropyBits(const std::vector<double>& probabilities);
  /// Entropy (bits) of the normalised distribution exp(log_weights) / sum; finite for any
  /// input with at least one finite entry.
  static double EntropyBitsFromLog(const std::vector<double>& log_weights);

 private:
  std::vector<double> log_p_;
  double floor_;
};

/// log(sum exp(v)), -inf for an empty or all -inf input.
double LogSumExp(const std::vector<double>& v);

}  // namespace nbv
