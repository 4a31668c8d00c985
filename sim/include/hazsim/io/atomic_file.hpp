#pragma once
//! \file atomic_file.hpp
//! Output files that appear whole or not at all: written under a temporary name beside their
//! destination, flushed to disk and renamed into place. A reader never sees half a file, and an
//! error part-way leaves the destination as it was.

#include <filesystem>

namespace hazsim {

class AtomicFile {
public:
  //! Prepares a temporary name beside `destination`, creating its directory if needed.
  explicit AtomicFile(std::filesystem::path destination);
  //! Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  //! Where the caller writes (the file may not exist yet).
  const std::filesystem::path& temporary_path() const { return temporary_; }
  const std::filesystem::path& destination() const { return destination_; }

  //! fsyncs the temporary file, renames it onto the destination and fsyncs the directory.
  void commit();

private:
  std::filesystem::path destination_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

} // namespace hazsim
