// Structured fuzzing of the structure checks of every HDF5 file hazsim reads. The input does not
// become the file's bytes — that would fuzz libhdf5's own parser, which hazsim does not own — but
// a list of edits applied to a valid file of one of hazsim's layouts: remove an object or an
// attribute, replace a dataset by one of another type, rank, shape or content (NaN, ±Inf, huge and
// negative values), or an attribute by one of another type or value. The matching reader must
// then accept the file or refuse it with an InputError.

#include "fuzz_support.hpp"

#include "hazsim/perception/cross_validation.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/data/embeddings.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace hazsim;

StoredLikelihood tiny_likelihood() {
  const std::vector<std::uint32_t> scenes{0, 0, 1, 1};
  const std::vector<int> truth{1, 2, 1, 2};
  const std::vector<int> predicted{1, 2, 2, 2};
  return stored_likelihood(cross_validate_fixed_predictions(scenes, 2, truth, predicted, 2), "mode");
}

void write_dataset(const fs::path& path) {
  Image a;
  a.movie = "M";
  a.scene = "S";
  a.key = "1";
  a.img_path = "test/M/S/img1.png";
  a.split = Split::test;
  a.votes = {0, 1, 2, 12, 0};
  a.mode = 4;
  Image b = a;
  b.scene = "T";
  b.img_path = "train/M/T/img2.png";
  b.split = Split::train;
  b.votes = {15, 0, 0, 0, 0};
  b.mode = 1;
  Dataset::from_records({a, b}, {{0, "fire", 5}, {0, "smoke", 3}, {1, "calm", 1}}, "ab", "fuzz").save(path);
}

void write_embeddings(const fs::path& path) {
  EmbeddingStore::save(path, EmbeddingTable{2, {"fire", "calm"}, {1, 2, 3, 4}}, EmbeddingSource{"f", "glove-text", "ab"});
}

void write_language_cache(const fs::path& path) {
  LanguageCache cache;
  cache.kind = {KeywordKind::single_word, KeywordKind::out_of_vocabulary, KeywordKind::multi_word};
  cache.prediction = {5, 0, 2};
  cache.probabilities = {DangerPmf{0, 0, 0, 0.25, 0.75}, DangerPmf{}, DangerPmf{0.1, 0.6, 0.1, 0.1, 0.1}};
  cache.cv_prediction = {4, 0, 2}; // out-of-fold estimates (cache version 2), 0 where none
  cache.cv_fold = {1, -1, 0};
  cache.likelihood = tiny_likelihood();
  cache.model = "SVM-rbf";
  cache.model_parameters = "{}";
  cache.trained_on = "train";
  cache.save(path);
}

void write_vision_cache(const fs::path& path) {
  VisionCache cache;
  cache.prediction = {4, 0};
  cache.confidence = {DangerPmf{0.1, 0.1, 0.1, 0.6, 0.1}, DangerPmf{}};
  cache.likelihood = tiny_likelihood();
  cache.source = "surrogate";
  cache.source_detail = "fuzz";
  cache.save(path);
}

struct Layout {
  std::string valid_bytes; // a valid file of this layout, written once at start-up
  std::function<void(const fs::path&)> read;
};

Layout make_layout(const std::function<void(const fs::path&)>& write_valid,
                   std::function<void(const fs::path&)> read) {
  const fs::path path = fuzz::scratch_file(".valid.h5");
  write_valid(path);
  std::string bytes = read_file(path);
  fs::remove(path);
  return Layout{std::move(bytes), std::move(read)};
}

const std::vector<Layout>& layouts() {
  static const std::vector<Layout> all{
      make_layout(write_dataset, [](const fs::path& p) { Dataset::load(p); }),
      make_layout(write_embeddings, [](const fs::path& p) { EmbeddingStore::load(p); }),
      make_layout(write_language_cache, [](const fs::path& p) { LanguageCache::load(p, 3); }),
      make_layout(write_vision_cache, [](const fs::path& p) { VisionCache::load(p, 2); }),
  };
  return all;
}

// Every group and dataset below the root, by path.
std::vector<std::string> objects_of(hid_t file) {
  std::vector<std::string> names;
  H5Ovisit(
      file, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t, const char* name, const H5O_info_t*, void* data) -> herr_t {
        if (std::string(name) != ".") {
          static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
        }
        return 0;
      },
      &names);
  return names;
}

std::vector<std::string> attributes_of(hid_t object) {
  std::vector<std::string> names;
  H5Aiterate2(
      object, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr,
      [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &names);
  return names;
}

double fuzzed_double(FuzzedDataProvider& input) {
  static const double special[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                   -std::numeric_limits<double>::infinity(), 1e300, -1e300, -1, 0, 1, 0.2, 5, 6, 1e9};
  return input.ConsumeBool() ? special[input.ConsumeIntegralInRange<std::size_t>(0, std::size(special) - 1)]
                             : input.ConsumeFloatingPoint<double>();
}

hid_t fuzzed_type(FuzzedDataProvider& input, bool& is_string) {
  static const hid_t numeric[] = {H5T_NATIVE_INT8,  H5T_NATIVE_UINT8, H5T_NATIVE_INT32, H5T_NATIVE_UINT32,
                                  H5T_NATIVE_INT64, H5T_NATIVE_UINT64, H5T_NATIVE_FLOAT, H5T_NATIVE_DOUBLE};
  const auto choice = input.ConsumeIntegralInRange<std::size_t>(0, std::size(numeric));
  is_string = choice == std::size(numeric);
  if (is_string) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    return type;
  }
  return H5Tcopy(numeric[choice]);
}

// Writes a dataset or attribute of a fuzzed type, rank (0–3), shape and content.
void write_fuzzed(FuzzedDataProvider& input, hid_t location, const std::string& name, bool attribute) {
  const int rank = input.ConsumeIntegralInRange<int>(0, 3);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  hsize_t count = 1;
  for (hsize_t& dim : dims) {
    dim = input.ConsumeIntegralInRange<hsize_t>(0, 6);
    count *= dim;
  }
  bool is_string = false;
  const hid_t type = fuzzed_type(input, is_string);
  const hid_t space = rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims.data(), nullptr);
  const hid_t object = attribute ? H5Acreate2(location, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT)
                                 : H5Dcreate2(location, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (object >= 0 && count > 0) {
    if (is_string) {
      std::vector<std::string> texts;
      std::vector<const char*> pointers;
      for (hsize_t i = 0; i < count; ++i) texts.push_back(input.ConsumeRandomLengthString(16));
      for (const auto& text : texts) pointers.push_back(text.c_str());
      attribute ? H5Awrite(object, type, pointers.data()) : H5Dwrite(object, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data());
    } else {
      std::vector<double> values;
      for (hsize_t i = 0; i < count; ++i) values.push_back(fuzzed_double(input));
      // Written as doubles and converted by HDF5; out-of-range integers saturate or wrap, both fine.
      attribute ? H5Awrite(object, H5T_NATIVE_DOUBLE, values.data())
                : H5Dwrite(object, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    }
  }
  if (object >= 0) {
    attribute ? H5Aclose(object) : H5Dclose(object);
  }
  H5Sclose(space);
  H5Tclose(type);
}

void apply_edit(FuzzedDataProvider& input, hid_t file) {
  std::vector<std::string> objects = objects_of(file);
  objects.insert(objects.begin(), "/");
  const std::string target = objects[input.ConsumeIntegralInRange<std::size_t>(0, objects.size() - 1)];
  const hid_t object = H5Oopen(file, target.c_str(), H5P_DEFAULT);
  if (object < 0) {
    return;
  }
  const bool is_dataset = H5Iget_type(object) == H5I_DATASET;
  const std::vector<std::string> attributes = attributes_of(object);
  switch (input.ConsumeIntegralInRange<int>(0, 3)) {
  case 0: // remove the object
    if (target != "/") {
      H5Ldelete(file, target.c_str(), H5P_DEFAULT);
    }
    break;
  case 1: // replace a dataset by another one of the same name
    if (is_dataset) {
      H5Oclose(object);
      const auto slash = target.find_last_of('/');
      const std::string parent = slash == 0 ? "/" : target.substr(0, slash);
      H5Ldelete(file, target.c_str(), H5P_DEFAULT);
      const hid_t group = H5Gopen2(file, parent.c_str(), H5P_DEFAULT);
      write_fuzzed(input, group, target.substr(slash + 1), false);
      H5Gclose(group);
      return;
    }
    break;
  case 2: // remove an attribute
    if (!attributes.empty()) {
      H5Adelete(object, attributes[input.ConsumeIntegralInRange<std::size_t>(0, attributes.size() - 1)].c_str());
    }
    break;
  default: // replace (or add) an attribute
    if (!attributes.empty()) {
      const std::string name = attributes[input.ConsumeIntegralInRange<std::size_t>(0, attributes.size() - 1)];
      H5Adelete(object, name.c_str());
      write_fuzzed(input, object, name, true);
    }
    break;
  }
  H5Oclose(object);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider input(data, size);
  const Layout& layout = layouts()[input.ConsumeIntegralInRange<std::size_t>(0, layouts().size() - 1)];
  const fs::path path = fuzz::scratch_file(".h5");
  fuzz::write_bytes(path, layout.valid_bytes);
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const int edits = input.ConsumeIntegralInRange<int>(0, 4);
    for (int i = 0; i < edits && file >= 0; ++i) {
      apply_edit(input, file);
    }
    if (file >= 0) {
      H5Fclose(file);
    }
  }
  fuzz::expect_clean([&] { layout.read(path); });
  return 0;
}
