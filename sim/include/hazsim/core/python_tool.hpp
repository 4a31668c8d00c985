#pragma once
//! \file python_tool.hpp
//! hazsim's Python helpers — tools/import_dataset.py (the dataset's pickle), tools/igraph_pickle_to_map.py
//! (a python-igraph pickle as a map), analysis/report.py — run with one interpreter: $HAZSIM_PYTHON,
//! else Debian's /usr/bin/python3, which has the packages the set-up installs (h5py, igraph, …).

#include <filesystem>
#include <string>
#include <vector>

namespace hazsim {

//! $HAZSIM_PYTHON, else /usr/bin/python3.
std::string python_interpreter();

//! Runs `script` (a path below hazsim's home, paths::home_directory(), e.g. "tools/import_dataset.py")
//! on `arguments` and returns what it printed. A tool reports bad input as one line "FILE: problem"
//! on stderr with a non-zero status: that line is the InputError's message (or, when it printed
//! nothing, `input` and the status).
std::string run_python_tool(const std::filesystem::path& script, const std::vector<std::string>& arguments,
                            const std::string& input);

} // namespace hazsim
