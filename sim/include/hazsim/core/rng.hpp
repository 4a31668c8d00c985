#pragma once
//! \file rng.hpp
//! Counter-based random streams (Random123's Philox4x64-10). A stream is a pure function of its
//! key — (seed, purpose) — and its counter — (a, b, c), e.g. (run, vertex, visit) — so the numbers
//! a Monte Carlo run sees never depend on the thread that runs it, nor on the order of runs, and
//! run r sees the same world under every planner, modality and τ. Distributions are written here,
//! not taken from <random>, whose algorithms differ between standard libraries.

#include <cstdint>
#include <vector>

namespace hazsim {

//! What a stream is used for. Distinct purposes give independent streams for the same (a, b, c).
//! Values are part of the results' reproducibility: never renumber, only add.
enum class RandomPurpose : std::uint64_t {
  test = 0,
  start_choice = 1,       //!< (run): which start vertex
  image_choice = 2,       //!< (run, vertex): which image of the segment's pool
  survival = 3,           //!< (run, vertex, visit): the danger draw on entering a vertex
  static_world = 4,       //!< (run, vertex): the once-per-run danger of a static world
  word_sampling = 5,      //!< (run, vertex): which keywords the human says
  planner = 6,            //!< (run, step): a planner's own randomness
  vision_surrogate = 7,   //!< (image): the surrogate CNN's noise
  fusion_table = 8,       //!< (repeat, image): keywords drawn for Table III
  knn_tie_break = 9,      //!< (): the random order of a k-NN's equidistant training tuples
  fixed_image_choice = 10, //!< (vertex): the image of a vertex when images are fixed for all runs
  tempering_fit = 11,     //!< (draw, image): keywords drawn when fitting the fusion exponents α_k
  reliability_words = 12, //!< (draw, image): keywords drawn for the reliability of ŝ
  reliability_outcome = 13, //!< (draw, image): the realised survival of the reliability of ŝ
  hazard_growth = 14,     //!< (run, vertex): ξ_v, a vertex's growth rate in the linear-spread hazard
  hazard_spread = 15,     //!< (run, lower vertex, higher vertex): λ_uv, a link's spread coefficient
  hazard_image = 16,      //!< (run, vertex, version): the image a vertex shows after its version-th level change
  hazard_words = 17,      //!< (run, vertex, version ≥ 1): the keywords said about that image
  hazard_delay = 18,      //!< (run, from, to): the ignition-spread delay from a burning vertex to a neighbour
  hazard_ignition = 19,   //!< (run): the ignition vertices drawn from a segment
  study_generator = 20,   //!< (scenario, draw): a study generator's hazards (seeded by the family's generator seed)
  map_generator = 21,     //!< (floor, room): a generated building's room depths and connecting doors
  user = 1000,            //!< first value free for extensions
};

class RandomStream {
public:
  RandomStream(std::uint64_t seed, RandomPurpose purpose, std::uint64_t a = 0, std::uint64_t b = 0,
               std::uint64_t c = 0);

  //! 64 uniformly random bits.
  std::uint64_t next_u64();
  //! Uniform on [0, 1) with 53 random bits.
  double uniform();
  //! Uniform on {0, …, n − 1} without modulo bias (Lemire's method); n must be > 0.
  std::uint64_t below(std::uint64_t n);
  //! Standard normal (Box–Muller; the second value of each pair is kept for the next call).
  double normal();

private:
  void refill();

  std::uint64_t key_[2];
  std::uint64_t counter_[4]; // (a, b, c, block)
  std::uint64_t block_[4]{};
  int used_ = 4;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0;
};

//! k distinct indices of {0, …, n − 1} in random order (partial Fisher–Yates); k ≤ n.
std::vector<std::uint32_t> sample_without_replacement(RandomStream& stream, std::uint32_t n, std::uint32_t k);
//! The same draw into a caller-owned buffer (no allocation once it has grown): `out` holds the
//! k indices afterwards, equal to what the function above returns for the same stream.
void sample_without_replacement(RandomStream& stream, std::uint32_t n, std::uint32_t k, std::vector<std::uint32_t>& out);

} // namespace hazsim
