#include "hazsim/distributed/block_messages.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/planners/planner.hpp"

#include <fmt/format.h>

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
  out.put(message.range.first_run);
  out.put(message.range.runs);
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
  message.range.first_run = in.get<std::uint64_t>();
  message.range.runs = in.get<std::uint64_t>();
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

std::vector<std::byte> encode(const BlockMessage& message) {
  const OwnedRunBlock& block = message.block;
  ByteWriter out;
  out.reserve(64 + 29 * block.records.size() + 4 * block.starts.size() + 8 * block.metrics.size());
  out.put(message.sweep);
  out.put(message.threads);
  out.put(block.first_run);
  out.put(block.runs);
  out.put<std::uint64_t>(block.cells);
  out.put<std::uint64_t>(block.records.size());
  for (const MissionRecord& record : block.records) { // field by field: no padding byte travels
    out.put(static_cast<std::uint8_t>(record.end));
    out.put(record.steps);
    out.put(record.replans);
    out.put(record.time);
    out.put(record.path_length);
    out.put(record.final_vertex);
  }
  out.put_array<VertexIndex>(block.starts);
  out.put_array<double>(block.metrics);
  return out.take();
}

BlockMessage decode_block(std::span<const std::byte> bytes) {
  ByteReader in(bytes, "block");
  BlockMessage message;
  OwnedRunBlock& block = message.block;
  message.sweep = in.get<std::uint64_t>();
  message.threads = in.get<std::uint32_t>();
  block.first_run = in.get<std::uint64_t>();
  block.runs = in.get<std::uint64_t>();
  block.cells = in.get<std::uint64_t>();
  const auto records = in.get<std::uint64_t>();
  constexpr std::size_t kRecordBytes = 1 + 4 + 4 + 8 + 8 + 4;
  if (records != block.runs * block.cells || records > bytes.size() / kRecordBytes) {
    throw std::runtime_error("a damaged block message between MPI ranks (record count)");
  }
  block.records.resize(records);
  for (MissionRecord& record : block.records) {
    const auto end = in.get<std::uint8_t>();
    if (!is_end_code(end)) {
      throw std::runtime_error("a damaged block message between MPI ranks (mission end)");
    }
    record.end = static_cast<MissionEnd>(end);
    record.steps = in.get<std::uint32_t>();
    record.replans = in.get<std::uint32_t>();
    record.time = in.get<double>();
    record.path_length = in.get<double>();
    record.final_vertex = in.get<VertexIndex>();
  }
  block.starts = in.get_array<VertexIndex>();
  block.metrics = in.get_array<double>();
  in.finish();
  if (block.starts.size() != block.runs) {
    throw std::runtime_error("a damaged block message between MPI ranks (starts)");
  }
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
