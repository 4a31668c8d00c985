#pragma once
//! \file information_state_solver.hpp
//! The exact value of a mission in an InformationModel, by dynamic programming over information
//! states (docs/semantics.md §4, "The planning limit"). Because vertices' images are independent,
//! what the team knows factorises per vertex: the belief it observed there (if any) and how many
//! entries it has survived there. Surviving is evidence about the image, so a second entry
//! survives with E[s²]/E[s] over the classes still possible, not E[s]. A state's value is the
//! best, over the next vertex, of P(survive entering it) × the value after it (1 at an exit): an
//! expectation over what the arrival's observations show. Values are memoised on (vertex, arcs
//! walked, knowledge), with exact reductions (docs/semantics.md §4): a vertex that no walk can
//! still enter on its way to an exit within the step cap is left out of the key (and not
//! observed); outcomes that leave the same posterior over survival values are one; an entry count
//! that cannot change any posterior is not told apart; between two arrivals that observe news the
//! policy walks simple paths (a loop observes nothing and only costs survival); and once nothing
//! is left to observe the value is the safest walk's, in closed form.

#include "hazsim/planners/information_model.hpp"

#include <algorithm>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace hazsim {

//! What the team knows of one vertex.
struct VertexKnowledge {
  std::uint16_t observed = 0; //!< 1 + the outcome id observed there; 0 before it is observed
  std::uint8_t survived = 0;  //!< entries survived there (under the static world at most 1)
};

//! One way on and its exact value.
struct CandidateValue {
  VertexIndex vertex = kNoVertex;
  double survive = 0; //!< P(survive entering it), given everything known
  double value = 0;   //!< survive × the optimal success after it
  double arcs = 0;    //!< the arcs the mission is expected to walk from here on, following the policy
};

//! The rule of the optimal policy: the highest value; among values within 1e-12 of it (equal but
//! for rounding), the fewest expected arcs — so that a policy never walks in circles it could skip
//! at no cost; then the first. A candidate certain to kill is never chosen. The index into
//! `candidates`, or its size when none may be survived.
std::size_t best_candidate(std::span<const CandidateValue> candidates);

//! More information states than the solver may hold, or a vertex entered more than 255 times.
class SolverLimitError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

class InformationStateSolver {
public:
  //! Keeps a reference to `model`, which must outlive the solver.
  InformationStateSolver(const InformationModel& model, std::uint64_t max_states);

  //! The optimal success of a mission starting at `start`: nothing known yet, or everything under
  //! a model that knows the map; the start's neighbours are observed on arrival.
  double value_from(VertexIndex start);

  //! Every out-neighbour of `at` with its exact value, after `steps` arcs, knowing `knowledge`
  //! (one per vertex), in out-arc order; a neighbour certain to kill has survive 0 and value 0.
  //! The policy takes best_candidate() of them.
  std::vector<CandidateValue> candidates(VertexIndex at, std::uint64_t steps, std::span<const VertexKnowledge> knowledge);

  //! Information states memoised so far.
  std::uint64_t states() const { return memo_.size(); }

private:
  struct Value {
    double success = 0;
    double arcs = 0; // expected arcs still walked
  };
  double weight(const ImageClass& c, const VertexKnowledge& k) const;
  double survive_entering(VertexIndex v) const;
  bool relevant(VertexIndex w, VertexIndex at, std::uint64_t steps) const;
  bool news(VertexIndex w, VertexIndex at, std::uint64_t steps) const;
  Value arrive(VertexIndex v, std::uint64_t steps);
  Value observe(const std::vector<VertexIndex>& fresh, std::size_t i, VertexIndex at, std::uint64_t steps);
  std::string key(VertexIndex at, std::uint64_t steps) const;
  std::uint8_t survived_key(VertexIndex w) const;
  Value decide(VertexIndex at, std::uint64_t steps);
  Value value_after_entering(VertexIndex w, std::uint64_t steps);
  VertexKnowledge count_entry(VertexIndex w);
  CandidateValue candidate(VertexIndex w, std::uint64_t steps);
  bool nothing_left_to_observe(VertexIndex at, std::uint64_t steps) const;
  bool observes_news(VertexIndex w, std::uint64_t steps) const;
  // The ways a decision may take, as they are found: the best of them by best_candidate's rule.
  struct Offers {
    std::vector<CandidateValue> ways;
    double most = 0; // the highest value of a survivable way so far (what a way must beat)
    void add(VertexIndex w, double survive, double value, double expected_arcs);
    Value best() const;
  };
  void walk_quietly(VertexIndex u, std::uint64_t steps, std::uint64_t arcs, double alive, double expected_arcs,
                    Offers& offers);
  Value safest_walk(VertexIndex at, std::uint64_t steps);

  const InformationModel& model_;
  const Graph& graph_;
  const std::uint64_t max_states_;
  std::vector<std::vector<VertexIndex>> range_;         // what an arrival at v may observe
  std::vector<std::vector<std::uint32_t>> hops_;        // arcs from u to w
  std::vector<std::uint32_t> to_exit_;                  // arcs from w to the nearest exit
  std::vector<VertexKnowledge> knowledge_;
  std::vector<double> most_;                      // safest_walk's survivals
  std::vector<Value> walk_, next_walk_;           // safest_walk's
  std::vector<std::uint8_t> on_path_;             // walk_quietly's path
  Offers neighbours_;                             // safest_walk's, per vertex and arc left
  std::unordered_map<std::string, Value> memo_;
};

} // namespace hazsim
