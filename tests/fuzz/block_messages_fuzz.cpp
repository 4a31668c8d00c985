// The messages between MPI ranks (distributed/block_messages.hpp): the first byte picks the
// decoder, the rest is the message. A damaged message is refused with std::runtime_error (rank 0
// reports it as an internal error); anything else escaping, a crash or a sanitizer report is a
// finding. A message that decodes is encoded again and must give the same bytes.
#include "fuzz_support.hpp"

#include "hazsim/distributed/block_messages.hpp"

#include <cstdlib>
#include <stdexcept>

namespace {

template <class Decoded> void round_trip(std::span<const std::byte> bytes, Decoded (*decode)(std::span<const std::byte>)) {
  const std::vector<std::byte> again = hazsim::encode(decode(bytes));
  if (!std::equal(again.begin(), again.end(), bytes.begin(), bytes.end())) {
    std::abort(); // a message that decodes is the one its encoding gives
  }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data) + 1, size - 1);
  try {
    switch (data[0] % 4) {
    case 0:
      round_trip(bytes, hazsim::decode_task);
      break;
    case 1:
      round_trip(bytes, hazsim::decode_block);
      break;
    case 2:
      round_trip(bytes, hazsim::decode_failure);
      break;
    default:
      round_trip(bytes, hazsim::decode_dropped);
      break;
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
