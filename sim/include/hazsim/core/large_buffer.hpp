#pragma once
//! \file large_buffer.hpp
//! An uninitialised array for large tables (the 136 MB GloVe matrix) that asks the kernel for
//! transparent huge pages. On virtual machines each 4 KiB page fault is costly: zero-filling a
//! std::vector of that size took longer than reading the file itself.

#include <cstddef>
#include <memory>
#include <span>

namespace hazsim {

template <class T> class LargeBuffer {
public:
  LargeBuffer() = default;
  explicit LargeBuffer(std::size_t count);
  std::size_t size() const { return size_; }
  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  std::span<T> span() { return {data(), size_}; }
  std::span<const T> span() const { return {data(), size_}; }

private:
  struct Free {
    void operator()(T* pointer) const;
  };
  std::unique_ptr<T[], Free> data_;
  std::size_t size_ = 0;
};

extern template class LargeBuffer<float>;
extern template class LargeBuffer<double>;

} // namespace hazsim
