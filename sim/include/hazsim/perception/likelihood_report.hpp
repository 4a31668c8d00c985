#pragma once
//! \file likelihood_report.hpp
//! A sensing likelihood as text, and the two properties the paper observes in its Fig. 6: each
//! row's largest entry lies on the diagonal (argmax_d l(i | d) = i), and the diagonal is higher at
//! the extreme levels 1 and 5 than at 2, 3 and 4.

#include "hazsim/perception/likelihood_matrix.hpp"

#include <string>

namespace hazsim {

//! The two observations, measured.
struct LikelihoodShape {
  int rows_peaking_on_diagonal = 0; //!< rows i (of 5) with argmax_d l(i | d) = i
  bool extremes_highest = false;    //!< min(l(1|1), l(5|5)) > max(l(2|2), l(3|3), l(4|4))
};

//! Measures them for one likelihood.
LikelihoodShape likelihood_shape(const LikelihoodMatrix& likelihood);

//! The matrix with estimate rows and truth columns, indented by `indent`, and its shape.
std::string likelihood_text(const LikelihoodMatrix& likelihood, std::string_view indent = "  ");

} // namespace hazsim
