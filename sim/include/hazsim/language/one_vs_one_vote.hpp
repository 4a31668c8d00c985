#pragma once
//! \file one_vs_one_vote.hpp
//! The pairwise vote that turns k(k − 1)/2 one-vs-one decision values into one class, with
//! libsvm's rule (svm_predict_values): classifier (i, j) votes for class i when its decision value
//! is positive and for class j otherwise (so a value of exactly 0 goes to j), and the class with
//! the most votes wins, a tie going to the first of the tied classes in class order. hazsim orders
//! classes by level, so a tie goes to the lowest tied level. The liblinear one-vs-one SVM uses it
//! so that its predictions follow the same rule as the libsvm models of Table II.

#include <cstddef>
#include <span>

namespace hazsim {

//! The winning entry of `classes`; `decisions` holds one value per pair in libsvm's order
//! (0 vs 1, 0 vs 2, …, 0 vs k−1, 1 vs 2, …). std::invalid_argument when the sizes disagree or there
//! are fewer than two classes.
int one_vs_one_vote(std::span<const int> classes, std::span<const double> decisions);

} // namespace hazsim
