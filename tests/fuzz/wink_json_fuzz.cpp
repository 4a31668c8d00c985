// The wink-embeddings JSON reader (SAX), with d = 3.
#include "fuzz_support.hpp"

#include "hazsim/data/embedding_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hazsim::fuzz::expect_clean([&] { hazsim::parse_wink_json(hazsim::fuzz::as_text(data, size), "fuzz.json", 3); });
  return 0;
}
