#pragma once
//! \file svm_classifier.hpp
//! Support vector machines for the word classifiers: libsvm's C-SVC with a linear, polynomial or
//! RBF kernel, one-vs-one over the danger levels (the library and the formulation scikit-learn's
//! SVC wraps). gamma is scikit-learn's "scale": 1 / (d · Var(X)) over every feature value.
//!
//! Kernel values come from hazsim, the optimisation from libsvm. The training data repeats words
//! (31K tuples, 2.5K distinct vectors), so the kernel between every pair of distinct training
//! vectors is computed once and handed to libsvm as its documented precomputed kernel, each
//! tuple's row naming its distinct vector; libsvm's solver then looks kernel values up instead of
//! evaluating them one sparse dot product at a time. The values are computed with libsvm's own
//! formulas in libsvm's order of operations (svm_kernel.hpp), so the fitted model and its
//! predictions are bit for bit those of libsvm evaluating the kernels itself (a test checks this).
//! The table grows with the square of the distinct training vectors (2.6K words: 110 MB); a fit
//! that would need more than 4 GB is refused with a UsageError.
//!
//! libsvm trains its k(k − 1)/2 binary problems one after the other. Without probabilities this
//! class trains them as parallel tasks, each with libsvm's own svm_train on exactly the binary
//! problem libsvm would form, and assembles the one-vs-one model the way svm_train does, so the
//! model and its predictions are libsvm's. Classes are ordered by level, so a tie of the pairwise
//! votes goes to the lower level (libsvm takes the first class in its order).
//!
//! With probabilities the whole model is trained by one svm_train call with libsvm's -b 1: Platt
//! scaling of each binary problem from an internal 5-fold cross-validation whose folds libsvm
//! draws with C rand(). Such fits are seeded (srand) and serialised with a lock, so they are
//! reproducible as long as nothing else in the process calls rand() meanwhile (nothing in hazsim
//! does); they run on one thread while other work (the folds of a cross-validation) can use the
//! others. hazsim asks for probabilities only where they are stored: the language cache's final
//! model. Table II and the K-fold likelihood need levels only and skip the ~5× cost. Predicted
//! levels always come from the pairwise vote (as scikit-learn's predict), so they agree with the
//! models fitted without probabilities; the probabilities' argmax can differ.

#include "hazsim/language/classifier.hpp"
#include "hazsim/language/svm_kernel.hpp"

#include <memory>

namespace hazsim {

struct SvmParameters {
  SvmKernel kernel = SvmKernel::rbf;
  double C = 1;
  int degree = 3;          //!< polynomial kernel (γ⟨x, x'⟩ + coef0)^degree
  double coef0 = 0;        //!< polynomial kernel
  double tolerance = 1e-3; //!< libsvm's stopping tolerance eps (scikit-learn's tol)
  bool shrinking = true;
};

class SvmClassifier final : public Classifier {
public:
  SvmClassifier(std::string name, SvmParameters parameters, ClassifierSettings settings);
  ~SvmClassifier() override;

  std::string name() const override { return name_; }
  std::string solver() const override { return "libsvm C-SVC, one-vs-one"; }
  std::string parameters_json() const override;
  void fit(const FeatureMatrix& features, std::span<const int> labels) override;
  std::vector<int> predict(const FeatureMatrix& features) const override;
  bool has_probabilities() const override;
  std::vector<DangerPmf> predict_probabilities(const FeatureMatrix& features) const override;
  void save(const h5::Node& group) const override;

  //! Reads a model written by save (the group's `name` attribute names it).
  static std::unique_ptr<SvmClassifier> load(const h5::Node& group);

  //! The kernel's γ of the fitted model ("scale", resolved on the training features).
  double gamma() const;
  //! Number of support vectors of the fitted model.
  std::size_t support_vector_count() const;
  //! The decision values of the k(k − 1)/2 one-vs-one classifiers for one feature vector, in
  //! libsvm's order (1 vs 2, 1 vs 3, …, 4 vs 5 for the levels present).
  std::vector<double> decision_values(std::span<const double> features) const;

  struct Model; //!< the fitted libsvm model (opaque)

private:
  const Model& fitted() const;

  std::string name_;
  SvmParameters parameters_;
  ClassifierSettings settings_;
  std::unique_ptr<Model> model_;
};

} // namespace hazsim
