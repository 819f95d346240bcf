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

// Every dataset: its shape, its unit, and its values against what the run wrote beside it (contacts.csv,
// violations.csv, metrics.csv) or against the model (u123 = u1 + u2 + u3 within v_max; lambda within the
// widths; the tube's walls at +-r_u, r_d along the curve's normal).
constexpr const char* kComplete = R"PY(
import csv, sys
import h5py, numpy as np
run = sys.argv[1]
contacts = list(csv.DictReader(open(run + "/contacts.csv")))
violations = list(csv.DictReader(open(run + "/violations.csv")))
with h5py.File(run + "/trajectories.h5") as f:
    rows, n = f["positions"].shape[:2]
    per_robot = {"l": "m", "lambda": "m", "rho_hat": "1/m^2", "rho_d": "1/m^2", "filter_change": "m/s",
                 "filtered": None, "breaching": None, "stalled": None, "headings": "rad", "in_tube": None, "exited": None}
    pairs = {"positions": "m", "centres": "m", "velocities": "m/s", "u1": "m/s", "u2": "m/s", "u3": "m/s", "u4": "m/s"}
    for name, unit in per_robot.items():
        assert f[name].shape == (rows, n), name
        assert unit is None or f[name].attrs["unit"] == unit, (name, f[name].attrs["unit"])
        assert f[name].compression == "gzip" and f[name].chunks[0] == 64, name
    for name, unit in pairs.items():
        assert f[name].shape == (rows, n, 2) and f[name].attrs["unit"] == unit, name
    for name in f["tube"]:
        assert "unit" in f["tube"][name].attrs, name
    for name in ("contacts", "violations"):
        assert "units" in f[name].attrs, name
    # The tables are the CSV files, row for row.
    c = f["contacts"][()]
    assert len(c) == len(contacts) > 0, (len(c), len(contacts))
    assert [float(r["t"]) for r in contacts] == list(c["t"])
    assert [int(r["robot"]) for r in contacts] == list(c["robot"])
    assert [1 if r["event"] == "begin" else 0 for r in contacts] == list(c["begin"])
    assert [1 if r["kind"] == "robot_wall" else 0 for r in contacts] == list(c["wall"])
    v = f["violations"][()]
    assert len(v) == len(violations) > 0, (len(v), len(violations))
    key = lambda kind, a, s: (int(kind), int(a), int(s))
    kinds = {"robot_robot": 0, "section_wall": 1, "wall": 2}
    assert sorted(key(kinds[r["kind"]], r["robot"], r["start_step"]) for r in violations) == \
        sorted(key(e["kind"], e["robot"], e["start_step"]) for e in v)
    # The controller's terms and the robots' coordinates.
    inside = f["in_tube"][()].astype(bool)
    u = f["u1"][()] + f["u2"][()] + f["u3"][()]
    # With no filter the command is the flow-adaptive law itself: v_i = sat(u1 + u2 + u3 + u4, v_max).
    law = u + f["u4"][()]
    speed = np.linalg.norm(law, axis=2, keepdims=True)
    v_max = f.attrs["v_max"]
    law = np.where(speed > v_max, v_max * law / np.where(speed > 0, speed, 1), law)
    assert np.allclose(f["velocities"][()][1:][inside[1:]], law[1:][inside[1:]], rtol=1e-12, atol=1e-12)
    assert np.abs(f["u4"][()][1:][inside[1:]]).max() > 0, "the density term acts"
    widest = max(f["tube/r_u"][()].max(), f["tube/r_d"][()].max())
    assert np.isfinite(u[inside]).all() and np.abs(f["lambda"][()][inside]).max() <= widest
    l = f["l"][()]
    assert (l[inside] >= 0).all() and (l[inside] <= f["tube"].attrs["length"] + 1e-9).all()
    # The KDE runs in the step: the row at t = 0 has none yet.
    assert (f["rho_d"][()][1:][inside[1:]] > 0).all() and (f["rho_hat"][()][1:][inside[1:]] > 0).all()
    assert f["breaching"][()].any() or f["stalled"][()].any() or len(v) > 0
    # The tube: the upper wall is C(l) + r_u(l) n(l), n the tangent turned left.
    t = f["tube/tangent"][()]
    normal = np.stack([-t[:, 1], t[:, 0]], axis=1)
    upper = f["tube/curve"][()] + f["tube/r_u"][()][:, None] * normal
    walls = f["tube/upper_wall"][()]
    a, b, p = walls[None, :-1], walls[None, 1:], upper[::50, None, :]  # each sample against each wall edge
    s = np.clip(((p - a) * (b - a)).sum(-1) / ((b - a) ** 2).sum(-1), 0, 1)[..., None]
    nearest = np.linalg.norm(p - (a + s * (b - a)), axis=2).min(axis=1)
    assert nearest.max() < 1e-3, nearest.max()
    assert f["tube/narrow_sections"].shape[1] == 4
print("ok")
)PY";

TEST(TrajectoryFile, HoldsTheTubeTheControllersTermsAndTheEventTables) {
  const fs::path dir = test::temp_dir("trajectory_complete");
  // Weak barriers and no filter in the neck: contacts and envelope intervals to check the tables against.
  const auto r = test::run_tubeswarm("run " + test::source_path("scenes/cosine_neck.yaml") + " -q --duration 20 --out '" +
                                     (dir / "run").string() + "' --set output.trajectories=true --set safety.filter=none "
                                     "--set controller.k2=0.001 --set controller.k3=0.001");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string script = test::write_file(dir / "complete.py", kComplete);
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
