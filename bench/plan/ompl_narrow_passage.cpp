// OMPL 1.5.2 (Debian libompl-dev) planners on the lecture's narrow-passage scene, the
// baseline for cfree's `narrow_passage` example (argv[1]: rrtconnect, rrt, est, prm,
// lazyprm, rrtstar, prmstar, kpiece, bitrrt, lbkpiece, fmt, bitstar, informedrrtstar; argv[2]: time limit in seconds, default 10 — the optimal
// planners use all of it): SE(2) in [0, 1]^2, square robot of side 0.1,
// wall x in [0.45, 0.55] with a gap of 0.11 centred at y = 0.8, robot kept inside the unit
// square, validation resolution 1% of the extent, SEEDS (20) seeds. The validity checker is an exact
// 2D separating-axis test of the rotated square against the axis-aligned wall boxes, native
// C++ (the baseline setup). Prints the median time, vertices and checks.
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct Box { double x0, y0, x1, y1; };
// The narrow passage's walls; BOXES="x0,y0,x1,y1;..." (with HALF, START, GOAL: "x,y,yaw")
// replaces them with another SE(2) scene's boxes in the unit square (bench/plan/scene_env.py
// writes them from a scene file).
static std::vector<Box> walls = {{0.45, 0.0, 0.55, 0.745}, {0.45, 0.855, 0.55, 1.0}};
static double half_side = 0.05;
static double start_q[3] = {0.1, 0.5, 0.0}, goal_q[3] = {0.9, 0.5, 0.0};

static void read_scene() {
  if (const char *b = std::getenv("BOXES")) {
    walls.clear();
    std::string s(b);
    std::size_t at = 0;
    while (at < s.size()) {
      std::size_t end = s.find(';', at);
      if (end == std::string::npos) end = s.size();
      Box x;
      if (std::sscanf(s.substr(at, end - at).c_str(), "%lf,%lf,%lf,%lf", &x.x0, &x.y0, &x.x1, &x.y1) == 4)
        walls.push_back(x);
      at = end + 1;
    }
  }
  if (const char *h = std::getenv("HALF")) half_side = std::atof(h);
  if (const char *q = std::getenv("START")) std::sscanf(q, "%lf,%lf,%lf", &start_q[0], &start_q[1], &start_q[2]);
  if (const char *q = std::getenv("GOAL")) std::sscanf(q, "%lf,%lf,%lf", &goal_q[0], &goal_q[1], &goal_q[2]);
}

// Square of half side h at (x, y) rotated by t against an axis-aligned box: SAT on 4 axes.
static bool square_hits_box(double x, double y, double t, double h, const Box &b) {
  double c = std::cos(t), s = std::sin(t);
  double ex = h * (std::fabs(c) + std::fabs(s));  // the square's extent on the world axes
  double bx = (b.x0 + b.x1) / 2, by = (b.y0 + b.y1) / 2, hx = (b.x1 - b.x0) / 2, hy = (b.y1 - b.y0) / 2;
  double dx = bx - x, dy = by - y;
  if (std::fabs(dx) > hx + ex || std::fabs(dy) > hy + ex) return false;
  // The square's own axes.
  double ax[2][2] = {{c, s}, {-s, c}};
  for (auto &a : ax) {
    double rb = hx * std::fabs(a[0]) + hy * std::fabs(a[1]);
    if (std::fabs(dx * a[0] + dy * a[1]) > h + rb) return false;
  }
  return true;
}

static ob::PlannerPtr make(const std::string &name, const ob::SpaceInformationPtr &si) {
  if (name == "rrt") return std::make_shared<og::RRT>(si);
  if (name == "est") return std::make_shared<og::EST>(si);
  if (name == "prm") return std::make_shared<og::PRM>(si);
  if (name == "lazyprm") return std::make_shared<og::LazyPRM>(si);
  if (name == "rrtstar") return std::make_shared<og::RRTstar>(si);
  if (name == "prmstar") return std::make_shared<og::PRMstar>(si);
  if (name == "kpiece") return std::make_shared<og::KPIECE1>(si);
  if (name == "bitrrt") return std::make_shared<og::BiTRRT>(si);
  if (name == "lbkpiece") return std::make_shared<og::LBKPIECE1>(si);
  if (name == "fmt") return std::make_shared<og::FMT>(si);
  if (name == "bitstar") return std::make_shared<og::BITstar>(si);
  if (name == "informedrrtstar") return std::make_shared<og::InformedRRTstar>(si);
  return std::make_shared<og::RRTConnect>(si);
}

int main(int argc, char **argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  read_scene();
  std::string name = argc > 1 ? argv[1] : "rrtconnect";
  double limit = argc > 2 ? std::atof(argv[2]) : 10.0;
  int reps = argc > 3 ? std::max(1, std::atoi(argv[3])) : 1;  // each seed's fastest of `reps` runs
  // SEEDS (default 20): the iteration counts are heavy-tailed, so a 20-seed median moves a lot.
  const char *env = std::getenv("SEEDS");
  unsigned seeds = env ? std::max(1, std::atoi(env)) : 20;
  // SEED0 (0): seeds SEED0 + 1 .. SEED0 + SEEDS; TIMES=FILE appends each seed's time in ms.
  const char *env0 = std::getenv("SEED0");
  unsigned seed0 = env0 ? std::max(0, std::atoi(env0)) : 0;
  const char *times_path = std::getenv("TIMES");
  // PATHS=FILE appends each solved seed's path, a line each ("x,y,yaw x,y,yaw ..."), for
  // bench/plan/penetrations.py; SIMPLIFY=1 runs OMPL's simplifySolution first (not timed).
  const char *paths_path = std::getenv("PATHS");
  FILE *paths = paths_path ? std::fopen(paths_path, "a") : nullptr;
  bool simplify = std::getenv("SIMPLIFY") && std::string(std::getenv("SIMPLIFY")) == "1";
  FILE *times = times_path ? std::fopen(times_path, "a") : nullptr;
  if (times_path && !times) {
    std::fprintf(stderr, "TIMES: cannot open %s\n", times_path);
    return 2;
  }
  std::vector<double> ms, verts, lens;
  int solved = 0;
  for (unsigned seed = seed0 + 1; seed <= seed0 + seeds; ++seed) {
   double best = 1e300;
   for (int rep = 0; rep < reps; ++rep) {
    ompl::RNG::setSeed(seed);
    auto space = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0.0);
    bounds.setHigh(1.0);
    space->setBounds(bounds);
    og::SimpleSetup ss(space);
    ss.setStateValidityChecker([](const ob::State *st) {
      auto *s = st->as<ob::SE2StateSpace::StateType>();
      double x = s->getX(), y = s->getY(), t = s->getYaw(), h = half_side;
      double e = h * (std::fabs(std::cos(t)) + std::fabs(std::sin(t)));
      if (x - e < 0 || x + e > 1 || y - e < 0 || y + e > 1) return false;  // inside the square
      for (auto &b : walls)
        if (square_hits_box(x, y, t, h, b)) return false;
      return true;
    });
    ss.getSpaceInformation()->setStateValidityCheckingResolution(0.01);
    ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
    start->setXY(start_q[0], start_q[1]);
    start->setYaw(start_q[2]);
    goal->setXY(goal_q[0], goal_q[1]);
    goal->setYaw(goal_q[2]);
    ss.setStartAndGoalStates(start, goal);
    if (name == "bitrrt")  // cfree's BiTRRT is OMPL's under the path-length objective
      ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(ss.getSpaceInformation()));
    ss.setPlanner(make(name, ss.getSpaceInformation()));
    ss.setup();
    auto t0 = std::chrono::steady_clock::now();
    auto res = ss.solve(limit);
    double dt = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (res == ob::PlannerStatus::EXACT_SOLUTION) {
      solved++;
      lens.push_back(ss.getSolutionPath().length());
    }
    best = std::min(best, dt);
    if (rep + 1 == reps && paths && res == ob::PlannerStatus::EXACT_SOLUTION) {
      if (simplify) ss.simplifySolution();
      auto &path = ss.getSolutionPath();
      for (std::size_t i = 0; i < path.getStateCount(); ++i) {
        auto *s = path.getState(i)->as<ob::SE2StateSpace::StateType>();
        std::fprintf(paths, "%s%.17g,%.17g,%.17g", i ? " " : "", s->getX(), s->getY(), s->getYaw());
      }
      std::fprintf(paths, "\n");
    }
    if (rep + 1 < reps) {
      if (res == ob::PlannerStatus::EXACT_SOLUTION) {
        solved--;
        lens.pop_back();
      }
      continue;
    }
    ob::PlannerData pd(ss.getSpaceInformation());
    ss.getPlannerData(pd);
    ms.push_back(best);
    if (times) std::fprintf(times, "%.6f\n", best);
    verts.push_back(pd.numVertices());
   }
  }
  if (times) std::fclose(times);
  if (paths) std::fclose(paths);
  std::sort(ms.begin(), ms.end());
  std::sort(verts.begin(), verts.end());
  std::sort(lens.begin(), lens.end());
  std::printf("OMPL 1.5.2 %s, %s, %u seeds: median %.2f ms, %.0f vertices, length %.3f (%d/%u solved)\n",
              name.c_str(), std::getenv("BOXES") ? "scene" : "narrow passage", seeds, ms[seeds / 2], verts[seeds / 2], lens.empty() ? 0.0 : lens[lens.size() / 2],
              solved, seeds);
  return 0;
}
