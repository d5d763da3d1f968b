// OMPL 1.5.2 (Debian libompl-dev) control-based planners on cfree's kinodynamic car scene,
// the baseline for cfree's `kino_car` example. argv: planner (rrt | est | sst), time limit in
// seconds (default 10), controls tried per expansion (default 1, OMPL's default; SST samples
// one control per iteration whatever it is). SST runs the whole limit with OMPL's default
// objective (path length over the tree's states in the SE(2) metric): prints the median time
// to the first solution (the intermediate-solution callback) and the median cost at the limit.
// Kinematic car x' = v cos t, y' = v sin t, t' = v tan(phi) / L (L = 0.5), v in [0, 1],
// phi in [-0.6, 0.6]; integrated by ompl::control::ODEBasicSolver (Boost odeint RK4) at a
// step of 0.02; control steps of 0.1 s held 1..10 steps; SE(2) in [0, 10]^2; two walls
// (x in [3, 3.5], y < 6 and x in [6.5, 7], y > 4), checked at every control step; start
// (1, 1, 0), goal: the position (9, 9) within 0.5, any heading (goal bias 0.05 samples it). 20 seeds; prints the median
// time, vertices and the success count.
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/ODESolver.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/SimpleDirectedControlSampler.h>
#include <ompl/control/planners/est/EST.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace oc = ompl::control;

static bool free_at(double x, double y) {
  if (x > 3.0 && x < 3.5 && y < 6.0) return false;
  if (x > 6.5 && x < 7.0 && y > 4.0) return false;
  return true;
}

static void car_ode(const oc::ODESolver::StateType &q, const oc::Control *c, oc::ODESolver::StateType &qdot) {
  const double *u = c->as<oc::RealVectorControlSpace::ControlType>()->values;
  qdot.resize(q.size(), 0);
  qdot[0] = u[0] * std::cos(q[2]);
  qdot[1] = u[0] * std::sin(q[2]);
  qdot[2] = u[0] * std::tan(u[1]) / 0.5;
}

// Sampleable, as cfree's goal region over coordinates is: goal bias draws (9, 9, any heading).
struct PositionGoal : public ob::GoalSampleableRegion {
  explicit PositionGoal(const ob::SpaceInformationPtr &si) : ob::GoalSampleableRegion(si) { setThreshold(0.5); }
  void sampleGoal(ob::State *st) const override {
    auto *s = st->as<ob::SE2StateSpace::StateType>();
    s->setXY(9.0, 9.0);
    s->setYaw(rng_.uniformReal(-M_PI, M_PI));
  }
  unsigned int maxSampleCount() const override { return 1000000; }
  // Records when a state is first found in the goal (ms after t0).
  bool isSatisfied(const ob::State *st, double *distance) const override {
    bool in = ob::GoalRegion::isSatisfied(st, distance);
    if (in && first < 0.0)
      first = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return in;
  }
  bool isSatisfied(const ob::State *st) const override { return isSatisfied(st, nullptr); }
  std::chrono::steady_clock::time_point t0;
  mutable double first = -1.0;
  double distanceGoal(const ob::State *st) const override {
    auto *s = st->as<ob::SE2StateSpace::StateType>();
    return std::hypot(s->getX() - 9.0, s->getY() - 9.0);
  }
  mutable ompl::RNG rng_;
};

int main(int argc, char **argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  std::string name = argc > 1 ? argv[1] : "rrt";
  double limit = argc > 2 ? std::atof(argv[2]) : 10.0;
  unsigned k = argc > 3 ? std::atoi(argv[3]) : 1;
  std::vector<double> ms, verts, firsts, lengths, durations;
  int solved = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    ompl::RNG::setSeed(seed);
    auto space = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds b(2);
    b.setLow(0.0);
    b.setHigh(10.0);
    space->setBounds(b);
    auto cspace = std::make_shared<oc::RealVectorControlSpace>(space, 2);
    ob::RealVectorBounds cb(2);
    cb.setLow(0, 0.0);
    cb.setHigh(0, 1.0);
    cb.setLow(1, -0.6);
    cb.setHigh(1, 0.6);
    cspace->setBounds(cb);
    oc::SimpleSetup ss(cspace);
    auto si = ss.getSpaceInformation();
    ss.setStateValidityChecker([si](const ob::State *st) {
      auto *s = st->as<ob::SE2StateSpace::StateType>();
      return si->satisfiesBounds(st) && free_at(s->getX(), s->getY());
    });
    auto solver = std::make_shared<oc::ODEBasicSolver<>>(si, &car_ode, 0.02);
    ss.setStatePropagator(oc::ODESolver::getStatePropagator(solver, [](const ob::State *, const oc::Control *,
                                                                        double, ob::State *result) {
      // Wrap the heading, as cfree's systems do after each step.
      auto *s = result->as<ob::SE2StateSpace::StateType>();
      ob::SO2StateSpace so2;
      so2.enforceBounds(s->as<ob::SO2StateSpace::StateType>(1));
    }));
    si->setPropagationStepSize(0.1);
    si->setMinMaxControlDuration(1, 10);
    si->setDirectedControlSamplerAllocator(
        [k](const oc::SpaceInformation *s) { return std::make_shared<oc::SimpleDirectedControlSampler>(s, k); });
    ob::ScopedState<ob::SE2StateSpace> start(space);
    start->setXY(1.0, 1.0);
    start->setYaw(0.0);
    ss.addStartState(start);
    auto goal = std::make_shared<PositionGoal>(si);
    ss.setGoal(goal);
    if (name == "est") {
      auto est = std::make_shared<oc::EST>(si);
      ss.setPlanner(est);
    } else if (name == "sst") {
      ss.setPlanner(std::make_shared<oc::SST>(si));
    } else {
      ss.setPlanner(std::make_shared<oc::RRT>(si));
    }
    ss.setup();
    auto t0 = std::chrono::steady_clock::now();
    // The time of the first solution: 1.5.2's SST calls no intermediate-solution callback and
    // has no best-cost property, but the first state it finds in the goal is its first solution.
    goal->t0 = t0;
    goal->first = -1.0;
    auto res = ss.solve(limit);
    double first = goal->first >= 0.0 ? goal->first : limit * 1e3;
    double dt = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    bool exact = res == ob::PlannerStatus::EXACT_SOLUTION;
    if (exact) solved++;
    double length = INFINITY, duration = INFINITY;
    if (exact) {
      auto &path = ss.getSolutionPath();
      length = 0.0;
      for (std::size_t i = 1; i < path.getStateCount(); ++i) length += si->distance(path.getState(i - 1), path.getState(i));
      duration = 0.0;
      for (double d : path.getControlDurations()) duration += d;
    }
    firsts.push_back(first);
    lengths.push_back(length);
    durations.push_back(duration);
    ob::PlannerData pd(si);
    ss.getPlannerData(pd);
    ms.push_back(dt);
    verts.push_back(pd.numVertices());
  }
  std::sort(ms.begin(), ms.end());
  std::sort(verts.begin(), verts.end());
  if (name == "sst") {
    for (auto *v : {&firsts, &lengths, &durations}) std::sort(v->begin(), v->end());
    std::printf("OMPL 1.5.2 control sst (k=%u), car scene, 20 seeds, %g s each: median first solution %.2f ms, "
                "median cost at %g s: length %.3f, duration %.2f s, %.0f vertices (%d/20 solved)\n",
                k, limit, firsts[10], limit, lengths[10], durations[10], verts[10], solved);
    return 0;
  }
  std::printf("OMPL 1.5.2 control %s (k=%u), car scene, 20 seeds: median %.2f ms, %.0f vertices (%d/20 solved)\n",
              name.c_str(), k, ms[10], verts[10], solved);
  return 0;
}
