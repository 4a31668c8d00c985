#pragma once
//! \file world.hpp
//! The world of one Monte Carlo run: where the team starts, which image each vertex shows, and
//! the danger met on entering a vertex. Every draw comes from a counter-based stream keyed by the
//! run (and vertex, and visit) — never by thread, planner, modality or τ — so run r is the same
//! world in every cell and all comparisons between cells are paired.

#include "hazsim/engine/hazard_timeline.hpp"
#include "hazsim/map/graph.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

class Experiment;

//! A run's world. A vertex's image is drawn from its own stream, (run, vertex), the first time it
//! is asked for: a mission that sees a few hundred vertices of a map of 10⁶ draws a few hundred
//! images, not 10⁶, and every image is the one an eager draw of all of them gives. So a World is
//! used by one thread at a time (its const reads may draw).
class World {
public:
  std::uint64_t run = 0;
  VertexIndex start = 0;
  HazardTimeline hazard; //!< how the images change during the mission (empty when static)

  //! The pool image (ObservationModel index) vertex v shows at the start.
  std::uint32_t image(VertexIndex v) const {
    const std::uint32_t drawn = image_[v];
    return drawn != kNotDrawn ? drawn : draw_image(v);
  }
  //! Every vertex's image at the start (drawing those not drawn yet).
  std::span<const std::uint32_t> images() const;
  //! Sets vertex v's image at the start (an evolving hazard's time-0 level; tests).
  void set_image(VertexIndex v, std::uint32_t image) { image_[v] = image; }

  //! The danger D met on entering `vertex` for the `visit`-th time (0-based), showing pool image
  //! `image`: a draw from the image's true PMF by the uniform of the (run, vertex, visit) stream
  //! (static world: of (run, vertex)). The uniform of a first visit is drawn once per run and
  //! shared by every cell, which all meet the same draw.
  int danger_on_entry(VertexIndex vertex, std::uint64_t visit, std::uint32_t image) const;
  //! The words the human says about `vertex`'s image at the start (indices into its words, in
  //! sample_without_replacement's order), at least `k` of them (k ≤ the image's word count):
  //! drawn once per run, as many as any cell hears, and shared — L-k's words are the first k of
  //! L-m's for m > k, so each cell's are the first of the same draw.
  std::span<const std::uint32_t> words_said(VertexIndex vertex, std::uint32_t k) const;

private:
  friend void sample_world(const Experiment& experiment, std::uint64_t run, World& world);
  static constexpr std::uint32_t kNotDrawn = 0xffffffffu;
  std::uint32_t draw_image(VertexIndex v) const;

  // What a vertex has drawn in this run, valid when its stamp is the run's generation_ (so a new
  // run forgets them all without touching every vertex).
  struct VertexDraws {
    std::uint32_t uniform_stamp = 0;
    std::uint32_t words_stamp = 0;
    double entry_uniform = 0;
    std::uint32_t words_begin = 0; // in said_
    std::uint32_t words_count = 0;
  };

  const Experiment* experiment_ = nullptr;
  mutable std::vector<std::uint32_t> image_; // kNotDrawn until asked for
  mutable bool all_drawn_ = false;
  mutable std::vector<VertexDraws> draws_;
  mutable std::vector<std::uint32_t> said_;
  mutable std::vector<std::uint32_t> scratch_;
  std::uint32_t generation_ = 0;
  std::uint32_t most_words_ = 0; // the most words a cell of the experiment hears
};

//! Fills `world` for `run` (reusing its storage), its evolving hazard included.
void sample_world(const Experiment& experiment, std::uint64_t run, World& world);

//! The danger D_j met when the team enters `vertex`, showing pool image `image`, for the `visit`-th
//! time (0-based) in `run`: a fresh draw per entry (per-transition world) or one draw per vertex and
//! run (static world), from the image's true PMF.
int danger_on_entry(const Experiment& experiment, std::uint64_t run, VertexIndex vertex, std::uint64_t visit,
                    std::uint32_t image);

} // namespace hazsim
