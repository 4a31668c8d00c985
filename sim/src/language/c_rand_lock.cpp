#include "c_rand_lock.hpp"

namespace hazsim {

std::mutex& c_rand_mutex() {
  static std::mutex mutex; // guards the C library's process-wide rand() state
  return mutex;
}

} // namespace hazsim
