// Pinocchio timing harness for `cargo xtask bench` (the peer side of the
// dynamics kernels). Adapted from the project's original peer harness
// (2026-12): same algorithm calls, state distribution and batch medians;
// added the minimum per kernel and the --count mode. Header-only Pinocchio
// build, so it can be compiled with -march=native; built by `setup.sh` in
// this folder. Reads a model dumped by `dump_model.py` (one joint per line).
//
// Usage:
//   armctl_pinocchio_bench MODEL_DUMP [BATCHES CALLS]
//       median ns per call of rnea, aba, crba, forwardKinematics and
//       computeJointJacobians over BATCHES (default 15) batches of CALLS
//       (default 20000) calls, cycling over 256 random states
//       (q ∈ [−3, 3], v, a ∈ [−1, 1]); prints `rnea_ns=MEDIAN rnea_min_ns=MIN
//       aba_ns=… … nq=N` on one line.
//   armctl_pinocchio_bench MODEL_DUMP --count KERNEL CALLS
//       runs one kernel CALLS times inside the never-inlined `run_kernel`,
//       for instruction counting with
//       valgrind --tool=callgrind --toggle-collect='*run_kernel*'.
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>
using namespace pinocchio;

static bool load(const char* path, Model& model) {
  std::ifstream in(path);
  if (!in) { std::cerr << "cannot read " << path << "\n"; return false; }
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line); int parent; std::string type; s >> parent >> type;
    Eigen::Vector3d ax;
    if (type == "PU") s >> ax[0] >> ax[1] >> ax[2];
    Eigen::Matrix3d R; Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) for (int j = 0; j < 3; ++j) s >> R(i, j);
    s >> p[0] >> p[1] >> p[2];
    double mass; Eigen::Vector3d c; double I[6];
    s >> mass >> c[0] >> c[1] >> c[2]; for (double& x : I) s >> x;
    SE3 M(R, p); JointIndex id;
    std::string name = "j" + std::to_string(model.njoints);
    if (type == "JointModelRX") id = model.addJoint(parent, JointModelRX(), M, name);
    else if (type == "JointModelRY") id = model.addJoint(parent, JointModelRY(), M, name);
    else if (type == "JointModelRZ") id = model.addJoint(parent, JointModelRZ(), M, name);
    else if (type == "JointModelPX") id = model.addJoint(parent, JointModelPX(), M, name);
    else if (type == "JointModelPY") id = model.addJoint(parent, JointModelPY(), M, name);
    else if (type == "JointModelPZ") id = model.addJoint(parent, JointModelPZ(), M, name);
    else if (type == "PU") id = model.addJoint(parent, JointModelPrismaticUnaligned(ax), M, name);
    else { std::cerr << "unknown joint " << type << "\n"; return false; }
    Symmetric3 S(I[0], I[1], I[2], I[3], I[4], I[5]);
    model.appendBodyToJoint(id, Inertia(mass, c, S), SE3::Identity());
  }
  return true;
}

// One kernel CALLS times; never inlined so callgrind can toggle on it.
template <typename F>
__attribute__((noinline)) void run_kernel(F f, int calls) {
  for (int i = 0; i < calls; ++i) f(i & 255);
}

// Median ns per call over `batches` batches of `calls` calls, as the
// reference harness measures (the lambda is called directly, no indirection).
template <typename F>
void bench(const char* name, F f, int batches, int calls) {
  std::vector<double> t;
  for (int b = 0; b < batches; ++b) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) f(i & 255);
    auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / calls);
  }
  std::sort(t.begin(), t.end());
  std::cout << name << "_ns=" << t[batches / 2] << " " << name << "_min_ns=" << t[0] << " ";
}

int main(int argc, char** argv) {
  if (argc < 2) { std::cerr << "usage: armctl_pinocchio_bench MODEL_DUMP [BATCHES CALLS | --count KERNEL CALLS]\n"; return 2; }
  Model model;
  if (!load(argv[1], model)) return 2;
  Data data(model);
  const int S = 256;
  std::vector<Eigen::VectorXd> qs(S), vs(S), as(S);
  for (int i = 0; i < S; ++i) {
    qs[i] = Eigen::VectorXd::Random(model.nq) * 3.0;
    vs[i] = Eigen::VectorXd::Random(model.nv);
    as[i] = Eigen::VectorXd::Random(model.nv);
  }
  auto k_rnea = [&](int i) { rnea(model, data, qs[i], vs[i], as[i]); };
  auto k_aba = [&](int i) { aba(model, data, qs[i], vs[i], as[i]); };
  auto k_crba = [&](int i) { crba(model, data, qs[i]); };
  auto k_fk = [&](int i) { forwardKinematics(model, data, qs[i]); };
  auto k_jac = [&](int i) { computeJointJacobians(model, data, qs[i]); };
  if (argc >= 5 && std::string(argv[2]) == "--count") {
    const std::string k = argv[3];
    const int n = std::atoi(argv[4]);
    if (k == "rnea") run_kernel(k_rnea, n);
    else if (k == "aba") run_kernel(k_aba, n);
    else if (k == "crba") run_kernel(k_crba, n);
    else if (k == "fk") run_kernel(k_fk, n);
    else if (k == "jac") run_kernel(k_jac, n);
    else { std::cerr << "unknown kernel " << k << "\n"; return 2; }
    return 0;
  }
  const int B = argc >= 4 ? std::atoi(argv[2]) : 15, N = argc >= 4 ? std::atoi(argv[3]) : 20000;
  bench("rnea", k_rnea, B, N);
  bench("aba", k_aba, B, N);
  bench("crba", k_crba, B, N);
  bench("fk", k_fk, B, N);
  bench("jac", k_jac, B, N);
  std::cout << "nq=" << model.nq << std::endl;
}
