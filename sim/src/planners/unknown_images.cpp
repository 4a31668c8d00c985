#include "hazsim/planners/unknown_images.hpp"

namespace hazsim {

ParameterSpec unknown_images_parameter() {
  return ParameterSpec::text("unknown", "prior", {"prior", "pools"},
                             "an unobserved vertex's image: a level from the prior and an image of that level, "
                             "or from its segment's pool (knowledge the risk-aware planner does not use)");
}

UnknownImages unknown_images(const PlannerParameters& parameters) {
  return parameters.text("unknown") == "prior" ? UnknownImages::prior : UnknownImages::pools;
}

std::uint32_t sample_unknown_image(const ObservationSimulator& simulator, UnknownImages unknown, VertexIndex v,
                                   RandomStream& random) {
  return unknown == UnknownImages::pools ? simulator.sample_image(v, random)
                                         : simulator.sample_image_from_prior(random);
}

} // namespace hazsim
