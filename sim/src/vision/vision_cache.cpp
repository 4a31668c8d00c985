#include "hazsim/vision/vision_cache.hpp"

#include "hazsim/io/atomic_file.hpp"
#include "hazsim/perception/pmf_table_io.hpp"

namespace hazsim {
namespace fs = std::filesystem;

void VisionCache::save(const fs::path& path) const {
  AtomicFile output(path);
  {
    const h5::Node file = h5::Node::create_file(output.temporary_path());
    h5::stamp_layout(file, kFiletype, kVersion);
    write_provenance(file, provenance);
    file.set_attribute("source", source);
    file.set_attribute("source_detail", source_detail);
    file.set_attribute("source_parameters", source_parameters);
    write_estimates(file.create_group("images"), "confidence", prediction, confidence);
    write_likelihood(file.create_group("likelihood"), likelihood);
  }
  output.commit();
}

VisionCache VisionCache::load(const fs::path& path, std::size_t image_count) {
  const h5::Node file = h5::open_layout(path, kFiletype, kVersion);
  VisionCache cache;
  cache.provenance = read_provenance(file);
  cache.source = file.string_attribute("source");
  if (cache.source != "import" && cache.source != "surrogate") {
    file.fail("", "attribute 'source' is '" + cache.source + "', expected 'import' or 'surrogate'");
  }
  cache.source_detail = file.string_attribute("source_detail");
  if (file.has_attribute("source_parameters")) {
    cache.source_parameters = file.string_attribute("source_parameters");
  }
  read_estimates(file.group("images"), "confidence", image_count, cache.prediction, cache.confidence);
  cache.likelihood = read_likelihood(file.group("likelihood"));
  return cache;
}

} // namespace hazsim
