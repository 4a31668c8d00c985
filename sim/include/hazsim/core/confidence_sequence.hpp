#pragma once
//! \file confidence_sequence.hpp
//! Anytime-valid 95 % intervals for a sweep that looks at its results as they come in
//! (docs/semantics.md §6.1). A confidence sequence (C_n) covers the true value at *every* n at
//! once with probability ≥ 1 − α, so a sweep may check it after every block and stop whenever it
//! likes without breaking the guarantee; a fixed-n interval checked that way does not.
//!
//! Both sequences here are conjugate-mixture likelihood-ratio sequences (Robbins 1970; Howard,
//! Ramdas, McAuliffe & Sekhon 2021, "Time-uniform, nonparametric, nonasymptotic confidence
//! sequences", Ann. Statist. 49(2), §3): for a candidate distribution q of one run's outcome,
//!   M_n(q) = ∫ Πᵢ θ(xᵢ)/q(xᵢ) dDirichlet(θ; ½, …, ½)
//! is a nonnegative martingale of mean 1 under q, so by Ville's inequality
//! P(∃n: M_n(q_true) ≥ 1/α) ≤ α, and C_n = {q : M_n(q) < 1/α} is a confidence sequence. M_n depends
//! on the runs only through their counts, so the interval after a block is the same whatever
//! the order inside it (and so whatever the threads or ranks). The Jeffreys mixture ½ was chosen
//! before any sweep was run with it.
//!   - A success rate: two outcomes (success, failure), the Beta(½, ½) mixture; C_n is an interval.
//!   - A paired difference of two cells: three outcomes per run (only A succeeds, only B succeeds,
//!     both or neither), the Dirichlet(½, ½, ½) mixture, and the interval of Δ = q_A − q_B over
//!     the distributions in C_n (a projection of a convex set, so an interval).

#include "hazsim/core/stats.hpp"

#include <cstdint>

namespace hazsim {

//! α of every confidence sequence: two-sided 95 %.
inline constexpr double kSequenceAlpha = 0.05;

//! The anytime-valid interval of a success rate after `n` runs with `successes`; [0, 1] for n = 0.
Interval rate_confidence_sequence(std::uint64_t successes, std::uint64_t n, double alpha = kSequenceAlpha);

//! The anytime-valid interval of rate(A) − rate(B) over paired runs (counts of the runs so far).
Interval difference_confidence_sequence(const PairedCounts& counts, double alpha = kSequenceAlpha);

//! Whether 0 lies outside difference_confidence_sequence — the sequential paired test: under a
//! true difference of 0 it ever says so with probability ≤ α, however often it is asked. Exact
//! (one evaluation at Δ = 0, no root finding).
bool difference_excludes_zero(const PairedCounts& counts, double alpha = kSequenceAlpha);

//! The larger distance from the observed rate to an end of its anytime-valid interval.
double sequence_half_width(std::uint64_t successes, std::uint64_t n, double alpha = kSequenceAlpha);

//! The same for a paired difference: the larger distance from the observed difference to an end
//! of difference_confidence_sequence (1 before any run).
double difference_half_width(const PairedCounts& counts, double alpha = kSequenceAlpha);

//! The fewest (even) runs after which a cell's anytime-valid half-width is at most `half_width`
//! whatever its successes (the widest is near rate ½): the run cap of a precision target.
std::uint64_t sequence_runs_for(double half_width, double alpha = kSequenceAlpha);

//! The same for the Wilson interval of a run count fixed in advance: the fixed design that gives
//! the same worst-case half-width, which a precision target's missions are compared with.
std::uint64_t fixed_runs_for(double half_width, double z = kZ95);

} // namespace hazsim
