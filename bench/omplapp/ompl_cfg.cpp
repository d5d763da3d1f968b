// OMPL 1.5.2 (Debian libompl-dev) RRT-Connect with FCL (libfcl-dev) on any OMPL.app problem
// file (.cfg), the meshes read with Assimp (libassimp-dev) as OMPL.app reads them: the same
// post-processing flags, the scene graph walked from the root with each node's transform,
// the robot mesh moved so that the mean of its vertices is the origin (z kept for 2D), the
// bounds the `volume` (else the environment's vertex box) grown to hold start and goal, FCL
// BVHModel<OBBRSS> surfaces, `satisfiesBounds && !collide` as the validity check, OMPL's
// default resolution (1% of the extent) and range. A re-implementation of OMPL.app's
// SE2/SE3RigidBodyPlanning setup (OMPL.app itself is not packaged), the baseline for
// bench/omplapp/run.sh.
//
// Usage: ompl_cfg PROBLEM.cfg [TIME_LIMIT=30] [SEEDS=10] [SEED0=0]; POSES=FILE ompl_cfg
// PROBLEM.cfg checks poses instead (bench/omplapp/validity.py).
// Prints one line a seed: "seed <s> solved <0|1> time_ms <t> vertices <n>", then a summary.
// Cost: mesh loading once, then one solve a seed.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcl/fcl.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Model = fcl::BVHModel<fcl::OBBRSSd>;

static std::string trim(const std::string &s) {
  auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

// Boost's parse_config_file, as far as OMPL.app's files need: sections, key = value, '#'.
static std::map<std::string, std::string> read_cfg(const std::string &path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "cannot open %s\n", path.c_str());
    std::exit(2);
  }
  std::map<std::string, std::string> kv;
  std::string line, section;
  while (std::getline(in, line)) {
    auto h = line.find('#');
    if (h != std::string::npos) line = line.substr(0, h);
    line = trim(line);
    if (line.empty()) continue;
    if (line[0] == '[') {
      section = trim(line.substr(1, line.find(']') - 1));
      continue;
    }
    auto e = line.find('=');
    if (e == std::string::npos) continue;
    kv[section + "." + trim(line.substr(0, e))] = trim(line.substr(e + 1));
  }
  return kv;
}

// OMPL.app's scene::extractVertices / extractTriangles.
static void walk(const aiScene *sc, const aiNode *node, aiMatrix4x4 t, std::vector<aiVector3D> &verts,
                 std::vector<aiVector3D> &tris) {
  t *= node->mTransformation;
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    const aiMesh *m = sc->mMeshes[node->mMeshes[i]];
    for (unsigned k = 0; k < m->mNumVertices; ++k) verts.push_back(t * m->mVertices[k]);
    for (unsigned f = 0; f < m->mNumFaces; ++f)
      if (m->mFaces[f].mNumIndices == 3)
        for (int c = 0; c < 3; ++c) tris.push_back(t * m->mVertices[m->mFaces[f].mIndices[c]]);
  }
  for (unsigned n = 0; n < node->mNumChildren; ++n) walk(sc, node->mChildren[n], t, verts, tris);
}

struct Mesh {
  std::vector<aiVector3D> verts, tris;
};

static Mesh load(const std::string &path) {
  Assimp::Importer imp;
  const aiScene *sc = imp.ReadFile(path.c_str(), aiProcess_GenNormals | aiProcess_Triangulate |
                                                     aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                                                     aiProcess_OptimizeGraph);
  if (!sc || !sc->HasMeshes()) {
    std::fprintf(stderr, "cannot read mesh %s: %s\n", path.c_str(), imp.GetErrorString());
    std::exit(2);
  }
  Mesh m;
  walk(sc, sc->mRootNode, aiMatrix4x4(), m.verts, m.tris);
  return m;
}

static std::shared_ptr<Model> model(const std::vector<aiVector3D> &tris, aiVector3D shift) {
  std::vector<fcl::Vector3d> pts;
  std::vector<fcl::Triangle> tr;
  for (auto p : tris) {
    p -= shift;
    pts.emplace_back(p.x, p.y, p.z);
  }
  for (std::size_t i = 0; i < pts.size(); i += 3) tr.emplace_back(i, i + 1, i + 2);
  auto m = std::make_shared<Model>();
  m->beginModel();
  m->addSubModel(pts, tr);
  m->endModel();
  m->computeLocalAABB();
  return m;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PROBLEM.cfg [TIME_LIMIT] [SEEDS] [SEED0]\n", argv[0]);
    return 2;
  }
  std::string cfg = argv[1];
  double limit = argc > 2 ? std::atof(argv[2]) : 30.0;
  int seeds = argc > 3 ? std::atoi(argv[3]) : 10;
  int seed0 = argc > 4 ? std::atoi(argv[4]) : 0;
  auto kv = read_cfg(cfg);
  auto has = [&](const std::string &k) { return kv.count("problem." + k) > 0; };
  auto num = [&](const std::string &k) { return std::stod(kv.at("problem." + k)); };
  if (has("control")) {
    std::fprintf(stderr, "control problems are not benchmarked\n");
    return 2;
  }
  bool is3 = has("start.z") && has("start.axis.x");
  std::string dir = cfg.substr(0, cfg.find_last_of('/') == std::string::npos ? 0 : cfg.find_last_of('/') + 1);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  Mesh robot = load(dir + kv.at("problem.robot")), env = load(dir + kv.at("problem.world"));
  aiVector3D c(0, 0, 0);
  for (auto &v : robot.verts) c += v;
  c /= (float)robot.verts.size();
  if (!is3) c.z = 0;
  auto rmodel = model(robot.tris, c), emodel = model(env.tris, aiVector3D(0, 0, 0));
  // Bounds: the volume if given, else the environment's vertices' box; then start and goal.
  int n = is3 ? 3 : 2;
  const char *ax[] = {"x", "y", "z"};
  ob::RealVectorBounds b(n);
  bool vol = true;
  for (int i = 0; i < n; ++i)
    vol = vol && has(std::string("volume.min.") + ax[i]) && has(std::string("volume.max.") + ax[i]);
  for (int i = 0; i < n; ++i) {
    if (vol) {
      b.low[i] = num(std::string("volume.min.") + ax[i]);
      b.high[i] = num(std::string("volume.max.") + ax[i]);
    } else {
      b.low[i] = 1e300;
      b.high[i] = -1e300;
      for (auto &v : env.verts) {
        b.low[i] = std::min(b.low[i], (double)v[i]);
        b.high[i] = std::max(b.high[i], (double)v[i]);
      }
    }
    for (const char *w : {"start.", "goal."}) {
      double x = num(std::string(w) + ax[i]);
      b.low[i] = std::min(b.low[i], x);
      b.high[i] = std::max(b.high[i], x);
    }
  }
  // POSES=FILE: no planning; print the validity (1 free, 0 not) of each pose in FILE, one a
  // line ("x y z qx qy qz qw" or "x y theta"), as the planner's checker decides it.
  if (const char *poses = std::getenv("POSES")) {
    std::ifstream in(poses);
    std::string line;
    fcl::CollisionObjectd envo(emodel);
    while (std::getline(in, line)) {
      std::vector<double> q;
      double x;
      std::istringstream ls(line);
      while (ls >> x) q.push_back(x);
      if (q.empty()) continue;
      bool inside = true;
      for (int i = 0; i < n; ++i) inside = inside && q[i] >= b.low[i] && q[i] <= b.high[i];
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      if (is3) {
        tf.translation() = fcl::Vector3d(q[0], q[1], q[2]);
        tf.linear() = fcl::Quaterniond(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
      } else {
        tf = fcl::Translation3d(q[0], q[1], 0.0) * fcl::AngleAxisd(q[2], fcl::Vector3d::UnitZ());
      }
      fcl::CollisionObjectd rob(rmodel, tf);
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      fcl::collide(&rob, &envo, req, res);
      std::printf("%d\n", inside && !res.isCollision() ? 1 : 0);
    }
    return 0;
  }
  double thr = kv.count("problem.threshold") ? std::stod(kv.at("problem.threshold")) : 1e-6;
  std::vector<double> times;
  int solved = 0;
  for (int seed = seed0 + 1; seed <= seed0 + seeds; ++seed) {
    // OMPL seeds its generators once a process: the first seed fixes the whole sequence.
    if (seed == seed0 + 1) ompl::RNG::setSeed(seed);
    ob::StateSpacePtr space;
    if (is3) {
      auto s = std::make_shared<ob::SE3StateSpace>();
      s->setBounds(b);
      space = s;
    } else {
      auto s = std::make_shared<ob::SE2StateSpace>();
      s->setBounds(b);
      space = s;
    }
    og::SimpleSetup ss(space);
    auto si = ss.getSpaceInformation().get();
    fcl::CollisionObjectd envo(emodel);
    ss.setStateValidityChecker([&, si, is3](const ob::State *st) {
      if (!si->satisfiesBounds(st)) return false;
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      if (is3) {
        auto *s = st->as<ob::SE3StateSpace::StateType>();
        auto &r = s->rotation();
        tf.translation() = fcl::Vector3d(s->getX(), s->getY(), s->getZ());
        tf.linear() = fcl::Quaterniond(r.w, r.x, r.y, r.z).toRotationMatrix();
      } else {
        auto *s = st->as<ob::SE2StateSpace::StateType>();
        tf = fcl::Translation3d(s->getX(), s->getY(), 0.0) * fcl::AngleAxisd(s->getYaw(), fcl::Vector3d::UnitZ());
      }
      fcl::CollisionObjectd rob(rmodel, tf);
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      fcl::collide(&rob, &envo, req, res);
      return !res.isCollision();
    });
    ob::ScopedState<> start(space), goal(space);
    for (auto [w, st] : {std::pair<const char *, ob::ScopedState<> *>{"start.", &start}, {"goal.", &goal}}) {
      std::string p(w);
      if (is3) {
        auto *s = (*st)->as<ob::SE3StateSpace::StateType>();
        s->setXYZ(num(p + "x"), num(p + "y"), num(p + "z"));
        s->rotation().setAxisAngle(num(p + "axis.x"), num(p + "axis.y"), num(p + "axis.z"), num(p + "theta"));
      } else {
        auto *s = (*st)->as<ob::SE2StateSpace::StateType>();
        s->setXY(num(p + "x"), num(p + "y"));
        s->setYaw(num(p + "theta"));
      }
    }
    ss.setStartAndGoalStates(start, goal, thr);
    ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
    ss.setup();
    auto t0 = std::chrono::steady_clock::now();
    auto res = ss.solve(limit);
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    bool ok = res == ob::PlannerStatus::EXACT_SOLUTION;
    ob::PlannerData pd(ss.getSpaceInformation());
    ss.getPlannerData(pd);
    solved += ok;
    times.push_back(ok ? ms : 1e300);
    std::printf("seed %d solved %d time_ms %.3f vertices %u\n", seed, ok ? 1 : 0, ms, pd.numVertices());
    std::fflush(stdout);
  }
  std::sort(times.begin(), times.end());
  double med = times[times.size() / 2];
  std::printf("OMPL 1.5.2 + FCL RRT-Connect %s: %d/%d solved, median %s ms\n", cfg.c_str(), solved, seeds,
              med > 1e299 ? "unsolved" : std::to_string(med).c_str());
  return 0;
}
