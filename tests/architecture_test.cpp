// The tree's structure, read from its #include lines: one concept per file (a .hpp and its .cpp), no cycle
// between concepts, and Box2D's headers only where the physics is (style.md; issue "one run loop").
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

struct Includes {
  std::map<std::string, std::set<std::string>> concepts;  // concept (path without extension) -> concepts it includes
  std::map<std::string, std::set<std::string>> system;    // source file -> <...> headers it includes
};

Includes read_includes() {
  Includes in;
  const fs::path src = test::source_path("src");
  const std::regex local("^#include \"([^\"]+)\\.hpp\""), angle("^#include <([^>]+)>");
  for (const auto& entry : fs::recursive_directory_iterator(src)) {
    const fs::path p = entry.path();
    if (p.extension() != ".hpp" && p.extension() != ".cpp") continue;
    const std::string file = fs::relative(p, src).string();
    const std::string concept_name = fs::relative(p, src).replace_extension().string();
    in.concepts[concept_name];
    std::ifstream f(p);
    std::string line;
    std::smatch m;
    while (std::getline(f, line)) {
      if (std::regex_search(line, m, local) && m[1] != concept_name) in.concepts[concept_name].insert(m[1]);
      if (std::regex_search(line, m, angle)) in.system[file].insert(m[1]);
    }
  }
  return in;
}

TEST(Architecture, NoTwoConceptsIncludeEachOtherDirectlyOrThroughOthers) {
  const Includes in = read_includes();
  ASSERT_GT(in.concepts.size(), 20u);
  std::map<std::string, int> mark;  // 1: on the current path, 2: done
  std::vector<std::string> path;
  std::string cycle;
  std::function<void(const std::string&)> visit = [&](const std::string& c) {
    mark[c] = 1;
    path.push_back(c);
    const auto it = in.concepts.find(c);
    if (it != in.concepts.end())
      for (const std::string& d : it->second) {
        if (!cycle.empty()) break;
        if (mark[d] == 1) {
          for (auto k = std::find(path.begin(), path.end(), d); k != path.end(); ++k) cycle += *k + " -> ";
          cycle += d;
        } else if (mark[d] == 0) {
          visit(d);
        }
      }
    path.pop_back();
    mark[c] = 2;
  };
  for (const auto& [c, _] : in.concepts)
    if (mark[c] == 0 && cycle.empty()) visit(c);
  EXPECT_EQ(cycle, "") << "an include cycle between concepts";
}

TEST(Architecture, OnlyThePhysicsSeesBoxTwoDsHeaders) {
  const std::set<std::string> allowed = {"physics.cpp", "contact_recorder.hpp", "contact_recorder.cpp",
                                         "box2d_timer.cpp"};
  const Includes in = read_includes();
  for (const auto& [file, headers] : in.system)
    for (const std::string& h : headers)
      if (h.rfind("box2d/", 0) == 0) EXPECT_TRUE(allowed.count(file)) << file << " includes <" << h << ">";
  for (const auto& [c, deps] : in.concepts)
    if (deps.count("contact_recorder"))
      EXPECT_TRUE(c == "physics") << c << " includes contact_recorder.hpp, which carries Box2D's types";
}

}  // namespace
}  // namespace tubeswarm
