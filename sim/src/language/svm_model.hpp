#pragma once
//! \file svm_model.hpp
//! The fitted one-vs-one model of an SvmClassifier, shared by the code that fits and queries it
//! (svm_classifier.cpp) and the code that saves and loads it (svm_model_io.cpp); private to
//! libhazsim, since callers see the model only through SvmClassifier.
//!
//! The model is held in libsvm's layout but in memory hazsim owns, so that models fitted by
//! hazsim's parallel binary problems, taken over from svm_train or read from a file are all the
//! same thing. Support vectors are precomputed-kernel references to rows of `basis` (the distinct
//! training vectors that are support vectors), so a query needs its kernel values against `basis`
//! only; `view` is the svm_model that libsvm's predict functions read.

#include "hazsim/language/svm_classifier.hpp"

#include <libsvm/svm.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace hazsim {

struct SvmClassifier::Model {
  SvmKernelFunction kernel;
  FeatureMatrix basis;
  std::vector<int> sv_basis;                        //!< basis row of each support vector
  std::vector<int> label;                           //!< classes, ascending levels
  std::vector<int> support_count;                   //!< support vectors per class (libsvm's nSV)
  std::vector<double> rho;                          //!< one per pair
  std::vector<double> probability_a, probability_b; //!< Platt sigmoids per pair (empty: none)
  std::vector<std::vector<double>> coefficients;    //!< k − 1 rows, one value per support vector

  //! What `view` points into; rebuilt by bind.
  std::vector<svm_node> sv_nodes;
  std::vector<svm_node*> sv_pointers;
  std::vector<double*> coefficient_rows;
  svm_model view{};

  std::size_t classes() const { return label.size(); }
  std::size_t support_vectors() const { return sv_basis.size(); }
  int dimensions() const { return static_cast<int>(basis.cols()); }

  //! Points `view` at the vectors above; call once they are complete (and again if they change,
  //! since it holds their addresses).
  void bind();
  //! Keeps only the distinct training vectors the support vectors use, renumbered in order.
  void set_support_vectors(const FeatureMatrix& distinct, const std::vector<std::uint32_t>& distinct_of_sv);
  //! Kernel rows of queries against the basis, in libsvm's precomputed layout (one row per query).
  std::vector<svm_node> query_rows(const FeatureMatrix& queries) const;
};

} // namespace hazsim
