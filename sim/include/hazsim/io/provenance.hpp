#pragma once
//! \file provenance.hpp
//! What a derived file was made from, recorded as root attributes of every cache and result, so
//! that a stale cache is detected (its inputs key differs) and any result can be traced back.

#include "hazsim/io/h5.hpp"

#include <string>

namespace hazsim {

struct Provenance {
  std::string dataset_sha256;    //!< the dataset pickle's hash (Dataset::source_sha256)
  std::string embeddings_sha256; //!< the word vectors' source hash ("" when not used)
  std::string git_revision;      //!< hazsim's revision that wrote the file
  //! SHA-256 of a canonical text naming every input hash and every parameter that determines the
  //! content. Two files with equal keys hold the same content; a cache is rebuilt when the key of
  //! what would be written differs from the key on disk.
  std::string inputs_key;
};

//! Writes the fields as root attributes `provenance_dataset_sha256`, …, `provenance_inputs_key`.
void write_provenance(const h5::Node& root, const Provenance& provenance);
Provenance read_provenance(const h5::Node& root);

} // namespace hazsim
