// Bullet world benchmarks (issue 5 targets: one simulated second of a hold with the Robotiq and a
// primitive object ≤ 20 ms wall, with a YCB mesh object ≤ 50 ms). Each iteration simulates one second
// of an established hold (closed, contacts settled, gravity on); the per-iteration latency counters
// p50_ns, p99_ns and max_ns are wall time per simulated second.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "latency.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/sim/grasp_planner.hpp"
#include "telegrasp/sim/grasping_test.hpp"
#include "telegrasp/sim/hold.hpp"
#include "telegrasp/sim/object_file.hpp"
#include "telegrasp/sim/sim_world.hpp"

namespace telegrasp {
namespace {

const HandModel& robotiq() {
  static const HandModel m = load_hand(std::filesystem::path(TELEGRASP_BENCH_ROBOTS_DIR) / "robotiq_3f" / "actuation.yaml", LoadOptions{});
  return m;
}

// Closes from a_open towards a_close over 1 s (gravity off), settles 0.5 s, turns gravity on (−z) and
// times one simulated second per iteration.
void close_then_time(benchmark::State& state, SimWorld& sim, const Eigen::VectorXd& a_open, const Eigen::VectorXd& a_close) {
  sim.set_gravity(Eigen::Vector3d::Zero());
  const int per_s = static_cast<int>(std::lround(1.0 / sim.options().time_step_s));
  for (int k = 1; k <= per_s; ++k) {
    sim.command(a_open + (a_close - a_open) * (static_cast<double>(k) / per_s));
    sim.step();
  }
  sim.step(per_s / 2);
  sim.set_gravity(Eigen::Vector3d(0.0, 0.0, -9.81));
  Latency lat;
  timed(state, lat, [&] { sim.step(per_s); });
  state.counters["contacts"] = static_cast<double>(sim.contacts().size());
}

void BM_HoldPrimitive(benchmark::State& state) {
  const HandModel& m = robotiq();
  SimWorld sim(m);
  Pose X;
  X.p = Eigen::Vector3d(0.0, 0.115, 0.0);
  sim.add_object(make_cylinder("can", 0.033, 0.10, 0.3), X);
  const Eigen::VectorXd a0 = m.modes[static_cast<size_t>(m.find_mode("basic"))].ready;
  Eigen::VectorXd a = a0;
  for (int i = 0; i < 3; ++i) a[i] = 255;
  close_then_time(state, sim, a0, a);
}
BENCHMARK(BM_HoldPrimitive)->Unit(benchmark::kMillisecond)->Iterations(10);

// The hand alone in free space, one physics step (4 ms): the floor under every hold (motor and joint-limit
// constraint rows, articulated-body dynamics).
void BM_FreeHandStep(benchmark::State& state) {
  const HandModel& m = robotiq();
  SimWorld sim(m);
  sim.command(m.modes[0].ready);
  sim.step(100);
  Latency lat;
  timed(state, lat, [&] { sim.step(1); });
}
BENCHMARK(BM_FreeHandStep)->Unit(benchmark::kMicrosecond);

// The same hold on a YCB mesh (005 tomato soup can, its V-HACD collision mesh as one convex hull),
// from ../shared/reference/objects; skipped when absent.
void BM_HoldMesh(benchmark::State& state) {
  const std::filesystem::path obj =
      std::filesystem::path(TELEGRASP_BENCH_SHARED_DIR) /
      "reference/objects/eleramp_pybullet-object-models/pybullet_object_models/ycb_objects/YcbTomatoSoupCan/collision_vhacd.obj";
  if (!std::filesystem::exists(obj)) {
    state.SkipWithError("../shared/reference/objects is absent");
    return;
  }
  const HandModel& m = robotiq();
  SimObject can;
  can.name = "tomato_soup_can";
  can.mass_kg = 0.349;
  CollisionShape s;
  s.kind = CollisionShape::Kind::kMesh;
  load_mesh_file(obj, Eigen::Vector3d::Ones(), s.vertices_S, s.triangles);
  can.pieces.push_back(s);
  const HoldCase c = make_hold_case(m, "medium_wrap", can);
  SimWorld sim(m);
  sim.reset_hand(c.a_open);
  sim.add_object(c.object, c.X_HO);
  close_then_time(state, sim, c.a_open, c.a_close);
}
BENCHMARK(BM_HoldMesh)->Unit(benchmark::kMillisecond)->Iterations(10);

// Grasp planning per object (issue 5 target: 100 candidates scored and the top 5 validated in Bullet
// within 2 s): a can (primitive) and the YCB mustard bottle (4 convex pieces, skipped without ../shared).
void BM_GraspPlan(benchmark::State& state, bool ycb) {
  const HandModel& m = robotiq();
  SimObject o = make_cylinder("can", 0.033, 0.12, 0.3);
  if (ycb) {
    const std::filesystem::path urdf =
        std::filesystem::path(TELEGRASP_BENCH_SHARED_DIR) /
        "reference/objects/eleramp_pybullet-object-models/pybullet_object_models/ycb_objects/YcbMustardBottle/model.urdf";
    if (!std::filesystem::exists(urdf)) {
      state.SkipWithError("../shared/reference/objects is absent");
      return;
    }
    o = load_object_file(urdf);
  }
  Latency lat;
  double scoring = 0.0, validation = 0.0;
  int found = 0;
  timed(state, lat, [&] {
    const GraspPlan p = plan_grasp(m, o);
    scoring += p.scoring_wall_s, validation += p.validation_wall_s, found += p.found;
  });
  state.counters["scoring_s"] = scoring / static_cast<double>(state.iterations());
  state.counters["validation_s"] = validation / static_cast<double>(state.iterations());
  state.counters["found"] = found;
}
BENCHMARK_CAPTURE(BM_GraspPlan, can, false)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(BM_GraspPlan, ycb_mustard, true)->Unit(benchmark::kMillisecond)->Iterations(5);

// The whole grasping test (issue 5 target: ≤ 90 s on this 2-core machine): 11 objects × 2 hands ×
// power and precision, on 2 threads; YCB models from ../shared when present, primitives otherwise.
void BM_TaxonomyTest(benchmark::State& state) {
  static const HandModel svh =
      load_hand(std::filesystem::path(TELEGRASP_BENCH_ROBOTS_DIR) / "schunk_svh" / "actuation.yaml", LoadOptions{});
  const std::filesystem::path dir = std::filesystem::path(TELEGRASP_BENCH_SHARED_DIR) / "reference/objects";
  const std::vector<TestObject> objects = cutkosky_test_objects(std::filesystem::exists(dir) ? dir : std::filesystem::path());
  Latency lat;
  int held = 0;
  timed(state, lat, [&] {
    const GraspingReport rep = run_grasping_test({&robotiq(), &svh}, objects, 2);
    for (const GraspingResult& r : rep.results) held += r.planned && r.hold.held;
  });
  state.counters["held"] = held / static_cast<double>(state.iterations());
}
BENCHMARK(BM_TaxonomyTest)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace telegrasp

BENCHMARK_MAIN();
