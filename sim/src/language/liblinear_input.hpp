#pragma once
//! \file liblinear_input.hpp
//! What the two liblinear-backed classifiers (logistic regression, the linear SVM) share in feeding
//! liblinear: its print hook silenced, and rows in its sparse format. Private to libhazsim.

#include <Eigen/Core>
#include <linear.h>

#include <vector>

namespace hazsim {

//! Sets liblinear's process-wide print hook to print nothing (once, whichever thread asks first).
void silence_liblinear();

//! Appends `row` (dimensions values) in liblinear's sparse format: the non-zero entries with 1-based
//! indices, the bias feature at index dimensions + 1, then the terminator (index −1).
void append_liblinear_nodes(std::vector<feature_node>& nodes, const double* row, Eigen::Index dimensions, double bias);

} // namespace hazsim
