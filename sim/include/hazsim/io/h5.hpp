#pragma once
//! \file h5.hpp
//! A thin RAII layer over the HDF5 C library for hazsim's documented file layouts. Every failure
//! becomes an InputError naming the file and the object, never HDF5's own error stack on stderr.
//! HDF5 is built without thread safety on Debian: use it from one thread at a time.

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim::h5 {

//! Owns one HDF5 identifier and closes it with the matching H5*close call.
class Id {
public:
  Id() = default;
  explicit Id(hid_t id) : id_(id) {}
  ~Id();
  Id(Id&& other) noexcept : id_(other.release()) {}
  Id& operator=(Id&& other) noexcept;
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  hid_t get() const { return id_; }
  hid_t release();

private:
  hid_t id_ = H5I_INVALID_HID;
};

//! The native HDF5 type of each element type hazsim stores.
template <class T> hid_t native_type();

//! A file or a group inside one, with the names needed for error messages.
class Node {
public:
  //! Creates (truncates) a file for writing. Object modification times are not recorded, so the
  //! same content gives the same bytes.
  static Node create_file(const std::filesystem::path& path);
  //! Opens an existing file read-only; a missing, truncated or foreign file is an InputError.
  static Node open_file(const std::filesystem::path& path);
  //! Opens an existing file for reading and writing.
  static Node open_file_rw(const std::filesystem::path& path);

  const std::string& file_name() const { return file_; }
  const std::string& path() const { return path_; }
  hid_t id() const { return id_.get(); }

  bool has(std::string_view name) const;
  Node group(std::string_view name) const;
  Node create_group(std::string_view name) const;

  bool has_attribute(std::string_view name) const;
  void set_attribute(std::string_view name, std::string_view value) const;
  void set_attribute(std::string_view name, std::int64_t value) const;
  void set_attribute(std::string_view name, double value) const;
  std::string string_attribute(std::string_view name) const;
  std::int64_t int_attribute(std::string_view name) const;
  double double_attribute(std::string_view name) const;

  //! Writes a numeric dataset of the given shape (empty shape = one dimension of data.size()).
  template <class T>
  void write(std::string_view name, std::span<const T> data, std::vector<hsize_t> shape = {}) const;
  template <class T>
  void write(std::string_view name, const std::vector<T>& data, std::vector<hsize_t> shape = {}) const {
    write<T>(name, std::span<const T>(data), std::move(shape));
  }
  //! Reads a whole numeric dataset, converting to T; the shape is returned through `shape`.
  template <class T>
  std::vector<T> read(std::string_view name, std::vector<hsize_t>* shape = nullptr) const;
  //! Reads a numeric dataset and checks that it has exactly the expected shape.
  template <class T>
  std::vector<T> read_shaped(std::string_view name, const std::vector<hsize_t>& expected) const;

  //! Reads a numeric dataset of exactly the expected shape into caller-owned memory.
  template <class T>
  void read_into(std::string_view name, std::span<T> destination, const std::vector<hsize_t>& expected) const;

  //! Creates an empty dataset of shape [0, row_shape…] that grows along its first axis, stored in
  //! chunks of `chunk_rows` rows: results written block by block, never held whole in memory.
  template <class T>
  void create_growable(std::string_view name, const std::vector<hsize_t>& row_shape, hsize_t chunk_rows) const;
  //! Appends whole rows to a growable dataset (data.size() a multiple of the row size).
  template <class T>
  void append_rows(std::string_view name, std::span<const T> data) const;

  //! Variable-length UTF-8 string datasets (h5py: `ds.asstr()[...]`).
  void write_strings(std::string_view name, const std::vector<std::string>& values) const;
  std::vector<std::string> read_strings(std::string_view name) const;

  std::vector<hsize_t> shape(std::string_view name) const;

  //! "file: /group/name" for messages about one object.
  std::string where(std::string_view name) const;
  //! Throws InputError(file, where(name), problem).
  [[noreturn]] void fail(std::string_view name, std::string_view problem) const;

private:
  Node(Id id, std::string file, std::string path);
  static Node open_existing(const std::filesystem::path& path, unsigned flags);
  std::string child_path(std::string_view name) const;
  Id open_dataset(std::string_view name) const;
  Id open_numeric_dataset(std::string_view name) const; //!< integers or reals: what read() converts

  Id id_;
  std::string file_;
  std::string path_;
};

//! Marks a file as hazsim's `filetype` at layout `version` (the attributes OpenMC also uses).
void stamp_layout(const Node& root, std::string_view filetype, std::int64_t version);
//! Refuses a file that is not `filetype` at exactly `version`, with one clear message.
void require_layout(const Node& root, std::string_view filetype, std::int64_t version);
//! Opens the file at `path` for reading and refuses it unless it is `filetype` at `version`.
Node open_layout(const std::filesystem::path& path, std::string_view filetype, std::int64_t version);

} // namespace hazsim::h5
