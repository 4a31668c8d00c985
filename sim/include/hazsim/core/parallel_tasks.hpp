#pragma once
//! \file parallel_tasks.hpp
//! Independent pieces of work (the models of a table, the binary problems of an SVM) run as OpenMP
//! tasks. Called inside a parallel region — a fold of a cross-validation, say — the tasks join the
//! enclosing team, so nested work keeps both cores busy instead of running on one thread.

#include <cstddef>
#include <functional>

namespace hazsim {

//! Runs body(0), …, body(count − 1), possibly concurrently, and returns when all have finished.
//! An exception from a body is rethrown after every task has finished (the lowest index's first).
//! Bodies must not share mutable state; results written to per-index slots stay deterministic.
void run_tasks(std::size_t count, const std::function<void(std::size_t)>& body);

} // namespace hazsim
