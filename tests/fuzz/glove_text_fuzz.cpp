// GloVe text files (`word v1 … vd` per line), read with d = 3.
#include "fuzz_support.hpp"

#include "hazsim/data/embedding_import.hpp"

#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in{std::string(hazsim::fuzz::as_text(data, size))};
  hazsim::fuzz::expect_clean([&] { hazsim::read_glove_text(in, "fuzz.txt", 3); });
  return 0;
}
