// trajectories.h5, read back by h5py (Debian's python3-h5py), as a user's script would.
#include <filesystem>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

// Python that checks the file against the run's metrics.csv and summary.json; prints "ok" or what failed.
constexpr const char* kCheck = R"PY(
import csv, json, sys
import h5py, numpy as np
run = sys.argv[1]
rows = list(csv.DictReader(open(run + "/metrics.csv")))
summary = json.load(open(run + "/summary.json"))
with h5py.File(run + "/trajectories.h5") as f:
    t, pos, cen, vel, head = f["t"][:], f["positions"][:], f["centres"][:], f["velocities"][:], f["headings"][:]
    in_tube, exited = f["in_tube"][:], f["exited"][:]
    n = summary["robots"]
    assert pos.shape == (len(rows), n, 2) and cen.shape == pos.shape and vel.shape == pos.shape, pos.shape
    assert head.shape == (len(rows), n) and in_tube.shape == head.shape and exited.shape == head.shape
    assert np.allclose(t, [float(r["t"]) for r in rows], rtol=0, atol=1e-12), "t is metrics.csv's t"
    assert (in_tube.sum(axis=1) == [int(r["in_tube"]) for r in rows]).all(), "in_tube counts"
    assert (exited.sum(axis=1) == [int(r["exited"]) for r in rows]).all(), "exited counts"
    assert exited[-1].sum() == summary["exited"]
    assert not (in_tube.astype(bool) & exited.astype(bool)).any(), "a robot is in the tube or has left"
    assert f.attrs["controller"] == summary["controller"] and f.attrs["seed"] == summary["seed"]
    assert f.attrs["model"] == summary["model"]["name"] and f.attrs["completed"] == 1
    assert "tube:" in f.attrs["scene"] and f.attrs["tubeswarm_version"].startswith("tubeswarm ")
    assert f["positions"].attrs["unit"] == "m"
    if f.attrs["model"] == "unicycle":
        d = np.linalg.norm(pos - cen, axis=2)
        assert np.allclose(d, 0.05, atol=1e-9), "the controlled point is 0.05 m ahead of the centre"
        ahead = cen + 0.05 * np.stack([np.cos(head), np.sin(head)], axis=2)
        assert np.allclose(ahead, pos, atol=1e-9), "along the heading"
    else:
        assert (pos == cen).all() and (head == 0).all()
    step = np.diff(pos[:, 0, :], axis=0)
    assert np.linalg.norm(step, axis=1).max() <= summary["dt"] * f.attrs["every"] * 3.0 + 1e-9, "moves at most v_max"
print("ok")
)PY";

std::string check(const fs::path& run, const fs::path& dir) {
  const std::string script = test::write_file(dir / "check.py", kCheck);
  return test::run_shell("/usr/bin/python3 '" + script + "' '" + run.string() + "' 2>&1").output;
}

TEST(TrajectoryFile, HoldsEveryRobotAtEveryOutputStepAsMetricsCsvDoes) {
  const fs::path dir = test::temp_dir("trajectories");
  for (const char* scene : {"scenes/paper_narrow.yaml", "scenes/robotarium_annular.yaml"}) {
    const fs::path out = dir / fs::path(scene).stem();
    const auto r = test::run_tubeswarm("run " + test::source_path(scene) + " -q --out '" + out.string() +
                                       "' --set output.trajectories=true --duration 30");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(check(out, dir), "ok\n") << scene;
    for (const auto& entry : fs::directory_iterator(out))
      EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
  fs::remove_all(dir);
}

// The velocities by value: with a row every step, each robot in the tube at both ends of a step moved by
// dt x the velocity the file gives for that step (single integrators, no noise; Box2D keeps positions in
// floats, so to 1e-5 m), and never faster than v_max.
constexpr const char* kVelocities = R"PY(
import sys
import h5py, numpy as np
with h5py.File(sys.argv[1] + "/trajectories.h5") as f:
    t, pos, vel, in_tube = f["t"][:], f["positions"][:], f["velocities"][:], f["in_tube"][:].astype(bool)
both = in_tube[1:] & in_tube[:-1]
dt = np.diff(t)[:, None, None]
moved = (pos[1:] - pos[:-1]) - dt * vel[1:]
assert both.sum() > 1000, both.sum()
assert np.abs(moved[both]).max() < 1e-5, np.abs(moved[both]).max()
assert np.linalg.norm(vel[1:][both], axis=1).max() <= 3.0 + 1e-12
assert np.linalg.norm(vel[1:][both], axis=1).max() > 1.0, "the robots move"
print("ok")
)PY";

TEST(TrajectoryFile, EachStepMovesARobotByDtTimesItsVelocity) {
  const fs::path dir = test::temp_dir("trajectory_velocities");
  const auto r = test::run_tubeswarm("run " + test::source_path("scenes/paper_narrow.yaml") + " -q --duration 5 --out '" +
                                     (dir / "run").string() + "' --set output.trajectories=true --set output.every=1");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string script = test::write_file(dir / "velocities.py", kVelocities);
  EXPECT_EQ(test::run_shell("/usr/bin/python3 '" + script + "' '" + (dir / "run").string() + "' 2>&1").output, "ok\n");
  fs::remove_all(dir);
}

TEST(TrajectoryFile, IsWrittenOnlyWhenAskedFor) {
  const fs::path dir = test::temp_dir("no_trajectories");
  const auto r = test::run_tubeswarm("run " + test::source_path("scenes/paper_narrow.yaml") + " -q --duration 1 --out '" +
                                     (dir / "run").string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir / "run" / "trajectories.h5"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
