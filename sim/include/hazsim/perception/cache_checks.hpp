#pragma once
//! \file cache_checks.hpp
//! The checks every reader of a perception cache makes before using it: the file is there (else
//! the message names the command that makes it), and it was made from the dataset in use (its
//! recorded dataset hash), so that no table mixes estimates of two datasets.

#include "hazsim/data/dataset.hpp"
#include "hazsim/io/provenance.hpp"

#include <filesystem>
#include <string_view>

namespace hazsim {

//! UsageError "no WHAT cache at FILE: run `COMMAND` first (or pass its file)" when it is missing.
void require_cache_file(const std::filesystem::path& file, std::string_view what, std::string_view command);

//! InputError naming the file when its provenance records another dataset than `dataset`.
void require_same_dataset(const std::filesystem::path& file, const Provenance& provenance, const Dataset& dataset);

} // namespace hazsim
