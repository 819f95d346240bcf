// The tree's structure, read from its #include lines: folders by layer with includes pointing down only
// (docs/architecture.md), no cycle between concepts (a concept: a file's path without its extension, so a
// .hpp and its .cpp are one), and Box2D's headers only where the physics is.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

struct Includes {
  std::map<std::string, std::set<std::string>> concepts;  // concept (path without extension) -> concepts it includes
  std::map<std::string, std::set<std::string>> system;    // source file -> <...> headers it includes
};

// The layers of docs/architecture.md, lowest first. A folder includes its own layer's folders and lower ones;
// folders of one rank (render, trajectories, sweep; cli, python) are peers and include none of each other.
const std::map<std::string, int> kLayerRank = {{"base", 0}, {"tube", 1},         {"engine", 2}, {"load", 3},
                                               {"run", 4},  {"render", 5},       {"trajectories", 5},
                                               {"sweep", 5}, {"cli", 6},          {"python", 6}};

bool is_layer_folder(const std::string& first) { return kLayerRank.count(first) > 0; }

// The concept an #include line of `file` (a path under src/) names, if it names one of src/'s: a quoted
// path relative to src/ or to the file's folder ("../run/output.hpp"), or an angle-bracket path into a
// layer's folder (<run/output.hpp>, which src/ as an include folder resolves too); any spacing after '#'.
std::optional<std::string> included_concept(const std::string& line, const std::string& file) {
  static const std::regex include(R"(^\s*#\s*include\s*([<"])([^">]+)\.(hpp|h|hh|inc)[">])");
  std::smatch m;
  if (!std::regex_search(line, m, include)) return std::nullopt;
  const std::string path = m[2];
  const std::string first = path.substr(0, path.find('/'));
  if (m[1] == "<") return is_layer_folder(first) ? std::optional<std::string>(path) : std::nullopt;
  if (is_layer_folder(first)) return path;
  // Relative to the file's own folder (the compiler looks there first).
  const fs::path resolved = (fs::path(file).parent_path() / path).lexically_normal();
  return resolved.string();
}

Includes read_includes() {
  Includes in;
  const fs::path src = test::source_path("src");
  const std::regex angle("^\\s*#\\s*include\\s*<([^>]+)>");
  for (const auto& entry : fs::recursive_directory_iterator(src)) {
    const fs::path p = entry.path();
    const std::string ext = p.extension().string();
    if (ext != ".hpp" && ext != ".cpp" && ext != ".h" && ext != ".inc") continue;
    const std::string file = fs::relative(p, src).string();
    const std::string concept_name = fs::relative(p, src).replace_extension().string();
    in.concepts[concept_name];
    std::ifstream f(p);
    std::string line;
    std::smatch m;
    while (std::getline(f, line)) {
      if (const auto c = included_concept(line, file); c && *c != concept_name) in.concepts[concept_name].insert(*c);
      if (std::regex_search(line, m, angle)) in.system[file].insert(m[1]);
    }
  }
  return in;
}

TEST(Architecture, TheIncludeReaderSeesRelativeAngledAndSpacedIncludes) {
  EXPECT_EQ(included_concept("#include \"run/output.hpp\"", "engine/simulation.cpp"), "run/output");
  EXPECT_EQ(included_concept("#include \"../run/output.hpp\"", "engine/simulation.cpp"), "run/output");
  EXPECT_EQ(included_concept("#include \"../../run/output.hpp\"", "engine/controllers/baseline.cpp"), "run/output");
  EXPECT_EQ(included_concept("#include \"state.hpp\"", "engine/simulation.cpp"), "engine/state");
  EXPECT_EQ(included_concept("#include <run/output.hpp>", "engine/simulation.cpp"), "run/output");
  EXPECT_EQ(included_concept("#  include \"sweep/job.h\"", "render/recording.cpp"), "sweep/job");
  EXPECT_EQ(included_concept("#include <box2d/box2d.h>", "engine/physics.cpp"), std::nullopt);
  EXPECT_EQ(included_concept("// #include \"run/output.hpp\"", "engine/simulation.cpp"), std::nullopt);
}

std::string layer_of(const std::string& concept_name) { return concept_name.substr(0, concept_name.find('/')); }

// Every include that points up a layer or across to a peer, as "FROM -> TO"; and every concept outside the
// layers' folders.
std::vector<std::string> layering_breaches(const Includes& in) {
  std::vector<std::string> breaches;
  for (const auto& [c, deps] : in.concepts) {
    const auto from = kLayerRank.find(layer_of(c));
    if (from == kLayerRank.end()) {
      breaches.push_back(c + " is in no layer's folder");
      continue;
    }
    for (const std::string& d : deps) {
      const auto to = kLayerRank.find(layer_of(d));
      if (to == kLayerRank.end()) continue;  // generated or outside src/: not a concept
      if (to->second > from->second || (to->second == from->second && to->first != from->first))
        breaches.push_back(c + " -> " + d);
    }
  }
  return breaches;
}

TEST(Architecture, EveryIncludePointsDownTheLayers) {
  const Includes in = read_includes();
  ASSERT_GT(in.concepts.size(), 60u);
  EXPECT_EQ(layering_breaches(in), std::vector<std::string>{});
}

TEST(Architecture, TheLayerCheckRefusesAnUpwardOrSidewaysInclude) {
  Includes in = read_includes();
  in.concepts["engine/simulation"].insert("run/output");             // the engine reaching for a file format
  in.concepts["render/recording"].insert("sweep/job");               // one peer into another
  in.concepts["tube/tube"].insert("base/geometry");                  // down: allowed
  in.concepts["scratch"];                                            // a flat file in src/
  EXPECT_EQ(layering_breaches(in), (std::vector<std::string>{"engine/simulation -> run/output",
                                                             "render/recording -> sweep/job", "scratch is in no layer's folder"}));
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
  const std::set<std::string> allowed = {"engine/physics.cpp", "engine/contact_recorder.hpp",
                                         "engine/contact_recorder.cpp", "engine/box2d_timer.cpp"};
  const Includes in = read_includes();
  for (const auto& [file, headers] : in.system)
    for (const std::string& h : headers)
      if (h.rfind("box2d/", 0) == 0) EXPECT_TRUE(allowed.count(file)) << file << " includes <" << h << ">";
  for (const auto& [c, deps] : in.concepts)
    if (deps.count("engine/contact_recorder"))
      EXPECT_TRUE(c == "engine/physics") << c << " includes contact_recorder.hpp, which carries Box2D's types";
}


// Tests mirror the sources (tests/CMakeLists.txt): tests/F/X_test.cpp tests src/F/X, whole runs, which no one
// source owns, are in tests/scenarios/, and only this file, the tree's own test, is at the top. A test whose
// source moved or was renamed, or a flat test file, is found here.
std::vector<std::string> unmirrored_tests(const std::filesystem::path& tests, const std::filesystem::path& src) {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(tests)) {
    const std::string name = entry.path().filename().string();
    const std::string suffix = "_test.cpp";
    if (!entry.is_regular_file() || name.size() <= suffix.size() ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::filesystem::path rel = std::filesystem::relative(entry.path(), tests);
    const std::string top = rel.begin()->string();
    if (rel == "architecture_test.cpp" || top == "scenarios") continue;  // the tree's test, and whole runs
    const std::filesystem::path concept_path = src / rel.parent_path() / name.substr(0, name.size() - suffix.size());
    if (!std::filesystem::exists(concept_path.string() + ".cpp") &&
        !std::filesystem::exists(concept_path.string() + ".hpp"))
      out.push_back(rel.string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Architecture, EveryTestFileMirrorsASourceFile) {
  EXPECT_EQ(unmirrored_tests(test::source_path("tests"), test::source_path("src")), std::vector<std::string>{});
}

// Every test file is built: named in tests/CMakeLists.txt, so none is left out of the executables.
TEST(Architecture, EveryTestFileIsBuilt) {
  const std::string cmake = test::read_file(test::source_path("tests/CMakeLists.txt"));
  for (const auto& entry : std::filesystem::recursive_directory_iterator(test::source_path("tests"))) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 9 || name.compare(name.size() - 9, 9, "_test.cpp") != 0) continue;
    const std::string rel = std::filesystem::relative(entry.path(), test::source_path("tests")).string();
    const std::regex listed("(^|[ (\\n])" + std::regex_replace(rel, std::regex("[.]"), "[.]") + "([ )\\n]|$)");
    EXPECT_TRUE(std::regex_search(cmake, listed)) << rel << " is not in tests/CMakeLists.txt";
  }
}

// tests/python/test_X.py tests the package's python/tubeswarm/X.py, or the module's src/python/X.cpp, or (X =
// examples) docs/examples/: the Python tests mirror their sources as the C++ ones do.
std::vector<std::string> unmirrored_python_tests(const std::filesystem::path& root) {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(root / "tests/python")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("test_", 0) != 0 || entry.path().extension() != ".py") continue;
    const std::string x = name.substr(5, name.size() - 8);
    if (!std::filesystem::exists(root / "python/tubeswarm" / (x + ".py")) &&
        !std::filesystem::exists(root / "src/python" / (x + ".cpp")) && !(x == "examples" && std::filesystem::is_directory(root / "docs/examples")))
      out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Architecture, EveryPythonTestMirrorsASourceFile) {
  EXPECT_EQ(unmirrored_python_tests(test::source_path("")), std::vector<std::string>{});
  const std::filesystem::path root = test::temp_dir("python_mirror");
  std::filesystem::create_directories(root / "tests/python");
  std::filesystem::create_directories(root / "python/tubeswarm");
  std::filesystem::create_directories(root / "src/python");
  test::write_file((root / "python/tubeswarm/runs.py").string(), "");
  test::write_file((root / "src/python/simulation.cpp").string(), "");
  for (const char* t : {"test_runs.py", "test_simulation.py", "test_gone.py", "test_examples.py", "conftest.py"})
    test::write_file((root / "tests/python" / t).string(), "");
  EXPECT_EQ(unmirrored_python_tests(root), (std::vector<std::string>{"test_examples.py", "test_gone.py"}));
}

TEST(Architecture, TheMirrorCheckFindsATestWithoutItsSource) {
  const std::filesystem::path root = test::temp_dir("mirror");
  std::filesystem::create_directories(root / "tests/engine");
  std::filesystem::create_directories(root / "tests/scenarios");
  std::filesystem::create_directories(root / "src/engine");
  test::write_file((root / "src/engine/density.hpp").string(), "");
  for (const char* t : {"engine/density_test.cpp", "engine/gone_test.cpp", "scenarios/paper_test.cpp", "a_test.cpp"})
    test::write_file((root / "tests" / t).string(), "");
  EXPECT_EQ(unmirrored_tests(root / "tests", root / "src"), (std::vector<std::string>{"a_test.cpp", "engine/gone_test.cpp"}));
}

}  // namespace
}  // namespace tubeswarm
