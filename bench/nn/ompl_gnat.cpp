// OMPL's GNAT (Debian libompl-dev 1.5.2) on the datasets nn-compare dumps, same workloads.
// Build and run through bench/nn/run.sh. Prints one markdown row per structure.
// Data type: an int index into the points (then queries) array; the distance function is the
// same formula cfree uses for the space (L2; SE(2) and SE(3) with c_t = 1, c_r = 0.25).
#include <ompl/datastructures/NearestNeighborsGNAT.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

static std::vector<double> load(const std::string &path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) { std::cerr << "cannot read " << path << "\n"; std::exit(2); }
  auto n = f.tellg();
  std::vector<double> v(n / sizeof(double));
  f.seekg(0);
  f.read(reinterpret_cast<char *>(v.data()), n);
  return v;
}

static double angdist(double a, double b) {
  double d = std::fmod(std::fabs(a - b), 2 * M_PI);
  return std::min(d, 2 * M_PI - d);
}

static double quatangle(const double *a, const double *b) {
  double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  double s = dot < 0 ? -1.0 : 1.0, dm = 0, dp = 0;
  for (int i = 0; i < 4; ++i) {
    double m = a[i] - s * b[i], p = a[i] + s * b[i];
    dm += m * m;
    dp += p * p;
  }
  return 4.0 * std::atan2(std::sqrt(dm), std::sqrt(dp));
}

using Clock = std::chrono::steady_clock;
static double us_since(Clock::time_point t, size_t n) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t).count() / n;
}

template <class NN>
void run(const char *label, const std::string &space, size_t n, size_t nq, double r,
         const std::function<double(const int &, const int &)> &dist) {
  volatile int sink = 0;
  const char *rrt_max = std::getenv("RRT_MAX");
  double rrt_us = 0, after = 0;
  auto t = Clock::now();
  if (!rrt_max || n <= std::stoul(rrt_max)) {
    NN rrt;
    rrt.setDistanceFunction(dist);
    t = Clock::now();
    for (size_t i = 0; i < n; ++i) {
      if (i > 0) sink = sink + rrt.nearest((int)i);
      rrt.add((int)i);
    }
    rrt_us = us_since(t, n);
    t = Clock::now();
    for (size_t q = 0; q < nq; ++q) sink = sink + rrt.nearest((int)(n + q));
    after = us_since(t, nq);
  }

  NN b;
  b.setDistanceFunction(dist);
  std::vector<int> all(n);
  for (size_t i = 0; i < n; ++i) all[i] = (int)i;
  t = Clock::now();
  b.add(all);
  double build_ms = std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  t = Clock::now();
  for (size_t q = 0; q < nq; ++q) sink = sink + b.nearest((int)(n + q));
  double nearest = us_since(t, nq);
  std::vector<int> nbh;
  t = Clock::now();
  for (size_t q = 0; q < nq; ++q) { b.nearestK((int)(n + q), 10, nbh); sink = sink + (int)nbh.size(); }
  double knn = us_since(t, nq);
  t = Clock::now();
  for (size_t q = 0; q < nq; ++q) { b.nearestR((int)(n + q), r, nbh); sink = sink + (int)nbh.size(); }
  double radius = us_since(t, nq);
  std::printf("| %s | %zu | %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", space.c_str(), n, label, rrt_us, after,
              build_ms, nearest, knn, radius);
}

int main(int argc, char **argv) {
  if (argc < 3) { std::cerr << "usage: ompl_gnat DIR SPACE-N...\n"; return 2; }
  std::string dir = argv[1];
  for (int a = 2; a < argc; ++a) {
    std::string key = argv[a];
    std::string space = key.substr(0, key.find('-'));
    std::ifstream meta(dir + "/" + key + ".meta");
    size_t d, n, nq;
    double r;
    meta >> d >> n >> nq >> r;
    auto pts = load(dir + "/" + key + ".points");
    auto qs = load(dir + "/" + key + ".queries");
    pts.insert(pts.end(), qs.begin(), qs.end());
    const double *P = pts.data();
    std::function<double(const int &, const int &)> dist;
    if (space == "se2") {
      dist = [P](const int &i, const int &j) {
        const double *a = P + 3 * i, *b = P + 3 * j;
        double dx = a[0] - b[0], dy = a[1] - b[1], dr = angdist(a[2], b[2]);
        return std::sqrt(dx * dx + dy * dy + 0.25 * dr * dr);
      };
    } else if (space == "se3") {
      dist = [P](const int &i, const int &j) {
        const double *a = P + 7 * i, *b = P + 7 * j;
        double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2], dr = quatangle(a + 3, b + 3);
        return std::sqrt(dx * dx + dy * dy + dz * dz + 0.25 * dr * dr);
      };
    } else {
      dist = [P, d](const int &i, const int &j) {
        const double *a = P + d * i, *b = P + d * j;
        double s = 0;
        for (size_t k = 0; k < d; ++k) { double t = a[k] - b[k]; s += t * t; }
        return std::sqrt(s);
      };
    }
    run<ompl::NearestNeighborsGNAT<int>>("OMPL 1.5.2 GNAT", space, n, nq, r, dist);
    run<ompl::NearestNeighborsGNATNoThreadSafety<int>>("OMPL 1.5.2 GNATNoThreadSafety", space, n, nq, r, dist);
  }
  return 0;
}
