#pragma once
//! \file planner.hpp
//! The planner plug-in interface (after OMPL: one small class behind a base interface, found by
//! name in a registry). At every vertex the mission asks its planner for the next vertex, given
//! what the team believes; the planner never sees the true danger. See docs/writing-a-planner.md.

#include "hazsim/core/danger.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/core/rng.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hazsim {

//! What a planner is told when a mission starts.
struct MissionStart {
  const Graph& graph;
  VertexIndex start;
  int tau;                              //!< the tolerated danger level τ
  std::span<const VertexIndex> exits;   //!< increasing index order
};

//! Everything a planner may look at when it chooses the next vertex.
struct PlanningQuery {
  const Graph& graph;
  VertexIndex current;                  //!< where the team is
  std::span<const DangerPmf> beliefs;   //!< b_j for every vertex (uniform where nothing is known)
  std::span<const double> survival;     //!< ŝ_j = Σ_{d≤τ} b_j(d) for every vertex
  std::uint64_t belief_revision;        //!< changes whenever some belief changes (a cache key)
  int tau;
  std::span<const VertexIndex> exits;
  std::uint64_t step;                   //!< arcs walked so far in this mission
  RandomStream& random;                 //!< the planner's own stream, keyed by (run, step)
};

//! A planning policy. One instance serves one thread: it may keep work arrays and caches, but it
//! must not share mutable state with other instances (they run concurrently).
class Planner {
public:
  virtual ~Planner() = default;
  //! Called before each mission; a planner that remembers things between steps resets them here.
  virtual void begin_mission(const MissionStart& start) { (void)start; }
  //! The next vertex: an out-neighbour of `query.current`, or kNoVertex when the planner sees no
  //! way to an exit (the mission then ends as "stranded"). Anything else is a PlannerError.
  virtual VertexIndex next_vertex(const PlanningQuery& query) = 0;
};

//! A planner broke its contract (e.g. returned a vertex that is not a neighbour). The message
//! names the planner; the CLI reports it as one line with exit status 2.
class PlannerError : public UsageError {
public:
  using UsageError::UsageError;
};

//! A parameter the planner cannot accept: `key` names it so that the scenario reader can point at
//! its line.
class PlannerParameterError : public std::runtime_error {
public:
  PlannerParameterError(std::string key, const std::string& problem)
      : std::runtime_error(problem), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

private:
  std::string key_;
};

//! A planner's parameters, as given in the scenario (`[[planners]]` keys other than name, label
//! and modalities). Reading a key marks it used; the registry refuses keys no planner read.
class PlannerParameters {
public:
  using Value = std::variant<bool, std::int64_t, double, std::string>;

  void set(std::string key, Value value) { values_[std::move(key)] = Entry{std::move(value), false}; }
  bool contains(std::string_view key) const { return values_.find(key) != values_.end(); }

  //! A number (a TOML integer is accepted); PlannerParameterError if it is of another type.
  double number(std::string_view key, double fallback) const;
  std::int64_t integer(std::string_view key, std::int64_t fallback) const;
  bool flag(std::string_view key, bool fallback) const;
  std::string text(std::string_view key, std::string fallback) const;

  //! Forgets which keys were read (a factory then starts from none).
  void forget_reads() const {
    for (const auto& [key, entry] : values_) {
      entry.used = false;
    }
  }
  //! Given keys that no accessor read, in key order.
  std::vector<std::string> unused() const;
  //! Every key and its value as text (for the results' record of the scenario).
  std::map<std::string, std::string, std::less<>> as_text() const;

private:
  struct Entry {
    Value value;
    mutable bool used = false;
  };
  const Entry* find(std::string_view key) const;
  std::map<std::string, Entry, std::less<>> values_;
};

//! Makes a planner from its parameters (read them with the accessors; throw
//! PlannerParameterError for a bad value).
using PlannerFactory = std::function<std::unique_ptr<Planner>(const PlannerParameters&)>;

//! Planners by name. Built-ins: `risk-aware` and `shortest-path`; plug-ins add their own.
class PlannerRegistry {
public:
  //! A registry holding the built-in planners.
  static PlannerRegistry with_builtins();

  //! Registers a planner; std::invalid_argument if the name is taken or empty.
  void add(std::string name, std::string description, PlannerFactory factory);
  bool contains(std::string_view name) const { return entries_.find(name) != entries_.end(); }
  //! Registered names, sorted.
  std::vector<std::string> names() const;
  const std::string& description(std::string_view name) const;

  //! Makes the planner `name` (which must be registered) from a copy of the parameters; throws
  //! PlannerParameterError for a bad value or a key the planner did not read.
  std::unique_ptr<Planner> create(std::string_view name, const PlannerParameters& parameters) const;

private:
  struct Entry {
    std::string description;
    PlannerFactory factory;
  };
  std::map<std::string, Entry, std::less<>> entries_;
};

//! The C symbol a plug-in library exports: `extern "C" void hazsim_register_planners(hazsim::PlannerRegistry&)`.
inline constexpr const char* kPluginEntryPoint = "hazsim_register_planners";
using PluginEntryPoint = void (*)(PlannerRegistry&);

} // namespace hazsim
