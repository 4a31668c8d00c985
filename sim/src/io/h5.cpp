#include "hazsim/io/h5.hpp"

#include "hazsim/core/error.hpp"

#include <algorithm>
#include <functional>
#include <mutex>
#include <numeric>

namespace hazsim::h5 {
namespace fs = std::filesystem;

namespace {

// HDF5 prints its error stack to stderr by default; hazsim reports one line of its own instead.
void silence_hdf5_errors() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

std::string cstr(std::string_view view) { return std::string(view); }

Id variable_string_type() {
  Id type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

// Dataset creation properties: no timestamps, so identical content gives identical files.
Id dataset_properties() {
  Id properties(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(properties.get(), false);
  return properties;
}

Id group_properties() {
  Id properties(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(properties.get(), false);
  return properties;
}

hsize_t element_count(const std::vector<hsize_t>& shape) {
  return std::accumulate(shape.begin(), shape.end(), hsize_t{1}, std::multiplies<>());
}

std::string shape_text(const std::vector<hsize_t>& shape) {
  std::string text = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    text += (i ? ", " : "") + std::to_string(shape[i]);
  }
  return text + "]";
}

// Reads strings of either variable or fixed length from an attribute or a dataset.
template <class ReadFn>
std::vector<std::string> read_string_values(hid_t stored_type, hsize_t count, ReadFn&& read_into) {
  std::vector<std::string> values;
  values.reserve(count);
  if (H5Tis_variable_str(stored_type) > 0) {
    Id memory_type = variable_string_type();
    std::vector<char*> raw(count, nullptr);
    if (read_into(memory_type.get(), raw.data()) < 0) {
      return {};
    }
    for (char* value : raw) {
      values.emplace_back(value ? value : "");
      H5free_memory(value); // each variable-length string was allocated by HDF5
    }
    return values;
  }
  const std::size_t width = H5Tget_size(stored_type);
  Id memory_type(H5Tcopy(H5T_C_S1));
  H5Tset_size(memory_type.get(), width);
  std::vector<char> buffer(width * count);
  if (read_into(memory_type.get(), buffer.data()) < 0) {
    return {};
  }
  for (hsize_t i = 0; i < count; ++i) {
    std::string value(buffer.data() + i * width, width);
    value.erase(value.find_last_not_of('\0') + 1);
    values.push_back(std::move(value));
  }
  return values;
}

} // namespace

Id::~Id() {
  if (id_ >= 0) {
    H5Idec_ref(id_);
  }
}

Id& Id::operator=(Id&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) {
      H5Idec_ref(id_);
    }
    id_ = other.release();
  }
  return *this;
}

hid_t Id::release() {
  const hid_t id = id_;
  id_ = H5I_INVALID_HID;
  return id;
}

template <> hid_t native_type<std::int8_t>() { return H5T_NATIVE_INT8; }
template <> hid_t native_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <> hid_t native_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t native_type<std::uint32_t>() { return H5T_NATIVE_UINT32; }
template <> hid_t native_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t native_type<std::uint64_t>() { return H5T_NATIVE_UINT64; }
template <> hid_t native_type<float>() { return H5T_NATIVE_FLOAT; }
template <> hid_t native_type<double>() { return H5T_NATIVE_DOUBLE; }

Node::Node(Id id, std::string file, std::string path)
    : id_(std::move(id)), file_(std::move(file)), path_(std::move(path)) {}

Node Node::create_file(const fs::path& path) {
  silence_hdf5_errors();
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) {
    throw InputError(path.string(), "", "cannot create HDF5 file");
  }
  return Node(Id(id), path.string(), "/");
}

Node Node::open_file(const fs::path& path) { return open_existing(path, H5F_ACC_RDONLY); }
Node Node::open_file_rw(const fs::path& path) { return open_existing(path, H5F_ACC_RDWR); }

Node Node::open_existing(const fs::path& path, unsigned flags) {
  silence_hdf5_errors();
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw InputError(path.string(), "", fs::exists(path, error) ? "not a regular file" : "no such file");
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    throw InputError(path.string(), "", "not an HDF5 file (empty, truncated or another format)");
  }
  const hid_t id = H5Fopen(path.c_str(), flags, H5P_DEFAULT);
  if (id < 0) {
    throw InputError(path.string(), "", "cannot open as HDF5 (truncated or corrupt)");
  }
  return Node(Id(id), path.string(), "/");
}

std::string Node::child_path(std::string_view name) const {
  std::string child = path_;
  if (child.back() != '/') {
    child.push_back('/');
  }
  child.append(name);
  return child;
}

std::string Node::where(std::string_view name) const { return child_path(name); }

void Node::fail(std::string_view name, std::string_view problem) const {
  throw InputError(file_, name.empty() ? path_ : child_path(name), problem);
}

bool Node::has(std::string_view name) const {
  // H5Lexists only looks one level down, which is all hazsim's layouts need.
  return H5Lexists(id(), cstr(name).c_str(), H5P_DEFAULT) > 0;
}

Node Node::group(std::string_view name) const {
  if (!has(name)) {
    fail(name, "missing group");
  }
  const hid_t group_id = H5Gopen2(id(), cstr(name).c_str(), H5P_DEFAULT);
  if (group_id < 0) {
    fail(name, "not a group");
  }
  return Node(Id(group_id), file_, child_path(name));
}

Node Node::create_group(std::string_view name) const {
  Id properties = group_properties();
  const hid_t group_id =
      H5Gcreate2(id(), cstr(name).c_str(), H5P_DEFAULT, properties.get(), H5P_DEFAULT);
  if (group_id < 0) {
    fail(name, "cannot create group");
  }
  return Node(Id(group_id), file_, child_path(name));
}

bool Node::has_attribute(std::string_view name) const {
  return H5Aexists(id(), cstr(name).c_str()) > 0;
}

namespace {
void write_scalar_attribute(const Node& node, std::string_view name, hid_t type, const void* value) {
  if (node.has_attribute(name)) {
    H5Adelete(node.id(), cstr(name).c_str());
  }
  Id space(H5Screate(H5S_SCALAR));
  Id attribute(H5Acreate2(node.id(), cstr(name).c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (attribute.get() < 0 || H5Awrite(attribute.get(), type, value) < 0) {
    node.fail("@" + cstr(name), "cannot write attribute");
  }
}

Id open_attribute(const Node& node, std::string_view name) {
  if (!node.has_attribute(name)) {
    node.fail("", "missing attribute '" + cstr(name) + "'");
  }
  return Id(H5Aopen(node.id(), cstr(name).c_str(), H5P_DEFAULT));
}
} // namespace

void Node::set_attribute(std::string_view name, std::string_view value) const {
  Id type = variable_string_type();
  const std::string copy(value);
  const char* pointer = copy.c_str();
  write_scalar_attribute(*this, name, type.get(), &pointer);
}

void Node::set_attribute(std::string_view name, std::int64_t value) const {
  write_scalar_attribute(*this, name, H5T_NATIVE_INT64, &value);
}

void Node::set_attribute(std::string_view name, double value) const {
  write_scalar_attribute(*this, name, H5T_NATIVE_DOUBLE, &value);
}

std::string Node::string_attribute(std::string_view name) const {
  Id attribute = open_attribute(*this, name);
  Id type(H5Aget_type(attribute.get()));
  if (H5Tget_class(type.get()) != H5T_STRING) {
    fail("", "attribute '" + cstr(name) + "' is not a string");
  }
  // One string is read: an attribute holding several would be written past the buffer (a fuzz
  // finding: a damaged file's array of strings overflowed the heap).
  Id space(H5Aget_space(attribute.get()));
  if (H5Sget_simple_extent_npoints(space.get()) != 1) {
    fail("", "attribute '" + cstr(name) + "' is not one string");
  }
  auto values = read_string_values(type.get(), 1, [&](hid_t memory_type, void* buffer) {
    return H5Aread(attribute.get(), memory_type, buffer);
  });
  if (values.size() != 1) {
    fail("", "cannot read attribute '" + cstr(name) + "'");
  }
  return values.front();
}

namespace {
template <class T> T numeric_attribute(const Node& node, std::string_view name) {
  Id attribute = open_attribute(node, name);
  Id type(H5Aget_type(attribute.get()));
  const H5T_class_t type_class = H5Tget_class(type.get());
  Id space(H5Aget_space(attribute.get()));
  if ((type_class != H5T_INTEGER && type_class != H5T_FLOAT) ||
      H5Sget_simple_extent_npoints(space.get()) != 1) {
    node.fail("", "attribute '" + cstr(name) + "' is not a number");
  }
  T value{};
  if (H5Aread(attribute.get(), native_type<T>(), &value) < 0) {
    node.fail("", "cannot read attribute '" + cstr(name) + "'");
  }
  return value;
}
} // namespace

std::int64_t Node::int_attribute(std::string_view name) const {
  return numeric_attribute<std::int64_t>(*this, name);
}

double Node::double_attribute(std::string_view name) const {
  return numeric_attribute<double>(*this, name);
}

template <class T>
void Node::write(std::string_view name, std::span<const T> data, std::vector<hsize_t> shape) const {
  if (shape.empty()) {
    shape.push_back(data.size());
  }
  if (element_count(shape) != data.size()) {
    fail(name, "internal error: shape " + shape_text(shape) + " does not match " +
                   std::to_string(data.size()) + " values");
  }
  Id space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
  Id properties = dataset_properties();
  Id dataset(H5Dcreate2(id(), cstr(name).c_str(), native_type<T>(), space.get(), H5P_DEFAULT,
                        properties.get(), H5P_DEFAULT));
  if (dataset.get() < 0 ||
      H5Dwrite(dataset.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0) {
    fail(name, "cannot write dataset");
  }
}

template <class T>
void Node::create_growable(std::string_view name, const std::vector<hsize_t>& row_shape, hsize_t chunk_rows) const {
  std::vector<hsize_t> dims{0};
  dims.insert(dims.end(), row_shape.begin(), row_shape.end());
  std::vector<hsize_t> max_dims = dims;
  max_dims[0] = H5S_UNLIMITED;
  std::vector<hsize_t> chunk = dims;
  chunk[0] = std::max<hsize_t>(chunk_rows, 1);
  Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()));
  Id properties = dataset_properties();
  if (H5Pset_chunk(properties.get(), static_cast<int>(chunk.size()), chunk.data()) < 0) {
    fail(name, "cannot set the chunk shape " + shape_text(chunk));
  }
  Id dataset(H5Dcreate2(id(), cstr(name).c_str(), native_type<T>(), space.get(), H5P_DEFAULT, properties.get(),
                        H5P_DEFAULT));
  if (dataset.get() < 0) {
    fail(name, "cannot create dataset");
  }
}

template <class T>
void Node::append_rows(std::string_view name, std::span<const T> data) const {
  Id dataset = open_dataset(name);
  std::vector<hsize_t> dims = shape(name);
  if (dims.empty()) {
    fail(name, "internal error: not a growable dataset");
  }
  const hsize_t row_size = element_count(std::vector<hsize_t>(dims.begin() + 1, dims.end()));
  if (row_size == 0 || data.size() % row_size != 0) {
    fail(name, "internal error: " + std::to_string(data.size()) + " values are not whole rows");
  }
  const hsize_t rows = data.size() / row_size;
  if (rows == 0) {
    return;
  }
  std::vector<hsize_t> start(dims.size(), 0);
  start[0] = dims[0];
  std::vector<hsize_t> count = dims;
  count[0] = rows;
  dims[0] += rows;
  if (H5Dset_extent(dataset.get(), dims.data()) < 0) {
    fail(name, "cannot extend dataset");
  }
  Id file_space(H5Dget_space(dataset.get()));
  Id memory_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
  if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0 ||
      H5Dwrite(dataset.get(), native_type<T>(), memory_space.get(), file_space.get(), H5P_DEFAULT, data.data()) < 0) {
    fail(name, "cannot append to dataset");
  }
}

Id Node::open_dataset(std::string_view name) const {
  if (!has(name)) {
    fail(name, "missing dataset");
  }
  Id dataset(H5Dopen2(id(), cstr(name).c_str(), H5P_DEFAULT));
  if (dataset.get() < 0) {
    fail(name, "not a dataset");
  }
  return dataset;
}

std::vector<hsize_t> Node::shape(std::string_view name) const {
  Id dataset = open_dataset(name);
  Id space(H5Dget_space(dataset.get()));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) {
    fail(name, "unreadable dataspace");
  }
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

Id Node::open_numeric_dataset(std::string_view name) const {
  Id dataset = open_dataset(name);
  Id type(H5Dget_type(dataset.get()));
  const H5T_class_t type_class = H5Tget_class(type.get());
  if (type_class != H5T_INTEGER && type_class != H5T_FLOAT) {
    fail(name, "expected a numeric dataset");
  }
  return dataset;
}

template <class T>
std::vector<T> Node::read(std::string_view name, std::vector<hsize_t>* shape_out) const {
  Id dataset = open_numeric_dataset(name);
  const std::vector<hsize_t> dims = shape(name);
  std::vector<T> values(element_count(dims));
  if (!values.empty() &&
      H5Dread(dataset.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    fail(name, "cannot read dataset (truncated or corrupt file?)");
  }
  if (shape_out) {
    *shape_out = dims;
  }
  return values;
}

template <class T>
void Node::read_into(std::string_view name, std::span<T> destination, const std::vector<hsize_t>& expected) const {
  Id dataset = open_numeric_dataset(name);
  const std::vector<hsize_t> dims = shape(name);
  if (dims != expected || element_count(dims) != destination.size()) {
    fail(name, "shape " + shape_text(dims) + ", expected " + shape_text(expected));
  }
  if (!destination.empty() &&
      H5Dread(dataset.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, destination.data()) < 0) {
    fail(name, "cannot read dataset (truncated or corrupt file?)");
  }
}

template <class T>
std::vector<T> Node::read_shaped(std::string_view name, const std::vector<hsize_t>& expected) const {
  std::vector<hsize_t> dims;
  std::vector<T> values = read<T>(name, &dims);
  if (dims != expected) {
    fail(name, "shape " + shape_text(dims) + ", expected " + shape_text(expected));
  }
  return values;
}

void Node::write_strings(std::string_view name, const std::vector<std::string>& values) const {
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const std::string& value : values) {
    pointers.push_back(value.c_str());
  }
  const hsize_t count = values.size();
  Id type = variable_string_type();
  Id space(H5Screate_simple(1, &count, nullptr));
  Id properties = dataset_properties();
  Id dataset(H5Dcreate2(id(), cstr(name).c_str(), type.get(), space.get(), H5P_DEFAULT,
                        properties.get(), H5P_DEFAULT));
  if (dataset.get() < 0 ||
      (count > 0 && H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()) < 0)) {
    fail(name, "cannot write dataset");
  }
}

std::vector<std::string> Node::read_strings(std::string_view name) const {
  Id dataset = open_dataset(name);
  Id type(H5Dget_type(dataset.get()));
  if (H5Tget_class(type.get()) != H5T_STRING) {
    fail(name, "expected a string dataset");
  }
  const std::vector<hsize_t> dims = shape(name);
  if (dims.size() != 1) {
    fail(name, "expected a one-dimensional string dataset");
  }
  if (dims[0] == 0) {
    return {};
  }
  auto values = read_string_values(type.get(), dims[0], [&](hid_t memory_type, void* buffer) {
    return H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
  });
  if (values.size() != dims[0]) {
    fail(name, "cannot read dataset (truncated or corrupt file?)");
  }
  return values;
}

#define HAZSIM_H5_INSTANTIATE(T)                                                                   \
  template void Node::write<T>(std::string_view, std::span<const T>, std::vector<hsize_t>) const; \
  template std::vector<T> Node::read<T>(std::string_view, std::vector<hsize_t>*) const;            \
  template std::vector<T> Node::read_shaped<T>(std::string_view, const std::vector<hsize_t>&) const; \
  template void Node::read_into<T>(std::string_view, std::span<T>, const std::vector<hsize_t>&) const; \
  template void Node::create_growable<T>(std::string_view, const std::vector<hsize_t>&, hsize_t) const; \
  template void Node::append_rows<T>(std::string_view, std::span<const T>) const;
HAZSIM_H5_INSTANTIATE(std::int8_t)
HAZSIM_H5_INSTANTIATE(std::uint8_t)
HAZSIM_H5_INSTANTIATE(std::int32_t)
HAZSIM_H5_INSTANTIATE(std::uint32_t)
HAZSIM_H5_INSTANTIATE(std::int64_t)
HAZSIM_H5_INSTANTIATE(std::uint64_t)
HAZSIM_H5_INSTANTIATE(float)
HAZSIM_H5_INSTANTIATE(double)
#undef HAZSIM_H5_INSTANTIATE

} // namespace hazsim::h5
