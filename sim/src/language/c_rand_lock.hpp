#pragma once
//! \file c_rand_lock.hpp
//! The one lock around the C library's rand() state, private to the language classifiers. libsvm
//! draws its probability-calibration folds and liblinear's dual coordinate descent its visiting
//! order with rand(), whose state is process-wide: a fit that uses it seeds it (srand) and holds
//! this lock for the whole fit, so that its draws do not depend on what other threads do.

#include <mutex>

namespace hazsim {

//! The mutex every rand()-drawing fit holds from its srand to its last draw.
std::mutex& c_rand_mutex();

} // namespace hazsim
