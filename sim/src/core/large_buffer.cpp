#include "hazsim/core/large_buffer.hpp"

#include <cstdlib>
#include <new>
#include <sys/mman.h>

namespace hazsim {
namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
}

template <class T> LargeBuffer<T>::LargeBuffer(std::size_t count) : size_(count) {
  if (count == 0) {
    return;
  }
  if (count * sizeof(T) < kHugePage) {
    data_.reset(static_cast<T*>(std::malloc(count * sizeof(T)))); // small: huge pages would only waste memory
    if (!data_) {
      throw std::bad_alloc();
    }
    return;
  }
  // aligned_alloc needs a size that is a multiple of the alignment.
  const std::size_t bytes = (count * sizeof(T) + kHugePage - 1) / kHugePage * kHugePage;
  void* memory = std::aligned_alloc(kHugePage, bytes);
  if (memory == nullptr) {
    throw std::bad_alloc();
  }
  ::madvise(memory, bytes, MADV_HUGEPAGE); // a hint: without huge pages it is merely slower
  data_.reset(static_cast<T*>(memory));
}

template <class T> void LargeBuffer<T>::Free::operator()(T* pointer) const { std::free(pointer); }

template class LargeBuffer<float>;
template class LargeBuffer<double>;

} // namespace hazsim
