#pragma once
//! \file paths.hpp
//! Where hazsim finds its input data and keeps what it derives from it. The same order is used by
//! the set-up (tools/setup.sh asks `hazsim data locate`) and by every command.

#include <filesystem>
#include <optional>
#include <string>

namespace hazsim::paths {

//! A directory holding `hazard_dataset/` and `school_graph/`, and how it was found.
struct DataRoot {
  std::filesystem::path directory;
  std::string source; //!< "$HAZSIM_DATA", "../shared/data" or "upstream clones in the cache"
};

//! The data directory, searched in this order: `$HAZSIM_DATA`; `../shared/data` beside the checkout
//! (development and CI machines); the upstream clones the set-up makes in the cache.
//! Returns nothing when no candidate holds the data; throws InputError when `$HAZSIM_DATA` is set
//! but does not hold it (an explicit choice is never silently replaced).
std::optional<DataRoot> locate_data();

//! `$HAZSIM_CACHE`, else `$XDG_CACHE_HOME/hazsim`, else `~/.cache/hazsim`.
std::filesystem::path cache_directory();

//! Where the set-up clones the upstream repositories and links them as a data root.
std::filesystem::path upstream_data_root();

//! Where this hazsim's own files are: the checkout it was built in, or an install's
//! `<prefix>/share/hazsim`, found at run time above the library's own file (so a copied or moved
//! checkout or install finds its own; no path is compiled in). Nothing when neither is there.
struct Home {
  std::filesystem::path directory;
  bool installed = false; //!< share/hazsim of an install, not a checkout
};
const std::optional<Home>& home();
//! The directory of libhazsim itself (build/, or an install's lib/): where hazsim looks for the
//! parts built beside it, such as the Python host (session/python_planners.hpp).
std::filesystem::path library_directory();
//! home()'s directory (scenarios/, tools/, analysis/); InputError naming the library when none.
std::filesystem::path home_directory();
//! `../shared/data` beside the checkout, the second place locate_data() searches; nothing for an
//! install or without a home.
std::optional<std::filesystem::path> shared_data_beside_checkout();

//! Files inside a data root.
std::filesystem::path dataset_pickle(const std::filesystem::path& data_root);
std::filesystem::path school_graph_directory(const std::filesystem::path& data_root);

//! Derived files in the cache.
std::filesystem::path default_dataset_file();       //!< the imported dataset (HDF5)
std::filesystem::path default_embedding_store();    //!< GloVe 6B-100d as a hazsim store (HDF5)
std::filesystem::path default_embedding_source();   //!< the JSON unpacked from the npm package

//! Where commands write their outputs and keep their caches: `$HAZSIM_RESULTS`, else `results` in
//! hazsim's home (home(): the checkout, or share/hazsim of an install), whatever the working
//! directory; `results` in the working directory when there is no home.
std::filesystem::path results_directory();
//! `<results>/perception`: the perception caches, tables and plots.
std::filesystem::path perception_directory();
std::filesystem::path default_language_cache(); //!< `<results>/perception/language_cache.h5`
std::filesystem::path default_vision_cache();   //!< `<results>/perception/vision_cache.h5`
//! `<results>/perception/fusion_tempering.h5`: the fitted exponents of tempered fusion.
std::filesystem::path default_fusion_tempering();

//! The dataset file to use: `explicit_path` if given, else the default in the cache.
std::filesystem::path dataset_file(const std::string& explicit_path);
//! The embedding store to use: `explicit_path` if given, else the default in the cache.
std::filesystem::path embedding_store(const std::string& explicit_path);

//! `file` as results and provenance record it, the same in every checkout: below the results
//! directory, the cache, the data root or hazsim's home, as `<results>/…`, `<cache>/…`, `@data/…`
//! (the scenarios' own syntax for a data file) or `<hazsim>/…`; any other path as given.
std::string portable(const std::filesystem::path& file);
//! The file a portable path names on this machine (its inverse): `<results>/…`, `<cache>/…`,
//! `@data/…` (when the data is found) and `<hazsim>/…` below their roots; any other path as given.
std::filesystem::path resolve_portable(const std::string& portable_path);

} // namespace hazsim::paths
