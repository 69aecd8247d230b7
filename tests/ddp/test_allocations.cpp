// Proves that a solve allocates nothing on the heap once the solver is constructed: malloc (which
// Eigen's matrices use) and the global operator new are replaced by counting ones for this
// executable only.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../support/default_combined_call_model.hpp"
#include "../support/reference_problems.hpp"
#include "gpcddp/ddp/ball_obstacle_constraint.hpp"
#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/ddp/numdiff_model.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"

namespace {
std::atomic<long> allocations{0};
std::atomic<bool> counting{false};
}  // namespace

// Eigen allocates with std::malloc (its aligned_malloc), not operator new: malloc itself is
// counted, by interposing it in this executable over glibc's (whose entry points it forwards
// to). Not under AddressSanitizer, which interposes malloc itself; operator new is counted there.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GPCDDP_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define GPCDDP_TEST_ASAN 1
#endif

#if !defined(GPCDDP_TEST_ASAN) && defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* malloc(std::size_t size) {
  if (counting.load()) ++allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  if (counting.load()) ++allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  if (counting.load()) ++allocations;
  return __libc_realloc(p, size);
}
}
constexpr bool kMallocCounted = true;
#else
constexpr bool kMallocCounted = false;
#endif

// GCC 12 flags free() in the replaced operator delete as mismatched with operator new once both
// are inlined into a caller; they are a matching malloc/free pair by construction.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  if (!kMallocCounted && counting.load()) ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

using namespace gpcddp::ddp;

namespace {
long countAllocationsDuringSolve(ConstrainedDdpSolver& solver, const VectorXd& x0,
                                 const MatrixXd& u0) {
  allocations = 0;
  counting = true;
  const SolverResult& res = solver.solve(x0, u0);
  counting = false;
  EXPECT_GT(res.iterations, 3) << "the solve must actually iterate";
  return allocations.load();
}
}  // namespace

TEST(Allocations, RobotSolveWithObstaclesAllocatesNothing) {
  const OptimalControlProblem p = gpcddp::testing::robotProblem({{1.5, 1.5, 0.5}}, {3, 3, 0});
  ConstrainedDdpSolver solver(p);
  EXPECT_EQ(countAllocationsDuringSolve(solver, Eigen::Vector3d::Zero(), MatrixXd::Zero(2, 60)), 0);
  EXPECT_LE(solver.result().maxViolation, 1e-4);
}

TEST(Allocations, QuadrotorSolveAllocatesNothing) {
  auto model = std::make_shared<Quadrotor>(0.02);
  OptimalControlProblem p;
  p.dynamics = std::make_shared<FixedParameterDynamics>(
      model, Eigen::Vector2d(Quadrotor::kMeanDrag, Quadrotor::kMeanLift));
  VectorXd wEnd = VectorXd::Constant(12, 100.0);
  wEnd.head(3).setConstant(1000.0);
  p.cost = std::make_shared<QuadraticTrackingCost>(
      MatrixXd::Identity(12, 12), MatrixXd(wEnd.asDiagonal()), 0.1 * MatrixXd::Identity(4, 4),
      VectorXd::Zero(12));
  p.controlLower = VectorXd::Zero(4);
  p.controlUpper = VectorXd::Constant(4, 3.0);
  p.horizon = 100;
  VectorXd x0 = VectorXd::Zero(12);
  x0.head(3) << 1, -1, 1;
  ConstrainedDdpSolver solver(p);
  EXPECT_EQ(countAllocationsDuringSolve(solver, x0, MatrixXd::Constant(4, 100, 1.0)), 0);
}

// The gPC problem of one receding-horizon cycle of the robot (Galerkin dynamics with their
// block structure, expected cost, chance constraints): the path the MPC runs thousands of times.
TEST(Allocations, GpcRobotSolveWithChanceConstraintsAllocatesNothing) {
  const auto system = gpcddp::testing::paperRobotGpcSystem();
  ConstrainedDdpSolver solver(gpcddp::testing::robotGpcCycleProblem(system));
  const VectorXd X0 = gpcddp::testing::robotCycleStart(*system);
  const MatrixXd U0 = gpcddp::testing::robotCycleControls();
  solver.solve(X0, U0);  // the chance constraints size their per-knot scratch on first use
  EXPECT_EQ(countAllocationsDuringSolve(solver, X0, U0), 0);
  EXPECT_GT(solver.result().multipliers.maxCoeff(), 0.0) << "the chance constraint is active";
}

// The default combined call asks for no df/dzeta (an empty one): it allocates nothing, from the
// first solve on.
TEST(Allocations, DefaultCombinedModelCallAllocatesNothing) {
  OptimalControlProblem p = gpcddp::testing::robotProblem({{1.5, 1.5, 0.5}}, {3, 3, 0});
  p.dynamics = std::make_shared<FixedParameterDynamics>(
      std::make_shared<gpcddp::testing::DefaultCombinedCallModel>(
          std::make_shared<WheeledRobot>(0.02)),
      Eigen::Vector3d(0.2, 0.2, 0.2));
  ConstrainedDdpSolver solver(p);
  EXPECT_EQ(countAllocationsDuringSolve(solver, Eigen::Vector3d::Zero(), MatrixXd::Zero(2, 60)), 0);
}

// The numerical-differences wrapper keeps its scratch on the stack.
TEST(Allocations, NumDiffModelSolveAllocatesNothing) {
  OptimalControlProblem p = gpcddp::testing::robotProblem({{1.5, 1.5, 0.5}}, {3, 3, 0});
  p.dynamics = std::make_shared<FixedParameterDynamics>(
      std::make_shared<NumDiffModel>(std::make_shared<WheeledRobot>(0.02)),
      Eigen::Vector3d(0.2, 0.2, 0.2));
  ConstrainedDdpSolver solver(p);
  EXPECT_EQ(countAllocationsDuringSolve(solver, Eigen::Vector3d::Zero(), MatrixXd::Zero(2, 60)), 0);
}
