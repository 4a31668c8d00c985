// The importer JSON reader (what tools/import_dataset.py hands to `hazsim data import`).
#include "fuzz_support.hpp"

#include "hazsim/data/dataset_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hazsim::fuzz::expect_clean([&] { hazsim::dataset_from_import_json(hazsim::fuzz::as_text(data, size), "fuzz.json"); });
  return 0;
}
