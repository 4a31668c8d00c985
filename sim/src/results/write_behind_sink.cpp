#include "hazsim/results/write_behind_sink.hpp"

namespace hazsim {

WriteBehindSink::WriteBehindSink(SweepSink& inner) : inner_(inner), writer_([this] { write_loop(); }) {}

WriteBehindSink::~WriteBehindSink() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  writer_.join();
}

void WriteBehindSink::wait_until_idle(std::unique_lock<std::mutex>& lock) {
  changed_.wait(lock, [this] { return (!pending_ && !busy_) || failure_; });
}

void WriteBehindSink::write_block(const RunBlock& block) {
  OwnedRunBlock copy = OwnedRunBlock::copy_of(block);
  std::unique_lock<std::mutex> lock(mutex_);
  wait_until_idle(lock); // one block at a time: bounded memory, and blocks stay in order
  if (failure_) {
    std::rethrow_exception(failure_);
  }
  pending_ = std::move(copy);
  lock.unlock();
  changed_.notify_all();
}

void WriteBehindSink::finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  wait_until_idle(lock);
  if (failure_) {
    std::rethrow_exception(failure_);
  }
}

void WriteBehindSink::write_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return pending_.has_value() || closing_; });
    if (!pending_) {
      return; // closing, nothing left
    }
    const OwnedRunBlock block = std::move(*pending_);
    pending_.reset();
    busy_ = true;
    lock.unlock();
    std::exception_ptr failure;
    try {
      inner_.write_block(block.view());
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    busy_ = false;
    if (failure && !failure_) {
      failure_ = failure;
    }
    changed_.notify_all();
  }
}

} // namespace hazsim
