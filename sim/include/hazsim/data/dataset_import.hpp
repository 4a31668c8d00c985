#pragma once
//! \file dataset_import.hpp
//! Importing the authors' pickle: tools/import_dataset.py (Python stdlib, restricted unpickler)
//! turns it into JSON, and this module validates that JSON and writes the `hazsim-dataset` file.

#include "hazsim/data/dataset.hpp"

#include <filesystem>
#include <string_view>

namespace hazsim {

//! Builds a dataset from the importer's JSON (format "hazsim-dataset-json", version 1).
Dataset dataset_from_import_json(std::string_view json_text, std::string_view origin);

enum class ImportOutcome { imported, up_to_date };

//! Imports `pickle` into `output` unless `output` already holds a valid import of the same bytes
//! (same SHA-256) and `force` is false. Runs the importer with core/python_tool.hpp ($HAZSIM_PYTHON, else /usr/bin/python3).
ImportOutcome import_dataset(const std::filesystem::path& pickle, const std::filesystem::path& output,
                             bool force);

} // namespace hazsim
