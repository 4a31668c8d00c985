#include "hazsim/planners/unknown_images.hpp"

namespace hazsim {

std::uint32_t sample_unknown_image(const ObservationSimulator& simulator, UnknownImages unknown, VertexIndex v,
                                   RandomStream& random) {
  return unknown == UnknownImages::pools ? simulator.sample_image(v, random)
                                         : simulator.sample_image_from_prior(random);
}

} // namespace hazsim
