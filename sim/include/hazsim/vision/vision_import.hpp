#pragma once
//! \file vision_import.hpp
//! Reading a real CNN's outputs for the dataset's images from a CSV file, one image per row:
//!   img_path,c1,c2,c3,c4,c5   confidences for levels 1..5 (non-negative, normalised on read)
//!   img_path,class            the predicted level 1..5 alone (stored with a one-hot confidence)
//! `img_path` is the image's path as in the dataset (e.g. "test/<movie>/<scene>/img3.png"). An
//! optional first line whose first field is `img_path` is a header. Every data row has the column
//! count of the first one. Fields are trimmed of blanks; blank lines and a UTF-8 byte-order mark
//! are ignored; quoting is not supported (no img_path contains a comma). The rows may cover any
//! subset of the images; y_V is the most confident level (ties: the lower level).
//! Every problem is an InputError naming the file and its line: an unknown or duplicate img_path,
//! a wrong column count, a field that is not a number, a non-finite or negative confidence, a row
//! of zero confidences, a class outside 1..5, and a file without rows.

#include "hazsim/core/danger.hpp"
#include "hazsim/data/dataset.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! What the rows of an import hold.
enum class VisionImportFormat { confidences, classes };

//! "confidences" or "classes".
std::string_view vision_import_format_name(VisionImportFormat format);

//! The outputs of one import, laid out per dataset image.
struct ImportedVisionOutputs {
  VisionImportFormat format = VisionImportFormat::confidences;
  std::size_t rows = 0;                //!< prediction rows read
  std::vector<std::int8_t> prediction; //!< per dataset image: y_V, 0 without a row
  std::vector<DangerPmf> confidence;   //!< per dataset image: normalised c, zeros without a row
};

//! Parses the CSV text `text`; `file` names it in messages.
ImportedVisionOutputs parse_vision_outputs(std::string_view text, std::string_view file, const Dataset& dataset);

//! Reads and parses a CSV file.
ImportedVisionOutputs read_vision_outputs(const std::filesystem::path& file, const Dataset& dataset);

} // namespace hazsim
