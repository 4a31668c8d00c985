#include "liblinear_input.hpp"

#include <mutex>

namespace hazsim {
namespace {
void print_nothing(const char*) {}
} // namespace

void silence_liblinear() {
  static std::once_flag once; // liblinear's print hook is process-wide; set it once
  std::call_once(once, [] { set_print_string_function(&print_nothing); });
}

void append_liblinear_nodes(std::vector<feature_node>& nodes, const double* row, Eigen::Index dimensions, double bias) {
  for (Eigen::Index j = 0; j < dimensions; ++j) {
    if (row[j] != 0.0) {
      nodes.push_back(feature_node{static_cast<int>(j + 1), row[j]});
    }
  }
  nodes.push_back(feature_node{static_cast<int>(dimensions + 1), bias});
  nodes.push_back(feature_node{-1, 0.0});
}

} // namespace hazsim
