#include "hazsim/vision/vision_import.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <optional>
#include <unordered_map>

namespace hazsim {
namespace {

constexpr std::size_t kClassColumns = 2;
constexpr std::size_t kConfidenceColumns = 1 + kDangerLevels;

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) {
      return fields;
    }
    start = comma + 1;
  }
}

// Reads the rows of one file into per-image outputs, remembering where each image was seen.
class RowReader {
public:
  RowReader(std::string_view file, const Dataset& dataset) : file_(file), dataset_(dataset) {
    result_.prediction.assign(dataset.images().size(), 0);
    result_.confidence.assign(dataset.images().size(), DangerPmf{});
  }

  void read_line(std::string_view line, std::size_t number) {
    line_ = number;
    const std::vector<std::string_view> fields = split_fields(line);
    if (!columns_) {
      start(fields);
      if (fields[0] == "img_path") {
        return; // the header
      }
    }
    if (fields.size() != *columns_) {
      fail(fmt::format("{} columns, expected {} as on line {} ({})", fields.size(), *columns_, first_line_,
                       layout_text()));
    }
    const std::size_t image = find_image(fields[0]);
    if (*columns_ == kClassColumns) {
      store(image, one_hot(parse_class(fields[1])));
    } else {
      store(image, parse_confidences(fields));
    }
  }

  ImportedVisionOutputs finish() {
    if (result_.rows == 0) {
      throw InputError(file_, "", "no prediction rows (expected img_path,c1,c2,c3,c4,c5 or img_path,class)");
    }
    return std::move(result_);
  }

private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(file_, fmt::format("line {}", line_), problem);
  }

  void start(const std::vector<std::string_view>& fields) {
    if (fields.size() != kClassColumns && fields.size() != kConfidenceColumns) {
      fail(fmt::format("{} columns, expected 6 (img_path,c1,c2,c3,c4,c5) or 2 (img_path,class)", fields.size()));
    }
    columns_ = fields.size();
    first_line_ = line_;
    result_.format = *columns_ == kClassColumns ? VisionImportFormat::classes : VisionImportFormat::confidences;
  }

  std::string layout_text() const {
    return *columns_ == kClassColumns ? "img_path,class" : "img_path,c1,c2,c3,c4,c5";
  }

  std::size_t find_image(std::string_view img_path) {
    if (img_path.empty()) {
      fail("empty img_path");
    }
    const auto image = dataset_.find_image(img_path);
    if (!image) {
      fail(fmt::format("unknown img_path '{}' (not an image of the dataset)", img_path));
    }
    const auto [seen, inserted] = line_of_image_.emplace(*image, line_);
    if (!inserted) {
      fail(fmt::format("duplicate img_path '{}' (first on line {})", img_path, seen->second));
    }
    return *image;
  }

  int parse_class(std::string_view field) const {
    int level = 0;
    const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), level);
    if (error != std::errc{} || end != field.data() + field.size() || !is_danger_level(level)) {
      fail(fmt::format("class '{}' is not a danger level 1..5", field));
    }
    return level;
  }

  DangerPmf parse_confidences(const std::vector<std::string_view>& fields) const {
    DangerPmf confidence{};
    double total = 0;
    for (std::size_t d = 0; d < confidence.size(); ++d) {
      const std::string_view field = fields[d + 1];
      double value = 0;
      const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
      if (error != std::errc{} || end != field.data() + field.size()) {
        fail(fmt::format("c{} = '{}' is not a number", d + 1, field));
      }
      if (!std::isfinite(value)) {
        fail(fmt::format("c{} = '{}' is not finite", d + 1, field));
      }
      if (value < 0) {
        fail(fmt::format("c{} = {} is negative", d + 1, field));
      }
      confidence[d] = value;
      total += value;
    }
    if (!(total > 0) || !std::isfinite(total)) {
      fail("the confidences sum to 0 (or overflow): they cannot be normalised");
    }
    for (double& c : confidence) {
      c /= total;
    }
    return confidence;
  }

  static DangerPmf one_hot(int level) {
    DangerPmf confidence{};
    confidence[static_cast<std::size_t>(level - 1)] = 1;
    return confidence;
  }

  void store(std::size_t image, const DangerPmf& confidence) {
    result_.confidence[image] = confidence;
    result_.prediction[image] = static_cast<std::int8_t>(most_confident_level(confidence));
    ++result_.rows;
  }

  static int most_confident_level(const DangerPmf& confidence) {
    int best = 1;
    for (int level = 2; level <= kDangerLevels; ++level) {
      if (confidence[static_cast<std::size_t>(level - 1)] > confidence[static_cast<std::size_t>(best - 1)]) {
        best = level;
      }
    }
    return best;
  }

  std::string_view file_;
  const Dataset& dataset_;
  ImportedVisionOutputs result_;
  std::optional<std::size_t> columns_;
  std::size_t first_line_ = 0;
  std::size_t line_ = 0;
  std::unordered_map<std::size_t, std::size_t> line_of_image_;
};

} // namespace

std::string_view vision_import_format_name(VisionImportFormat format) {
  return format == VisionImportFormat::classes ? "classes" : "confidences";
}

ImportedVisionOutputs parse_vision_outputs(std::string_view text, std::string_view file, const Dataset& dataset) {
  if (text.starts_with("\xEF\xBB\xBF")) {
    text.remove_prefix(3);
  }
  RowReader reader(file, dataset);
  std::size_t number = 0;
  while (!text.empty()) {
    ++number;
    const auto newline = text.find('\n');
    std::string_view line = text.substr(0, newline);
    text.remove_prefix(newline == std::string_view::npos ? text.size() : newline + 1);
    if (line.ends_with('\r')) {
      line.remove_suffix(1);
    }
    if (!trim(line).empty()) {
      reader.read_line(line, number);
    }
  }
  return reader.finish();
}

ImportedVisionOutputs read_vision_outputs(const std::filesystem::path& file, const Dataset& dataset) {
  return parse_vision_outputs(read_file(file), file.string(), dataset);
}

} // namespace hazsim
