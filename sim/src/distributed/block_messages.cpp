#include "hazsim/distributed/block_messages.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/planners/planner.hpp"

#include <fmt/format.h>

#include <array>
#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace hazsim {

namespace {

class ByteWriter {
public:
  template <class T> void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* data = reinterpret_cast<const std::byte*>(&value);
    bytes_.insert(bytes_.end(), data, data + sizeof(T));
  }
  template <class T> void put_array(std::span<const T> values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(values.size());
    const auto* data = reinterpret_cast<const std::byte*>(values.data());
    bytes_.insert(bytes_.end(), data, data + values.size_bytes());
  }
  void put_string(const std::string& text) { put_array(std::span<const char>(text.data(), text.size())); }
  void reserve(std::size_t bytes) { bytes_.reserve(bytes); }
  std::vector<std::byte> take() { return std::move(bytes_); }

private:
  std::vector<std::byte> bytes_;
};

class ByteReader {
public:
  ByteReader(std::span<const std::byte> bytes, const char* kind) : bytes_(bytes), kind_(kind) {}
  template <class T> T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    std::memcpy(&value, take(sizeof(T)), sizeof(T));
    return value;
  }
  template <class T> std::vector<T> get_array() {
    const auto count = get<std::uint64_t>();
    if (count > (bytes_.size() - offset_) / sizeof(T)) {
      fail();
    }
    std::vector<T> values(count);
    const std::byte* source = take(count * sizeof(T));
    if (count > 0) { // an empty vector's data() may be null, which memcpy may not be given
      std::memcpy(values.data(), source, count * sizeof(T));
    }
    return values;
  }
  std::string get_string() {
    const std::vector<char> text = get_array<char>();
    return {text.begin(), text.end()};
  }
  void finish() const {
    if (offset_ != bytes_.size()) {
      fail();
    }
  }

private:
  const std::byte* take(std::size_t size) {
    if (size > bytes_.size() - offset_) {
      fail();
    }
    const std::byte* data = bytes_.data() + offset_;
    offset_ += size;
    return data;
  }
  [[noreturn]] void fail() const {
    throw std::runtime_error(fmt::format("a damaged {} message between MPI ranks ({} bytes)", kind_, bytes_.size()));
  }

  std::span<const std::byte> bytes_;
  const char* kind_;
  std::size_t offset_ = 0;
};

} // namespace

std::vector<std::byte> encode(const TaskMessage& message) {
  ByteWriter out;
  out.put(message.sweep);
  out.put_string(message.scenario_file);
  out.put_string(message.inputs_key);
  out.put_string(message.shard_directory.string());
  out.put(message.range.first_run);
  out.put(message.range.runs);
  out.put(message.range.index);
  out.put(static_cast<std::uint64_t>(message.range.running.size()));
  for (const std::uint8_t running : message.range.running) {
    out.put(running);
  }
  return out.take();
}

TaskMessage decode_task(std::span<const std::byte> bytes) {
  ByteReader in(bytes, "task");
  TaskMessage message;
  message.sweep = in.get<std::uint64_t>();
  message.scenario_file = in.get_string();
  message.inputs_key = in.get_string();
  message.shard_directory = in.get_string();
  message.range.first_run = in.get<std::uint64_t>();
  message.range.runs = in.get<std::uint64_t>();
  message.range.index = in.get<std::uint64_t>();
  const auto cells = in.get<std::uint64_t>();
  if (cells > bytes.size()) {
    throw std::runtime_error("a damaged task message between MPI ranks (cell count)");
  }
  message.range.running.resize(cells);
  for (std::uint8_t& running : message.range.running) {
    running = in.get<std::uint8_t>();
  }
  in.finish();
  return message;
}

namespace {

// The counts of one cell's totals, in one order for both directions.
template <class Totals, class Visit> void each_count(Totals& total, Visit visit) {
  for (auto* count : {&total.runs, &total.successes, &total.hazard, &total.step_cap, &total.stranded, &total.steps,
                      &total.replans, &total.trapped}) {
    visit(*count);
  }
  for (auto* pair : {&total.versus_baseline, &total.versus_compared}) {
    for (auto* count : {&pair->both, &pair->only_cell, &pair->only_baseline, &pair->neither}) {
      visit(*count);
    }
  }
}

constexpr std::size_t kCellTotalsBytes = 16 * sizeof(std::uint64_t) + 2 * ExactSum::kDigits * sizeof(std::uint32_t);

} // namespace

std::vector<std::byte> encode(const BlockMessage& message) {
  const FinishedBlock& block = message.block;
  ByteWriter out;
  out.reserve(64 + kCellTotalsBytes * block.totals.size());
  out.put(message.sweep);
  out.put(message.threads);
  out.put(block.first_run);
  out.put(block.runs);
  out.put<std::uint64_t>(block.totals.size());
  for (const CellTotals& total : block.totals) {
    each_count(total, [&out](std::uint64_t count) { out.put(count); });
    for (const ExactSum* sum : {&total.time, &total.path_length}) {
      for (const std::uint32_t digit : sum->digits()) {
        out.put(digit);
      }
    }
  }
  return out.take();
}

BlockMessage decode_block(std::span<const std::byte> bytes) {
  ByteReader in(bytes, "block");
  BlockMessage message;
  FinishedBlock& block = message.block;
  message.sweep = in.get<std::uint64_t>();
  message.threads = in.get<std::uint32_t>();
  block.first_run = in.get<std::uint64_t>();
  block.runs = in.get<std::uint64_t>();
  const auto cells = in.get<std::uint64_t>();
  if (cells > bytes.size() / kCellTotalsBytes) {
    throw std::runtime_error("a damaged block message between MPI ranks (cell count)");
  }
  block.totals.resize(cells);
  std::array<std::uint32_t, ExactSum::kDigits> digits{};
  for (CellTotals& total : block.totals) {
    each_count(total, [&in](std::uint64_t& count) { count = in.get<std::uint64_t>(); });
    for (ExactSum* sum : {&total.time, &total.path_length}) {
      for (std::uint32_t& digit : digits) {
        digit = in.get<std::uint32_t>();
      }
      *sum = ExactSum::from_digits(digits);
    }
  }
  in.finish();
  return message;
}

std::vector<std::byte> encode(const DroppedMessage& message) {
  ByteWriter out;
  out.put(message.sweep);
  out.put(message.first_run);
  return out.take();
}

DroppedMessage decode_dropped(std::span<const std::byte> bytes) {
  ByteReader in(bytes, "dropped");
  DroppedMessage message;
  message.sweep = in.get<std::uint64_t>();
  message.first_run = in.get<std::uint64_t>();
  in.finish();
  return message;
}

std::vector<std::byte> encode(const FailureMessage& message) {
  ByteWriter out;
  out.put(message.sweep);
  out.put(message.first_run);
  out.put(static_cast<std::uint8_t>(message.kind));
  out.put_string(message.message);
  return out.take();
}

FailureMessage decode_failure(std::span<const std::byte> bytes) {
  ByteReader in(bytes, "failure");
  FailureMessage message;
  message.sweep = in.get<std::uint64_t>();
  message.first_run = in.get<std::uint64_t>();
  const auto kind = in.get<std::uint8_t>();
  if (kind > static_cast<std::uint8_t>(FailureKind::internal)) {
    throw std::runtime_error("a damaged failure message between MPI ranks (kind)");
  }
  message.kind = static_cast<FailureKind>(kind);
  message.message = in.get_string();
  in.finish();
  return message;
}

FailureMessage describe_failure(std::uint64_t sweep, std::uint64_t first_run, std::exception_ptr failure) {
  FailureMessage message{sweep, first_run, FailureKind::internal, {}};
  try {
    std::rethrow_exception(failure);
  } catch (const InputError& error) {
    message.kind = FailureKind::input;
    message.message = error.what();
  } catch (const PlannerError& error) { // before UsageError, which it is
    message.kind = FailureKind::planner;
    message.message = error.what();
  } catch (const UsageError& error) {
    message.kind = FailureKind::usage;
    message.message = error.what();
  } catch (const std::exception& error) {
    message.message = error.what();
  } catch (...) {
    message.message = "an exception that is not a std::exception";
  }
  return message;
}

std::exception_ptr failure_from_rank(const FailureMessage& message, int rank) {
  const std::string text = fmt::format("rank {}: {}", rank, message.message);
  switch (message.kind) {
  case FailureKind::input:
    return std::make_exception_ptr(InputError(text));
  case FailureKind::usage:
    return std::make_exception_ptr(UsageError(text));
  case FailureKind::planner:
    return std::make_exception_ptr(PlannerError(text));
  case FailureKind::internal:
    break;
  }
  return std::make_exception_ptr(std::runtime_error(text));
}

} // namespace hazsim
