#pragma once
//! \file vision_surrogate.hpp
//! The calibrated surrogate CNN: a documented stochastic model of a CNN's danger confidence for
//! an image, for users without the dataset's images or a trained network. It is not a CNN, and
//! every file, table and plot made from it says "surrogate".
//!
//! For an image with vote counts v (n votes), with parameters σ (noise), ρ (lapse rate),
//! T (temperature) and α (smoothing):
//!   p̃_d = (v_d + α) / (n + 5α)             the smoothed vote PMF (α > 0 keeps log p̃ finite)
//!   with probability 1 − ρ the network reads the image:   z_d = log p̃_d + σ ε_d
//!   with probability ρ it lapses and its logits carry no information about it:  z_d = σ ε_d
//!   c = softmax(z / T)                      the confidence vector;  y_V = argmax_d z_d
//! with ε_d ~ N(0, 1) independent. σ spreads the estimate over the levels the annotators voted for
//! (mostly near the mode), while lapses put it anywhere, so (σ, ρ) together set both how often the
//! estimate is right and how far it lands when it is wrong — enough to imitate every row of the
//! paper's Table I (see vision_surrogate_fit.hpp). T changes the confidence but never y_V.
//!
//! Randomness: image `i` uses RandomStream(seed, RandomPurpose::vision_surrogate, i): one uniform
//! u decides the lapse (u < ρ), then five normals ε_1..ε_5. The noise is therefore fixed per image
//! and seed, whatever the parameters, the other images or the thread count.

#include "hazsim/core/danger.hpp"
#include "hazsim/core/gauss_hermite.hpp"

#include <array>
#include <cstdint>
#include <string_view>

namespace hazsim {

//! Names the model's definition in the vision cache's inputs key; change it whenever the model
//! or its noise stream changes meaning, so that caches made by the old definition are rebuilt.
inline constexpr std::string_view kVisionSurrogateModel = "hazsim-vision-surrogate-1";

//! The surrogate's parameters (σ, ρ, T, α of the file comment).
struct SurrogateParameters {
  double noise_sd = 1.0;    //!< σ > 0, on the scale of log-probabilities
  double lapse_rate = 0.0;  //!< ρ in [0, 1]
  double temperature = 1.0; //!< T > 0
  double smoothing = 0.5;   //!< α > 0, pseudo-votes per level (Jeffreys); fixed, not fitted

  //! Throws std::invalid_argument for a value outside its range.
  void validate() const;
};

//! (v_d + α) / (n + 5α).
DangerPmf smoothed_vote_pmf(const DangerVotes& votes, double smoothing);

//! One image's surrogate output.
struct SurrogateOutput {
  int level = 0;         //!< y_V
  DangerPmf confidence{}; //!< c
  bool lapsed = false;   //!< whether this image's draw was a lapse
};

//! The logits z of dataset image `image` under `seed` (T is not used), and whether it lapsed.
std::array<double, kDangerLevels> surrogate_logits(const DangerVotes& votes, const SurrogateParameters& parameters,
                                                   std::uint64_t seed, std::uint64_t image, bool& lapsed);

//! softmax(z / T).
DangerPmf surrogate_confidence(const std::array<double, kDangerLevels>& logits, double temperature);

//! The surrogate's output for dataset image `image` under `seed`.
SurrogateOutput surrogate_output(const DangerVotes& votes, const SurrogateParameters& parameters, std::uint64_t seed,
                                 std::uint64_t image);

//! The exact distribution of y_V over the noise: (1 − ρ) P(argmax (log p̃ + σε) = k) + ρ / 5,
//! where P(argmax = k) = E_X[Π_{j≠k} Φ((log p̃_k − log p̃_j) / σ + X)] is integrated with `rule`.
DangerPmf surrogate_level_distribution(const DangerVotes& votes, const SurrogateParameters& parameters,
                                       const GaussHermiteRule& rule);

} // namespace hazsim
