// The command line as a user meets it: bad scenes get file:line:col, the field and exit status 2.
#include <algorithm>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

constexpr const char* kGood = R"(tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: 2
robots:
  placement:
    - positions: [[2, 0], [4, 0]]
)";

// The rows of a tab-separated file under tests/bad_scenes, comments left out.
std::vector<std::vector<std::string>> table(const std::string& name) {
  std::istringstream in(test::read_file(test::source_path("tests/bad_scenes/" + name)));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, '\t');) cells.push_back(cell);
    cells.resize(4);
    rows.push_back(cells);
  }
  return rows;
}

// Runs tubeswarm from the repository root, as docs/reliability.md shows it.
test::CommandResult run_at_root(const std::string& args) {
  return test::run_tubeswarm_in(test::source_path(""), args);
}

struct BadScene {
  std::string name, where, field, says;
};

std::vector<BadScene> bad_scenes() {
  std::vector<BadScene> out;
  for (const auto& r : table("expected.tsv")) out.push_back({r[0], r[1], r[2], r[3]});
  return out;
}

void PrintTo(const BadScene& bad, std::ostream* os) { *os << bad.name; }

class BadSceneTest : public ::testing::TestWithParam<BadScene> {};

// Each scene in tests/bad_scenes is refused with file:line:col, the field and exit status 2; run refuses it
// the same way and leaves no output folder behind.
TEST_P(BadSceneTest, IsRefusedWithPositionFieldAndExitStatusTwo) {
  const BadScene& bad = GetParam();
  const std::string file = "tests/bad_scenes/" + bad.name + ".yaml";
  const test::CommandResult r = run_at_root("validate " + file);
  EXPECT_EQ(r.status, 2) << r.output;
  std::string prefix = "tubeswarm: " + file + ":" + bad.where + ": ";
  if (!bad.field.empty()) prefix += bad.field + ": ";
  EXPECT_EQ(r.output.rfind(prefix, 0), 0u) << "expected it to start with\n  " << prefix << "\ngot\n  " << r.output;
  EXPECT_NE(r.output.find(bad.says), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
  const fs::path dir = test::temp_dir(bad.name);
  const test::CommandResult run = run_at_root("run " + file + " --out " + (dir / "out").string());
  EXPECT_EQ(run.status, 2);
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Cli, BadSceneTest, ::testing::ValuesIn(bad_scenes()),
                         [](const auto& info) { return info.param.name; });

TEST(Cli, BadCommandLinesAreRefusedWithExitStatusTwo) {
  for (const auto& row : table("commands.tsv")) {
    const test::CommandResult r = run_at_root(row[1]);
    EXPECT_EQ(std::to_string(r.status), row[2]) << row[0] << ": " << r.output;
    EXPECT_NE(r.output.find(row[3]), std::string::npos) << row[0] << ": " << r.output;
  }
}

// docs/reliability.md shows, for every bad input above, exactly what the user sees.
TEST(Cli, ReliabilityDocShowsWhatEachBadInputPrints) {
  const std::string doc = test::read_file(test::source_path("docs/reliability.md"));
  auto first_line = [](const std::string& s) { return s.substr(0, s.find('\n')); };
  auto escaped = [](std::string s) {  // as a Markdown table cell shows it
    for (size_t k = 0; (k = s.find('|', k)) != std::string::npos; k += 2) s.replace(k, 1, "\\|");
    return s;
  };
  for (const BadScene& bad : bad_scenes()) {
    const std::string line = first_line(run_at_root("validate tests/bad_scenes/" + bad.name + ".yaml").output);
    EXPECT_NE(doc.find(escaped(line)), std::string::npos) << "docs/reliability.md lacks: " << line;
  }
  for (const auto& row : table("commands.tsv")) {
    const std::string line = first_line(run_at_root(row[1]).output);
    EXPECT_NE(doc.find(escaped(line)), std::string::npos) << "docs/reliability.md lacks: " << line;
  }
}

TEST(Cli, BadSetValueNamesTheCommandLine) {
  const fs::path dir = test::temp_dir("set");
  const std::string file = test::write_file(dir / "scene.yaml", kGood);
  const test::CommandResult r = test::run_tubeswarm("validate " + file + " --set controller.k1=abc");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.output.rfind("tubeswarm: command line (--set controller.k1=abc): controller.k1: expected a number", 0), 0u)
      << r.output;
  const test::CommandResult typo = test::run_tubeswarm("validate " + file + " --set controller.kk4=1");
  EXPECT_EQ(typo.status, 2);
  EXPECT_NE(typo.output.find("did you mean 'k4'?"), std::string::npos) << typo.output;
  fs::remove_all(dir);
}

TEST(Cli, HelpAnswersForTheToolAndEachCommand) {
  const test::CommandResult top = test::run_tubeswarm("--help");
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.output.find("run"), std::string::npos);
  EXPECT_NE(top.output.find("validate"), std::string::npos);
  const test::CommandResult run = test::run_tubeswarm("run --help");
  EXPECT_EQ(run.status, 0);
  EXPECT_NE(run.output.find("--controller"), std::string::npos);
  EXPECT_NE(run.output.find("--set"), std::string::npos);
}

TEST(Cli, ValidateDescribesTheTube) {
  const test::CommandResult r = test::run_tubeswarm("validate " + test::source_path("scenes/paper_narrow.yaml"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("length 70.47 m"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("narrow sections (r_s < r_c <= 2 r_s): 2"), std::string::npos);
  EXPECT_NE(r.output.find("robots: 25"), std::string::npos);
  EXPECT_NE(r.output.find("safety: tube keeping section, u4 scaling capped (|u4| <= 0.7 |u123|)"), std::string::npos);
  EXPECT_NE(r.output.find("clearance at d_t = r_s: worst Euclidean / d_t = 0.84"), std::string::npos);
  EXPECT_NE(r.output.find("density: rho_hat summed over every pair (kde_method exact)"), std::string::npos) << r.output;
  const test::CommandResult fast = test::run_tubeswarm("validate " + test::source_path("scenes/paper_narrow.yaml") +
                                                       " --set controller.kde_cutoff=8 --set controller.kde_method=fast");
  EXPECT_NE(fast.output.find("density: rho_hat over the pairs within 8 h, four at a time (kde_method fast; each kernel "
                             "within 4e-13 of exp's"), std::string::npos) << fast.output;
  // The safety filter keeps the Euclidean clearance: no warning of the steep walls while it is on.
  EXPECT_NE(r.output.find("safety filter barrier_certificate (gamma = 0.5 a step"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("warning: a robot held at d_t = r_s"), std::string::npos) << r.output;
  const test::CommandResult off =
      test::run_tubeswarm("validate " + test::source_path("scenes/paper_narrow.yaml") + " --set safety.filter=none");
  EXPECT_NE(off.output.find("no safety filter"), std::string::npos) << off.output;
  EXPECT_NE(off.output.find("warning: a robot held at d_t = r_s"), std::string::npos) << off.output;
}

TEST(Cli, ValidateAndRunWarnOfKnifeEdgeSymmetryAndSuggestJitterWithoutTheFilter) {
  // The safety filter breaks mirrored pairs' symmetry itself (its yield angle): the warning is for runs
  // without it.
  const std::string scene = test::source_path("scenes/cosine_neck.yaml") + " --set safety.filter=none";
  EXPECT_EQ(test::run_tubeswarm("validate " + test::source_path("scenes/cosine_neck.yaml")).output.find("pairs are placed exactly"),
            std::string::npos);
  const test::CommandResult v = test::run_tubeswarm("validate " + scene);
  EXPECT_EQ(v.status, 0) << v.output;
  EXPECT_NE(v.output.find("10 robot pairs are placed exactly symmetric"), std::string::npos) << v.output;
  EXPECT_NE(v.output.find("jitter"), std::string::npos);
  const fs::path dir = test::temp_dir("preflight");
  const test::CommandResult r = test::run_tubeswarm("run " + scene + " --duration 0.1 --out " + dir.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_LT(r.output.find("safety preflight"), r.output.find("exited by")) << "the preflight comes before the run";
  EXPECT_NE(r.output.find("10 robot pairs are placed exactly symmetric"), std::string::npos) << r.output;
  const test::CommandResult q = test::run_tubeswarm("run " + scene + " -q --duration 0.1 --out " + dir.string());
  EXPECT_EQ(q.output, "");
  fs::remove_all(dir);
}

TEST(Cli, RunWritesMetricsAndSummaryAndRefusesAFileAsOutputFolder) {
  const fs::path dir = test::temp_dir("run");
  const std::string file = test::write_file(dir / "scene.yaml", kGood);
  const test::CommandResult r = test::run_tubeswarm("run " + file + " --out " + (dir / "out").string() + " --duration 1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "metrics.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "contacts.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "violations.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "stalls.csv"));
  for (const auto& entry : fs::directory_iterator(dir / "out"))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "left behind: " << entry.path();
  test::write_file(dir / "afile", "x");
  const test::CommandResult bad = test::run_tubeswarm("run " + file + " --out " + (dir / "afile").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("is a file, not a folder"), std::string::npos) << bad.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm

namespace tubeswarm {
namespace {

TEST(Cli, BenchPrintsOneJsonObjectWithStageTimesBox2DAloneAndMemory) {
  const test::CommandResult r =
      test::run_tubeswarm("bench " + test::source_path("scenes/paper_narrow.yaml") + " --steps 50 --threads 1 --robots 20");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* key : {"\"robots\":20", "\"steps\":50", "\"threads\":1", "\"wall_seconds\":", "\"robot_steps_per_second\":",
                          "\"stage_seconds\":{\"projection\":", "\"density\":", "\"control\":", "\"physics\":",
                          "\"contacts\":", "\"metrics\":", "\"box2d_only_seconds\":", "\"peak_rss_bytes\":"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1);  // one line
  EXPECT_EQ(test::run_tubeswarm("bench " + test::source_path("scenes/paper_narrow.yaml") + " --robots 26").status, 2);
}

TEST(Cli, BenchRepeatsAndGivesTheMedianMinimumAndMaximum) {
  const test::CommandResult r = test::run_tubeswarm("bench " + test::source_path("scenes/paper_narrow.yaml") +
                                                    " --steps 20 --threads 1 --repeat 5");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["repeats"], 5);
  for (const char* figure : {"wall_seconds", "box2d_only_seconds", "step_over_box2d"}) {
    const nlohmann::json& s = j["spread"][figure];
    EXPECT_GT(s["min"].get<double>(), 0.0) << figure;
    EXPECT_LE(s["min"].get<double>(), s["median"].get<double>()) << figure;
    EXPECT_LE(s["median"].get<double>(), s["max"].get<double>()) << figure;
  }
  // With an odd count the median is one of the runs: the run reported in full.
  EXPECT_EQ(j["wall_seconds"].get<double>(), j["spread"]["wall_seconds"]["median"].get<double>());
  for (const char* bad : {"0", "101", "2.5", "x"}) {
    const auto refused = test::run_tubeswarm("bench " + test::source_path("scenes/paper_narrow.yaml") + " --repeat " + bad);
    EXPECT_EQ(refused.status, 2) << bad;
    EXPECT_NE(refused.output.find("--repeat"), std::string::npos) << refused.output;
  }
}

// The 64 MB cap holds for files that never end: devices, and a pipe that keeps on giving.
TEST(Cli, EndlessFilesAreCutAtTheCap) {
  for (const std::string input : {"/dev/zero", "/dev/urandom"}) {
    const test::CommandResult r = test::run_tubeswarm("validate " + input);
    EXPECT_EQ(r.status, 2) << input;
    EXPECT_NE(r.output.find(input + ": the scene file holds more than the 64 MB a scene file may be"), std::string::npos) << r.output;
  }
  const test::CommandResult r = test::run_shell("yes | " + std::string(TUBESWARM_EXE) + " validate /dev/stdin 2>&1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("/dev/stdin: the scene file holds more than the 64 MB"), std::string::npos) << r.output;
}

// A file name that is not UTF-8 cannot reach summary.json's "source": refused before anything is written.
TEST(Cli, AFileNameThatIsNotUtf8IsRefusedBeforeTheRun) {
  const fs::path dir = test::temp_dir("utf8name");
  test::write_file(dir / "n\xFF" "ame.yaml", kGood);
  const test::CommandResult r = test::run_tubeswarm_in(dir.string(), "run $(printf 'n\\377ame.yaml') --out out");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("command line (scene file n\\xFFame.yaml): the file name is not valid UTF-8"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

// An output folder holding an earlier run's files is reused, and the command says what it replaced.
TEST(Cli, ReusingAnOutputFolderSaysWhatItReplaces) {
  const fs::path dir = test::temp_dir("reuse");
  const std::string run = "run " + test::source_path("scenes/paper_narrow.yaml") + " --duration 1 --out '" + (dir / "out").string() + "'";
  const auto first = test::run_tubeswarm(run);
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_EQ(first.output.find("replacing"), std::string::npos);
  const auto second = test::run_tubeswarm(run);
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("tubeswarm: replacing the earlier outputs in " + (dir / "out").string() +
                               ": contacts.csv, metrics.csv, stalls.csv, summary.json, violations.csv"),
            std::string::npos) << second.output;
  EXPECT_EQ(test::run_tubeswarm(run + " -q").output, "");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
