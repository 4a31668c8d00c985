// docs/data-formats.md documents every object of every HDF5 file hazsim writes. Each kind of file
// is made here as a user makes it (the CLI on small synthetic inputs), every group, dataset and
// attribute in it is listed, and each must be named in the section of the document for its
// `@filetype`, so that the document and the files cannot drift apart.
//
// What counts as named: the first column of a section's tables holds the objects, in backticks
// (`runs/start`; `@seed`; a list `cells/runs`, `successes` shares the first one's group; `<c>` and
// `<name>` stand for any one name; `@provenance_*` for any suffix; a group is named by the names
// inside it). A group named with a trailing
// slash (`likelihood/`, `model/`) is documented in prose: any name in backticks in the section, or
// in the section its row points to ("above": Likelihood groups), names its members. The section
// "Every HDF5 file" holds what all files carry.

#include "hazsim/io/text_file.hpp"

#include "language_test_data.hpp"
#include "sweep_resume_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>
#include <hdf5.h>

#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace hazsim {
namespace {

namespace fs = std::filesystem;

// ---- the objects of a file ----------------------------------------------------------------------

// "group/dataset", "group/" for a group, "@name" or "group/@name" for an attribute.
struct ObjectList {
  std::set<std::string> names;
  std::string filetype;
};

herr_t add_attribute(hid_t, const char* name, const H5A_info_t*, void* data) {
  auto* context = static_cast<std::pair<ObjectList*, std::string>*>(data);
  context->first->names.insert(context->second + "@" + name);
  return 0;
}

void add_attributes_of(hid_t object, const std::string& prefix, ObjectList& list) {
  std::pair<ObjectList*, std::string> context{&list, prefix};
  hsize_t index = 0;
  H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &index, add_attribute, &context);
}

herr_t add_object(hid_t root, const char* name, const H5L_info_t*, void* data) {
  auto* list = static_cast<ObjectList*>(data);
  const hid_t object = H5Oopen(root, name, H5P_DEFAULT);
  const bool group = H5Iget_type(object) == H5I_GROUP;
  list->names.insert(std::string(name) + (group ? "/" : ""));
  add_attributes_of(object, std::string(name) + "/", *list);
  H5Oclose(object);
  return 0;
}

ObjectList objects_of(const fs::path& path) {
  ObjectList list;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(file, 0) << path;
  add_attributes_of(file, "", list);
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, add_object, &list);
  H5Fclose(file);
  list.filetype = h5::Node::open_file(path).string_attribute("filetype");
  return list;
}

// ---- what the document names ---------------------------------------------------------------------

struct Section {
  std::string heading, body;
};

std::vector<Section> sections_of_the_document() {
  std::vector<Section> sections;
  std::istringstream text(read_file(fs::path(HAZSIM_TEST_SOURCE_DIR) / ".." / "docs" / "data-formats.md"));
  for (std::string line; std::getline(text, line);) {
    if (line.starts_with("## ")) {
      sections.push_back({line, ""});
    } else if (!sections.empty()) {
      sections.back().body += line + "\n";
    }
  }
  return sections;
}

std::vector<std::string> backticked(const std::string& text) {
  std::vector<std::string> words;
  const std::regex word("`([^`]+)`");
  for (std::sregex_iterator it(text.begin(), text.end(), word), end; it != end; ++it) {
    words.push_back((*it)[1]);
  }
  return words;
}

// A name of the document as a pattern over object names: `<…>` one name, a trailing `*` any suffix.
std::regex pattern_of(const std::string& name) {
  std::string pattern;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name[i] == '<') {
      i = name.find('>', i);
      pattern += "[^/]+";
    } else if (name[i] == '*') {
      pattern += ".*";
    } else {
      pattern += std::regex_replace(std::string(1, name[i]), std::regex(R"([.^$|()\[\]{}+?\\])"), R"(\$&)");
    }
  }
  return std::regex(pattern);
}

// The names in the first column of a section's table rows, with their shared prefixes filled in.
std::vector<std::string> table_names(const std::string& body) {
  std::vector<std::string> names;
  std::istringstream lines(body);
  for (std::string line; std::getline(lines, line);) {
    if (!line.starts_with("| `")) {
      continue;
    }
    const std::string first_cell = line.substr(1, line.find(" |", 1) - 1);
    std::string group; // "cells/" after `cells/runs`; "model/" after `model/@name`
    for (std::string name : backticked(first_cell)) {
      const std::size_t slash = name.rfind('/', name.size() - 2);
      if (slash != std::string::npos) {
        group = name.substr(0, slash + 1);
      } else if (!name.ends_with("/")) {
        name = group + name;
      }
      names.push_back(name);
    }
  }
  return names;
}

class Document {
public:
  Document() : sections_(sections_of_the_document()) {}

  // The section of a filetype: the one whose heading names it, else the first whose text does.
  const Section& section_of(const std::string& filetype) const {
    const std::string quoted = "`" + filetype + "`";
    for (const Section& section : sections_) {
      if (section.heading.find(quoted) != std::string::npos) {
        return section;
      }
    }
    for (const Section& section : sections_) {
      if (section.body.find(quoted) != std::string::npos) {
        return section;
      }
    }
    throw std::runtime_error("docs/data-formats.md has no section for " + filetype);
  }
  const Section& titled(const std::string& start) const {
    for (const Section& section : sections_) {
      if (section.heading.starts_with("## " + start)) {
        return section;
      }
    }
    throw std::runtime_error("docs/data-formats.md has no section '" + start + "'");
  }

  //! The objects of `list` that its section (and "Every HDF5 file") leaves unnamed.
  std::vector<std::string> undocumented(const ObjectList& list) const {
    const Section& section = section_of(list.filetype);
    std::vector<std::string> names = table_names(section.body);
    for (const std::string& name : table_names(titled("Every HDF5 file").body)) {
      names.push_back(name);
    }
    std::vector<std::regex> patterns;
    std::vector<std::string> prose_groups; // "likelihood/", "model/": members named in prose
    for (const std::string& name : names) {
      patterns.push_back(pattern_of(name));
      if (name.ends_with("/")) {
        prose_groups.push_back(name);
      }
      // A group is named by the names inside it: `runs/metrics/<c>/<name>` names `runs/`,
      // `runs/metrics/` and `runs/metrics/<c>/`.
      for (std::size_t slash = name.find('/'); slash != std::string::npos && slash + 1 < name.size();
           slash = name.find('/', slash + 1)) {
        patterns.push_back(pattern_of(name.substr(0, slash + 1)));
      }
    }
    std::set<std::string> prose;
    for (const Section* text : {&section, &titled("Likelihood groups")}) {
      for (const std::string& word : backticked(text->body)) {
        prose.insert(word);
      }
    }
    std::vector<std::string> missing;
    for (const std::string& object : list.names) {
      const bool in_a_table = std::any_of(patterns.begin(), patterns.end(),
                                          [&](const std::regex& pattern) { return std::regex_match(object, pattern); });
      const bool in_prose = std::any_of(prose_groups.begin(), prose_groups.end(), [&](const std::string& group) {
        if (!object.starts_with(group)) {
          return false;
        }
        std::string member = object.substr(group.size());
        member = member.ends_with("/") ? member.substr(0, member.size() - 1) : member;
        return member.find('/') == std::string::npos &&
               (prose.contains(member) || (member.starts_with("@") && prose.contains(member.substr(1))));
      });
      if (!in_a_table && !in_prose) {
        missing.push_back(object);
      }
    }
    return missing;
  }

private:
  std::vector<Section> sections_;
};

void expect_documented(const Document& document, const fs::path& file) {
  SCOPED_TRACE(file.filename().string());
  const ObjectList list = objects_of(file);
  ASSERT_FALSE(list.names.empty());
  const std::vector<std::string> missing = document.undocumented(list);
  EXPECT_TRUE(missing.empty()) << list.filetype << " objects not in docs/data-formats.md: "
                               << fmt::format("{}", fmt::join(missing, ", "));
}

// ---- the files ----------------------------------------------------------------------------------

void run_ok(const std::vector<std::string>& arguments, const std::vector<std::string>& environment = {}) {
  const ProcessResult result = testing::run_hazsim(arguments, environment);
  ASSERT_EQ(result.exit_status, 0) << fmt::format("hazsim {}: {}", fmt::join(arguments, " "), result.standard_error);
}

TEST(DataFormatsDoc, EveryObjectOfEveryResultAndJournalFileIsDocumented) {
  const Document document;
  testing::SmallInputs inputs;
  const fs::path scenario = inputs.write_scenario(testing::resume_scenario(inputs, 120) + R"(
[[planners]]
name = "hindsight"
modalities = ["vision"]
)");
  const fs::path out = inputs.dir / "sweep";
  ASSERT_EQ(testing::sweep(inputs, scenario, out, {"--block-runs", "40"}).exit_status, 0);
  expect_documented(document, out / "results.h5");
  const fs::path killed = inputs.dir / "killed";
  EXPECT_EQ(testing::sweep(inputs, scenario, killed, {"--block-runs", "40"}, {"HAZSIM_TEST_KILL_AT=block-committed:0"})
                .exit_status,
            testing::kKilled);
  ASSERT_EQ(testing::block_files(killed).size(), 1u);
  expect_documented(document, testing::block_files(killed).front()); // a block's shard
  const fs::path checkpointed = inputs.dir / "killed-without-records";
  EXPECT_EQ(testing::sweep(inputs, scenario, checkpointed, {"--block-runs", "40", "--records", "none"},
                           {"HAZSIM_TEST_KILL_AT=block-committed:0"})
                .exit_status,
            testing::kKilled);
  ASSERT_EQ(testing::block_files(checkpointed).size(), 1u);
  expect_documented(document, testing::block_files(checkpointed).front()); // the totals' checkpoint
  run_ok({"export", (out / "results.h5").string(), "--format", "h5", "--out", (inputs.dir / "export.h5").string()});
  expect_documented(document, inputs.dir / "export.h5");
  // The inputs of the sweep, written as hazsim writes them.
  expect_documented(document, inputs.files.dataset);
  const fs::path map = inputs.dir / "diamond.h5";
  run_ok({"map", "convert", (inputs.dir / "diamond.json").string(), map.string()});
  expect_documented(document, map);
}

TEST(DataFormatsDoc, EveryObjectOfEveryCacheAndTableFileIsDocumented) {
  const Document document;
  const testing::SyntheticLanguageFiles files;
  const fs::path results = files.directory / "results";
  const std::vector<std::string> environment{"HAZSIM_RESULTS=" + results.string()};
  const std::vector<std::string> data{"--dataset", files.dataset_file.string()};
  const auto with = [](std::vector<std::string> arguments, const std::vector<std::string>& more) {
    arguments.insert(arguments.end(), more.begin(), more.end());
    return arguments;
  };
  const std::vector<std::string> store{"--store", files.store_file.string()};
  run_ok(with(with({"perceive", "language", "--folds", "3"}, data), store), environment);
  run_ok(with(with({"perceive", "language", "--table"}, data), store), environment);
  run_ok(with({"perceive", "vision", "--folds", "3"}, data), environment);
  const fs::path perception = results / "perception";
  const std::vector<std::string> caches{"--vision", (perception / "vision_cache.h5").string(), "--language",
                                        (perception / "language_cache.h5").string()};
  run_ok(with(with({"perceive", "tempering", "--draws", "3", "--max-words", "3"}, data), caches), environment);
  run_ok(with(with({"perceive", "fusion", "--table", "--repeats", "3", "--max-words", "3"}, data), caches), environment);
  run_ok(with(with({"perceive", "reliability", "--draws", "3"}, data), caches), environment);
  expect_documented(document, files.store_file);
  for (const char* file : {"language_cache.h5", "language_table.h5", "vision_cache.h5", "fusion_tempering.h5",
                           "fusion_table.h5", "reliability.h5"}) {
    expect_documented(document, perception / file);
  }
}

} // namespace
} // namespace hazsim
