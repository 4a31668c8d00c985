#pragma once
//! \file python_planners.hpp
//! Planners written in Python for the command line (`--python FILE.py`): the file is run by
//! hazsim's Python host — a small library built with the Python module and installed beside it,
//! which embeds the interpreter — and every hazsim.register_planner call in it registers into the
//! command's registry. The host is loaded on first use only, so a command without Python planners
//! never loads Python, and a build without the Python module says so when asked for one.

#include "hazsim/planners/planner_registry.hpp"

#include <filesystem>
#include <optional>
#include <vector>

namespace hazsim {

//! The file name of the host library, in the Python package's directory.
inline constexpr const char* kPythonHostLibrary = "libhazsim_python_host.so";
//! The host's entry point: runs one Python file with hazsim.register_planner writing into `registry`.
inline constexpr const char* kPythonHostEntryPoint = "hazsim_load_python_planners";
using PythonHostEntryPoint = void (*)(PlannerRegistry& registry, const char* file);

//! Where the host may be, relative to libhazsim: the build tree's python/hazsim/, an install's
//! python3/dist-packages/hazsim/, a venv's python3.X/site-packages/hazsim/ (pip).
std::vector<std::filesystem::path> python_host_candidates(const std::filesystem::path& library_directory);

//! Runs `file` (InputError naming it when it is missing or raises; UsageError when the host is
//! not there, saying where it was looked for).
void load_python_planners(const std::filesystem::path& file, PlannerRegistry& registry);

//! Runs the files with `runner` instead of the host: a process that is itself Python (the module)
//! runs them in its own interpreter; loading the host there would bring a second libpython.
void use_python_runner(PythonHostEntryPoint runner);

} // namespace hazsim
