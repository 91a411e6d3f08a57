// The module layers of src/layers.txt, checked on every #include of the repository's code: a file
// of module A may include a header of module B only when the table lists B for A (or B is A). A
// private header (src/<m>/*.hpp) belongs to module m and only m and the tests include it. The core
// includes nothing but Eigen and the standard library, and none of its I/O headers.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = ARPLACE_SOURCE_DIR;

struct Module {
  std::string component;
  std::set<std::string> uses;
};

using Table = std::map<std::string, Module>;

Table readTable() {
  Table table;
  std::ifstream in(kRoot / "src/layers.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string name;
    Module m;
    words >> name >> m.component;
    for (std::string use; words >> use;) m.uses.insert(use);
    table[name] = m;
  }
  return table;
}

// The module a repository path belongs to: include/arplace/<m>/..., src/<m>/..., tests/support/...
// (support), other tests/... (tests), and the top folders apps, bench, fixtures, tools, python.
std::optional<std::string> moduleOf(const fs::path& relative) {
  std::vector<std::string> parts;
  for (const fs::path& p : relative) parts.push_back(p.string());
  if (parts.size() >= 4 && parts[0] == "include" && parts[1] == "arplace") return parts[2];
  if (parts.size() >= 3 && parts[0] == "src") return parts[1];
  if (parts.size() >= 2 && parts[0] == "tests") return parts[1] == "support" ? "support" : "tests";
  if (parts.size() >= 2 && (parts[0] == "apps" || parts[0] == "bench" || parts[0] == "fixtures" || parts[0] == "tools" ||
                              parts[0] == "python"))
    return parts[0];
  return std::nullopt;
}

struct Include {
  fs::path file;  // relative to the root
  int line = 0;
  std::string text;   // as written between the quotes or brackets
  bool angled = false;
};

std::vector<Include> includesOf(const fs::path& relative) {
  static const std::regex pattern(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<Include> out;
  std::ifstream in(kRoot / relative);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::smatch m;
    if (std::regex_search(line, m, pattern)) out.push_back({relative, n, m[2].str(), m[1].str() == "<"});
  }
  return out;
}

// Every .cpp and .hpp of the repository, build trees and git's folder left out.
std::vector<fs::path> codeFiles() {
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(kRoot); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name == ".git" || name.rfind("build", 0) == 0 || name == "demo_out")) {
      it.disable_recursion_pending();
      continue;
    }
    const std::string ext = it->path().extension().string();
    if (it->is_regular_file() && (ext == ".cpp" || ext == ".hpp")) files.push_back(fs::relative(it->path(), kRoot));
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The repository path a quoted include names: "arplace/..." (include/), "fixtures/..." (the root),
// "support/..." (tests/), else relative to the including file's folder.
std::optional<fs::path> resolve(const Include& inc) {
  const fs::path text = inc.text;
  for (const fs::path& candidate :
       {fs::path("include") / text, text, fs::path("tests") / text, (inc.file.parent_path() / text).lexically_normal()}) {
    if (fs::exists(kRoot / candidate)) return candidate;
  }
  return std::nullopt;
}

// Standard headers that do I/O: not in the core.
const std::set<std::string> kIoHeaders = {"fstream", "iostream", "istream", "cstdio", "stdio.h", "filesystem"};

std::string where(const Include& inc) { return inc.file.string() + ":" + std::to_string(inc.line) + ": "; }

TEST(LayerTable, EveryModuleOfTheSourceTreeIsInTheTableAndUsesOnlyModulesBelowIt) {
  const Table table = readTable();
  ASSERT_FALSE(table.empty()) << "src/layers.txt not read";
  std::vector<std::string> order;
  {
    std::ifstream in(kRoot / "src/layers.txt");
    std::string line;
    while (std::getline(in, line))
      if (!line.empty() && line[0] != '#') order.push_back(line.substr(0, line.find_first_of(" \t")));
  }
  for (std::size_t i = 0; i < order.size(); ++i)
    for (const std::string& use : table.at(order[i]).uses) {
      const auto pos = std::find(order.begin(), order.end(), use);
      EXPECT_TRUE(pos != order.end() && pos < order.begin() + static_cast<long>(i))
          << "src/layers.txt: " << order[i] << " uses '" << use << "', which is not a module above it in the table";
    }
  for (const char* top : {"src", "include/arplace"})
    for (const auto& e : fs::directory_iterator(kRoot / top)) {
      if (!e.is_directory()) continue;
      EXPECT_TRUE(table.count(e.path().filename().string()) != 0)
          << top << "/" << e.path().filename().string() << " is a module missing from src/layers.txt";
    }
}

// The includes of `file` (of module `from`) that break the table, one message each.
std::vector<std::string> violationsOf(const Table& table, const std::string& from, const std::vector<Include>& includes) {
  std::vector<std::string> violations;
  const auto self = table.find(from);
  if (self == table.end()) return {includes.empty() ? from : where(includes[0]) + "module '" + from + "' is not in src/layers.txt"};
  const bool core = self->second.component == "core";
  for (const Include& inc : includes) {
    // <arplace/...> names the same headers as "arplace/...": it is checked like them.
    if (inc.angled && inc.text.rfind("arplace/", 0) != 0) {
      const bool eigen = inc.text.rfind("Eigen/", 0) == 0;
      const bool standard = inc.text.find('/') == std::string::npos && inc.text.find(".h") == std::string::npos;
      if (core && !eigen && !(standard && kIoHeaders.count(inc.text) == 0))
        violations.push_back(where(inc) + "the core module '" + from + "' includes <" + inc.text +
                             "> (the core uses Eigen and the standard library only, without I/O)");
      continue;
    }
    const std::optional<fs::path> target = resolve(inc);
    if (!target) {
      violations.push_back(where(inc) + "\"" + inc.text + "\" names no file of the repository");
      continue;
    }
    const std::optional<std::string> to = moduleOf(*target);
    if (!to) {
      violations.push_back(where(inc) + "\"" + inc.text + "\" is outside every module");
      continue;
    }
    const bool privateHeader = target->begin()->string() == "src";
    if (privateHeader && inc.file.begin()->string() == "include") {
      violations.push_back(where(inc) + "the public header includes the private header " + target->string() +
                           " (it is not installed)");
      continue;
    }
    if (privateHeader && *to != from && from != "tests") {
      violations.push_back(where(inc) + "module '" + from + "' includes the private header " + target->string() +
                           " of module '" + *to + "'");
      continue;
    }
    if (*to != from && self->second.uses.count(*to) == 0)
      violations.push_back(where(inc) + "module '" + from + "' may not include module '" + *to + "' (\"" + inc.text +
                           "\"; src/layers.txt)");
  }
  return violations;
}

TEST(LayerTable, EveryIncludeFollowsTheTable) {
  const Table table = readTable();
  ASSERT_FALSE(table.empty()) << "src/layers.txt not read";
  std::size_t checked = 0;
  std::vector<std::string> violations;
  for (const fs::path& file : codeFiles()) {
    const std::optional<std::string> from = moduleOf(file);
    if (!from) {
      violations.push_back(file.string() + ": code outside every module (src/<module>, include/arplace/<module>, "
                           "apps, bench, fixtures, tools, python, tests)");
      continue;
    }
    const std::vector<Include> includes = includesOf(file);
    checked += includes.size();
    for (std::string& v : violationsOf(table, *from, includes)) violations.push_back(std::move(v));
  }
  EXPECT_GT(checked, 1000u) << "too few includes found: is ARPLACE_SOURCE_DIR the repository?";
  std::string all;
  for (const std::string& v : violations) all += v + "\n";
  EXPECT_TRUE(violations.empty()) << violations.size() << " includes break the layers:\n" << all;
}

TEST(LayerTable, TheCheckerFindsWrongWayIncludes) {
  const Table table = readTable();
  const auto inc = [](const char* text, bool angled = false) { return Include{"src/place/new.cpp", 7, text, angled}; };
  EXPECT_TRUE(violationsOf(table, "place", {inc("arplace/grid/grid.hpp"), inc("vector", true), inc("Eigen/Core", true)}).empty());
  const std::vector<std::string> up = violationsOf(table, "place", {inc("arplace/io/scene_yaml.hpp")});
  ASSERT_EQ(up.size(), 1u);
  EXPECT_EQ(up[0], "src/place/new.cpp:7: module 'place' may not include module 'io' (\"arplace/io/scene_yaml.hpp\"; src/layers.txt)");
  EXPECT_EQ(violationsOf(table, "place", {inc("fstream", true)}).size(), 1u);
  EXPECT_EQ(violationsOf(table, "place", {inc("yaml-cpp/yaml.h", true)}).size(), 1u);
  EXPECT_EQ(violationsOf(table, "sim", {inc("../io/strict_yaml.cpp")}).size(), 1u);  // another module's src/
  EXPECT_EQ(violationsOf(table, "place", {inc("arplace/place/no_such_header.hpp")}).size(), 1u);
  EXPECT_TRUE(violationsOf(table, "io", {inc("yaml-cpp/yaml.h", true)}).empty());  // adapters may
  EXPECT_EQ(violationsOf(table, "place", {inc("arplace/io/scene_yaml.hpp", true)}).size(), 1u);  // <arplace/...>
  const Include fromPublic{"include/arplace/pipeline/new.hpp", 3, "../../../src/pipeline/stage.hpp", false};
  EXPECT_EQ(violationsOf(table, "pipeline", {fromPublic}).size(), 1u);  // a public header, a private one
}

}  // namespace
