// The problem definition: robot models against an independent construction, path derivatives
// and the path-coordinate reduction against finite differences, the MVC and zero-inertia points.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "problems/cartesian_paths.h"
#include "problems/kinematics.h"
#include "problems/path_problem.h"
#include "problems/paths.h"
#include "problems/planar2r.h"
#include "problems/point_mass.h"
#include "problems/problem_file.h"
#include "problems/serial_chain.h"
#include "problems/urdf_chain.h"
#include "tests/testing/kinematics_check.h"

namespace tebench {
namespace {

Planar2RParams someArm(double gravity) {
  Planar2RParams p;
  p.l1 = 0.9; p.l2 = 0.7; p.lc1 = 0.4; p.lc2 = 0.3;
  p.m1 = 1.3; p.m2 = 0.8; p.I1 = 0.07; p.I2 = 0.05;
  p.gravity = gravity;
  return p;
}

// Independent construction of M, h and g for the planar arm from the centre-of-mass kinematics: M = sum m Jv^T Jv + I Jw^T Jw, h from Christoffel
// symbols of M (differentiated numerically), g from the gradient of the potential energy.
struct IndependentArm {
  Planar2RParams p;
  Eigen::Vector2d com(int link, const VectorXd& q) const {
    const Eigen::Vector2d e1(std::cos(q[0]), std::sin(q[0]));
    const Eigen::Vector2d e12(std::cos(q[0] + q[1]), std::sin(q[0] + q[1]));
    return link == 0 ? Eigen::Vector2d(p.lc1 * e1) : Eigen::Vector2d(p.l1 * e1 + p.lc2 * e12);
  }
  // Jacobian of a centre of mass, differentiated by hand from com().
  Eigen::Matrix2d jac(int link, const VectorXd& q) const {
    const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
    const double s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
    Eigen::Matrix2d J;
    if (link == 0) {
      J << -p.lc1 * s1, 0.0, p.lc1 * c1, 0.0;
    } else {
      J << -p.l1 * s1 - p.lc2 * s12, -p.lc2 * s12, p.l1 * c1 + p.lc2 * c12, p.lc2 * c12;
    }
    return J;
  }
  MatrixXd M(const VectorXd& q) const {
    const Eigen::Matrix2d J1 = jac(0, q), J2 = jac(1, q);
    const Eigen::RowVector2d w1(1, 0), w2(1, 1);
    MatrixXd out = p.m1 * J1.transpose() * J1 + p.m2 * J2.transpose() * J2 +
                   p.I1 * w1.transpose() * w1 + p.I2 * w2.transpose() * w2;
    return out;
  }
  MatrixXd dMdq(const VectorXd& q, int k) const {
    const double h = 1e-5;
    VectorXd qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    return (M(qp) - M(qm)) / (2 * h);
  }
  VectorXd hvec(const VectorXd& q, const VectorXd& v) const {
    VectorXd out = VectorXd::Zero(2);
    const MatrixXd d0 = dMdq(q, 0), d1 = dMdq(q, 1);
    const MatrixXd* d[2] = {&d0, &d1};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k)
          out[i] += 0.5 * ((*d[k])(i, j) + (*d[j])(i, k) - (*d[i])(j, k)) * v[j] * v[k];
    return out;
  }
  VectorXd gvec(const VectorXd& q) const {
    auto V = [&](const VectorXd& x) { return p.gravity * (p.m1 * com(0, x).y() + p.m2 * com(1, x).y()); };
    VectorXd out(2);
    const double h = 1e-6;
    for (int k = 0; k < 2; ++k) {
      VectorXd qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      out[k] = (V(qp) - V(qm)) / (2 * h);
    }
    return out;
  }
};

TEST(Planar2R, MatchesIndependentLagrangianConstruction) {
  const Planar2RParams p = someArm(9.81);
  const Planar2R arm(p);
  const IndependentArm ref{p};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  MatrixXd M(2, 2);
  VectorXd h(2), g(2);
  for (int trial = 0; trial < 20; ++trial) {
    VectorXd q(2), v(2);
    q << U(rng), U(rng);
    v << U(rng), U(rng);
    arm.inertia(q, M);
    arm.velocityProduct(q, v, h);
    arm.gravity(q, g);
    // M is exact up to rounding; h and g use central differences (h = 1e-5, 1e-6): ~1e-9.
    EXPECT_LT((M - ref.M(q)).norm(), 1e-12) << "q = " << q.transpose();
    EXPECT_LT((h - ref.hvec(q, v)).norm(), 1e-5) << "q = " << q.transpose() << " v = " << v.transpose();
    EXPECT_LT((g - ref.gvec(q)).norm(), 1e-6) << "q = " << q.transpose();
  }
}

TEST(Planar2R, DirectionalDerivativesMatchFiniteDifferences) {
  const Planar2R arm(someArm(9.81));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  MatrixXd dM(2, 2), Mp(2, 2), Mm(2, 2);
  VectorXd dh(2), dg(2), hp(2), hm(2), gp(2), gm(2);
  const double eps = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    VectorXd q(2), v(2), dq(2);
    q << U(rng), U(rng);
    v << U(rng), U(rng);
    dq << U(rng), U(rng);
    arm.derivativesAlong(q, v, dq, dM, dh, dg);
    arm.inertia(q + eps * dq, Mp);
    arm.inertia(q - eps * dq, Mm);
    arm.velocityProduct(q + eps * dq, v, hp);
    arm.velocityProduct(q - eps * dq, v, hm);
    arm.gravity(q + eps * dq, gp);
    arm.gravity(q - eps * dq, gm);
    // central differences: truncation ~eps^2 |f'''| ~ 1e-11, rounding ~1e-16/eps ~ 1e-10
    EXPECT_LT((dM - (Mp - Mm) / (2 * eps)).norm(), 1e-7);
    EXPECT_LT((dh - (hp - hm) / (2 * eps)).norm(), 1e-7);
    EXPECT_LT((dg - (gp - gm) / (2 * eps)).norm(), 1e-7);
  }
}

// ---- kinematics ----

// The joint path q(t) = q0 + t a + t^2/2 b + t^3/6 c, exactly, with its derivatives at t.
PathDerivatives cubicJointPath(const PathDerivatives& at0, double t) {
  PathDerivatives d(static_cast<int>(at0.q.size()));
  d.q = at0.q + t * at0.dq + t * t / 2 * at0.ddq + t * t * t / 6 * at0.dddq;
  d.dq = at0.dq + t * at0.ddq + t * t / 2 * at0.dddq;
  d.ddq = at0.ddq + t * at0.dddq;
  d.dddq = at0.dddq;
  return d;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& S) { return Eigen::Vector3d(S(2, 1), S(0, 2), S(1, 0)); }

// toolJet against central differences of toolPose (p, w) and of the jet's own lower orders
// along random cubic joint paths; the Jacobian column by column against differences of toolPose.
void checkKinematicsAgainstFiniteDifferences(const Kinematics& kin, unsigned seed) {
  const int n = kin.dof();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  const double h = 1e-5;
  Jacobian J(6, n);
  for (int trial = 0; trial < 20; ++trial) {
    PathDerivatives d0(n);
    for (int i = 0; i < n; ++i) {
      d0.q[i] = U(rng); d0.dq[i] = U(rng); d0.ddq[i] = U(rng); d0.dddq[i] = U(rng);
    }
    ToolJet jet, jp, jm;
    kin.toolJet(d0, jet);
    kin.toolJet(cubicJointPath(d0, h), jp);
    kin.toolJet(cubicJointPath(d0, -h), jm);
    Eigen::Vector3d p, pp, pm;
    Eigen::Matrix3d R, Rp, Rm;
    kin.toolPose(d0.q, p, R);
    kin.toolPose(cubicJointPath(d0, h).q, pp, Rp);
    kin.toolPose(cubicJointPath(d0, -h).q, pm, Rm);
    SCOPED_TRACE("trial " + std::to_string(trial));
    // central differences with h = 1e-5: truncation ~h^2 |f'''| ~ 1e-9, rounding ~1e-16/h ~ 1e-11
    EXPECT_LT((jet.p - p).norm(), 1e-14);
    EXPECT_LT((jet.R - R).norm(), 1e-14);
    EXPECT_LT((jet.dp - (pp - pm) / (2 * h)).norm(), 1e-7);
    EXPECT_LT((jet.ddp - (jp.dp - jm.dp) / (2 * h)).norm(), 1e-7);
    EXPECT_LT((jet.dddp - (jp.ddp - jm.ddp) / (2 * h)).norm(), 1e-7);
    EXPECT_LT((jet.w - vee((Rp - Rm) / (2 * h) * R.transpose())).norm(), 1e-7);
    EXPECT_LT((jet.dw - (jp.w - jm.w) / (2 * h)).norm(), 1e-7);
    EXPECT_LT((jet.ddw - (jp.dw - jm.dw) / (2 * h)).norm(), 1e-7);
    kin.jacobian(d0.q, J);
    ASSERT_EQ(J.cols(), n);
    for (int k = 0; k < n; ++k) {
      VectorXd qp = d0.q, qm = d0.q;
      qp[k] += h;
      qm[k] -= h;
      kin.toolPose(qp, pp, Rp);
      kin.toolPose(qm, pm, Rm);
      EXPECT_LT((J.col(k).head<3>() - (pp - pm) / (2 * h)).norm(), 1e-7) << "column " << k;
      EXPECT_LT((J.col(k).tail<3>() - vee((Rp - Rm) / (2 * h) * R.transpose())).norm(), 1e-7) << "column " << k;
    }
    // x' = J q' (the identity the Cartesian paths rest on)
    EXPECT_LT((J.topRows<3>() * d0.dq - jet.dp).norm(), 1e-12);
    EXPECT_LT((J.bottomRows<3>() * d0.dq - jet.w).norm(), 1e-12);
  }
}

// The closed-form path coefficients (Planar2R::pathCoefficients/pathValues) against the generic
// matrix route (RobotModel's, from inertia, velocityProduct, gravity and derivativesAlong, which
// the test above checks against finite differences), over random arms and path states.
TEST(Planar2R, ClosedFormPathCoefficientsMatchTheMatrixRoute) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-2.0, 2.0), P(0.2, 1.5);
  for (int trial = 0; trial < 200; ++trial) {
    Planar2RParams p;
    p.l1 = P(rng); p.l2 = P(rng); p.lc1 = P(rng) * p.l1 / 1.5; p.lc2 = P(rng) * p.l2 / 1.5;
    p.m1 = P(rng); p.m2 = P(rng); p.I1 = 0.1 * P(rng); p.I2 = 0.1 * P(rng);
    p.gravity = trial % 2 == 0 ? 0.0 : 9.81;
    const Planar2R arm(p);
    PathDerivatives d(2);
    d.q << 3.0 * U(rng), 3.0 * U(rng);
    d.dq << U(rng), U(rng);
    d.ddq << U(rng), U(rng);
    d.dddq << U(rng), U(rng);
    auto ws = arm.makeWorkspace();
    PathCoefficients closed(2), generic(2), values(2);
    arm.pathCoefficients(d, closed, *ws);
    arm.RobotModel::pathCoefficients(d, generic, *ws);
    arm.pathValues(d, values, *ws);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const double scale = 1.0 + generic.m.norm() + generic.c.norm() + generic.g.norm() + generic.dm.norm() +
                         generic.dc.norm() + generic.dg.norm();
    for (auto [a, b] : {std::pair{&closed.m, &generic.m}, {&closed.c, &generic.c}, {&closed.g, &generic.g},
                        {&closed.dm, &generic.dm}, {&closed.dc, &generic.dc}, {&closed.dg, &generic.dg}})
      EXPECT_LT((*a - *b).norm(), 1e-14 * scale);
    // pathValues: the same m, c, g bit for bit, and NaN for what it does not compute
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(values.m[i], closed.m[i]);
      EXPECT_EQ(values.c[i], closed.c[i]);
      EXPECT_EQ(values.g[i], closed.g[i]);
      EXPECT_TRUE(std::isnan(values.dm[i]) && std::isnan(values.dc[i]) && std::isnan(values.dg[i]));
    }
  }
}

TEST(Planar2R, KinematicsMatchFiniteDifferences) {
  const Planar2R arm(someArm(0.0));
  ASSERT_EQ(arm.kinematics(), &arm);
  EXPECT_EQ(arm.taskDimension(), 2);
  EXPECT_TRUE(arm.planar());
  checkKinematicsAgainstFiniteDifferences(arm, 5);
  // The tip in closed form.
  VectorXd q(2);
  q << 0.3, 1.1;
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
  arm.toolPose(q, p, R);
  EXPECT_NEAR(p.x(), 0.9 * std::cos(0.3) + 0.7 * std::cos(1.4), 1e-15);
  EXPECT_NEAR(p.y(), 0.9 * std::sin(0.3) + 0.7 * std::sin(1.4), 1e-15);
  EXPECT_EQ(p.z(), 0.0);
}

// Elbow-up inverse kinematics of the planar arm in closed form (for seeds and references).
VectorXd elbowUp(const Planar2RParams& p, const Eigen::Vector2d& x) {
  const double q2 = std::acos((x.squaredNorm() - p.l1 * p.l1 - p.l2 * p.l2) / (2 * p.l1 * p.l2));
  VectorXd q(2);
  q << std::atan2(x.y(), x.x()) - std::atan2(p.l2 * std::sin(q2), p.l1 + p.l2 * std::cos(q2)), q2;
  return q;
}

// TaskLU is Eigen's PartialPivLU bit for bit: random matrices of every task size (row swaps at
// most steps), matrices with repeated largest entries in a column (the first one is the pivot),
// an exactly zero pivot column (the same infinities and NaNs), and right-hand sides with zero
// entries (the triangular solves skip them), 400 cases per size.
TEST(CartesianPath, TaskLuIsEigensPartialPivLuBitForBit) {
  using TaskMatrix = CartesianPath::TaskMatrix;
  using TaskVector = CartesianPath::TaskVector;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto bits = [](double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
  };
  std::mt19937 row_rng(2025);
  int swaps = 0, compared = 0;
  for (int n = 1; n <= 6; ++n)
    for (int trial = 0; trial < 400; ++trial) {
      TaskMatrix A(n, n);
      for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) A(r, c) = u(rng) * std::pow(10.0, 3.0 * u(rng));
      if (trial % 5 == 1 && n > 1) A.col(0).setConstant(-0.5);            // ties: |a| equal down a column
      if (trial % 5 == 2 && n > 1) A.col(n - 1).setZero();                 // a zero pivot
      if (trial % 5 == 3) A(n - 1, 0) = 4.0 * A.cwiseAbs().maxCoeff();   // a swap at step 0
      TaskVector b(n);
      for (int r = 0; r < n; ++r) b[r] = trial % 3 == 0 && r % 2 == 0 ? 0.0 : u(rng);
      const Eigen::PartialPivLU<TaskMatrix> ref(A);
      const TaskVector x_ref = ref.solve(b);
      const TaskVector b0 = b;
      CartesianPath::TaskLU lu;
      lu.compute(A);
      TaskVector x;
      lu.solve(b, x);
      ASSERT_EQ(x.size(), n);
      for (int r = 0; r < n; ++r) {
        EXPECT_EQ(bits(x[r]), bits(x_ref[r])) << "n = " << n << " trial " << trial << " row " << r;
        ++compared;
      }
      lu.solve(b, b);  // in place
      for (int r = 0; r < n; ++r) EXPECT_EQ(bits(b[r]), bits(x_ref[r]));
      // The same factors from A as rows of a 6 x n Jacobian (in a shuffled order, other rows noise).
      Jacobian J = Jacobian::Constant(6, n, 7.0);
      std::vector<int> rows = {0, 1, 2, 3, 4, 5};
      std::shuffle(rows.begin(), rows.end(), row_rng);
      rows.resize(static_cast<size_t>(n));
      for (int r = 0; r < n; ++r) J.row(rows[static_cast<size_t>(r)]) = A.row(r);
      CartesianPath::TaskLU lu_j;
      lu_j.compute(J, rows);
      lu_j.solve(b0, x);
      for (int r = 0; r < n; ++r) EXPECT_EQ(bits(x[r]), bits(x_ref[r]));
      for (int k = 0; k < n; ++k) swaps += ref.permutationP().indices()[k] != k;
    }
  EXPECT_GT(swaps, 1000);  // pivoting is exercised
  EXPECT_EQ(compared, 400 * 21);
}

TEST(CartesianPath, GenericToolLineReproducesTheClosedFormLine) {
  const Planar2RParams p = someArm(0.0);
  const Planar2R arm(p);
  const Eigen::Vector2d a(1.2, 0.3), b(0.2, 1.1);
  const Planar2RLinePath closed(p.l1, p.l2, a, b, 1);
  // A seed 0.1 rad off the start: Newton must find the start itself.
  const VectorXd seed = elbowUp(p, a) + Eigen::Vector2d(0.1, -0.1);
  const CartesianPath tool(arm, std::make_unique<ToolLine>(Eigen::Vector3d(a.x(), a.y(), 0), Eigen::Vector3d(b.x(), b.y(), 0)),
                           seed);
  EXPECT_EQ(tool.type(), "tool_line");
  EXPECT_EQ(tool.parameterUnit(), "m");
  EXPECT_FALSE(tool.fixedOrientation());
  EXPECT_NEAR(tool.length(), closed.length(), 1e-15);
  PathDerivatives d(2), e(2);
  double worst[4] = {0, 0, 0, 0};
  for (int k = 0; k <= 200; ++k) {
    const double s = closed.length() * k / 200.0 + (k % 3) * 1.234e-4 * (k < 200);  // off the nodes, too
    closed.evaluate(s, d);
    tool.evaluate(s, e);
    worst[0] = std::max(worst[0], (d.q - e.q).norm());
    worst[1] = std::max(worst[1], (d.dq - e.dq).norm());
    worst[2] = std::max(worst[2], (d.ddq - e.ddq).norm());
    worst[3] = std::max(worst[3], (d.dddq - e.dddq).norm());
  }
  EXPECT_LT(worst[0], 1e-12);
  EXPECT_LT(worst[1], 1e-10);
  EXPECT_LT(worst[2], 1e-10);
  EXPECT_LT(worst[3], 1e-10);
  // evaluate is deterministic: the same s gives the same bits.
  tool.evaluate(0.377, d);
  tool.evaluate(0.377, e);
  EXPECT_EQ(d.q, e.q);
  EXPECT_EQ(d.dddq, e.dddq);
}

TEST(CartesianPath, PlanarArcKeepsTheTipOnTheCircleAtUnitSpeed) {
  const Planar2RParams p = someArm(0.0);
  const Planar2R arm(p);
  const Eigen::Vector3d c(0.6, 0.4, 0.0), a(1.1, 0.4, 0.0);
  for (double angle : {2.0, -1.0}) {
    const CartesianPath path(arm, std::make_unique<ToolArc>(c, a, Eigen::Vector3d::UnitZ(), angle),
                             elbowUp(p, a.head<2>()));
    EXPECT_NEAR(path.length(), 0.5 * std::abs(angle), 1e-15);
    PathDerivatives d(2);
    Eigen::Vector3d x;
    Eigen::Matrix3d R;
    Jacobian J(6, 2);
    for (int k = 0; k <= 100; ++k) {
      const double s = path.length() * k / 100.0;
      path.evaluate(s, d);
      arm.toolPose(d.q, x, R);
      const double phi = (angle > 0 ? 1 : -1) * s / 0.5;
      EXPECT_LT((x - (c + 0.5 * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0))).norm(), 1e-12) << "s = " << s;
      arm.jacobian(d.q, J);
      EXPECT_NEAR((J.topRows<3>() * d.dq).norm(), 1.0, 1e-12);
      EXPECT_GT(d.q[1], 0.0);  // stays on the seed's branch
    }
  }
}

TEST(CartesianPath, RejectsSingularityMarginAndJointLimitsNamingS) {
  const Planar2RParams p = someArm(0.0);
  const Planar2R arm(p);
  // Along y = 0 towards full reach (l1 + l2 = 1.6 m): sin q2 -> 0.
  const Eigen::Vector3d a(1.0, 0.0, 0.0), b(1.599, 0.0, 0.0);
  CartesianPathOptions opt;
  opt.min_singular_value = 0.05;
  try {
    CartesianPath path(arm, std::make_unique<ToolLine>(a, b), elbowUp(p, a.head<2>()), opt);
    FAIL() << "accepted a path into the singularity margin";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("singularity margin at s = "), std::string::npos) << msg;
    const double s = std::stod(msg.substr(msg.find("s = ") + 4));
    // The reported s is the first node where sigma_min < 0.05; just before it the path is fine.
    EXPECT_GT(s, 0.0);
    EXPECT_LT(s, 0.599);
    const CartesianPath before(arm, std::make_unique<ToolLine>(a, a + (s - 2e-3) * Eigen::Vector3d::UnitX()),
                               elbowUp(p, a.head<2>()), opt);
    EXPECT_GE(before.smallestSingularValue(), 0.05);
    EXPECT_LT(before.smallestSingularValue(), 0.06);
  }
  // Joint limits: q2 shrinks from about 1.6 rad at x = 1 towards 0; a lower bound of 1 rad on q2 is crossed.
  opt.min_singular_value = 1e-3;
  opt.joint_min = Eigen::Vector2d(-3.0, 1.0);
  opt.joint_max = Eigen::Vector2d(3.0, 3.0);
  try {
    CartesianPath path(arm, std::make_unique<ToolLine>(a, b), elbowUp(p, a.head<2>()), opt);
    FAIL() << "accepted a path outside the joint limits";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("joint limits at s = "), std::string::npos) << msg;
    EXPECT_NE(msg.find("q[1]"), std::string::npos) << msg;
  }
  // A 2-joint arm cannot hold an orientation too: the task must fit the robot.
  EXPECT_THROW(CartesianPath(arm, std::make_unique<ToolLine>(a, b), VectorXd::Zero(3)), std::invalid_argument);
}

// A spatial revolute chain (standard DH rows) for the Cartesian path tests, written independently
// of any production robot: toolJet by truncated Taylor arithmetic in t along the joint path
// q(t) = q + t q' + t^2/2 q'' + t^3/6 q''' (coefficient k of a series is its k-th derivative / k!).
struct Series {
  double c[4] = {0, 0, 0, 0};
};
Series operator+(const Series& a, const Series& b) {
  Series r;
  for (int k = 0; k < 4; ++k) r.c[k] = a.c[k] + b.c[k];
  return r;
}
Series operator*(const Series& a, const Series& b) {
  Series r;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j <= k; ++j) r.c[k] += a.c[j] * b.c[k - j];
  return r;
}
Series operator*(double s, const Series& a) {
  Series r;
  for (int k = 0; k < 4; ++k) r.c[k] = s * a.c[k];
  return r;
}
// sin and cos of a series: k s_k = sum_j j u_j c_{k-j}, k c_k = -sum_j j u_j s_{k-j}.
void sinCos(const Series& u, Series& s, Series& c) {
  s.c[0] = std::sin(u.c[0]);
  c.c[0] = std::cos(u.c[0]);
  for (int k = 1; k < 4; ++k) {
    s.c[k] = c.c[k] = 0.0;
    for (int j = 1; j <= k; ++j) {
      s.c[k] += j * u.c[j] * c.c[k - j] / k;
      c.c[k] -= j * u.c[j] * s.c[k - j] / k;
    }
  }
}
using SMat = std::array<std::array<Series, 3>, 3>;
using SVec = std::array<Series, 3>;

class DhChain final : public Kinematics {
 public:
  struct Row {
    double a, d, alpha;
  };
  explicit DhChain(std::vector<Row> rows) : rows_(std::move(rows)) {}
  int dof() const override { return static_cast<int>(rows_.size()); }
  int taskDimension() const override { return dof() >= 6 ? 6 : 3; }
  void toolPose(const VectorXd& q, Eigen::Vector3d& p, Eigen::Matrix3d& R) const override {
    PathDerivatives d(dof());
    d.q = q;
    ToolJet jet;
    toolJet(d, jet);
    p = jet.p;
    R = jet.R;
  }
  void jacobian(const VectorXd& q, Jacobian& J) const override {
    J.resize(6, dof());
    PathDerivatives d(dof());
    d.q = q;
    ToolJet jet;
    for (int k = 0; k < dof(); ++k) {
      d.dq.setZero();
      d.dq[k] = 1.0;
      toolJet(d, jet);
      J.col(k) << jet.dp, jet.w;
    }
  }
  void toolJet(const PathDerivatives& d, ToolJet& out) const override {
    SMat R;
    SVec p;
    for (int i = 0; i < 3; ++i) R[i][i].c[0] = 1.0;
    for (size_t j = 0; j < rows_.size(); ++j) {
      const auto i = static_cast<Eigen::Index>(j);
      Series th, s, c;
      th.c[0] = d.q[i]; th.c[1] = d.dq[i]; th.c[2] = d.ddq[i] / 2; th.c[3] = d.dddq[i] / 6;
      sinCos(th, s, c);
      const double ca = std::cos(rows_[j].alpha), sa = std::sin(rows_[j].alpha);
      // A_j = Rz(th) Tz(d) Tx(a) Rx(alpha): rotation and origin in the previous frame.
      SMat A;
      A[0][0] = c; A[0][1] = -ca * s; A[0][2] = sa * s;
      A[1][0] = s; A[1][1] = ca * c;  A[1][2] = -sa * c;
      A[2][1].c[0] = sa; A[2][2].c[0] = ca;
      SVec o = {rows_[j].a * c, rows_[j].a * s, Series()};
      o[2].c[0] = rows_[j].d;
      SVec pn = p;
      SMat Rn;
      for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) pn[r] = pn[r] + R[r][k] * o[k];
        for (int col = 0; col < 3; ++col) {
          Rn[r][col] = Series();
          for (int k = 0; k < 3; ++k) Rn[r][col] = Rn[r][col] + R[r][k] * A[k][col];
        }
      }
      p = pn;
      R = Rn;
    }
    Eigen::Matrix3d Rk[4];
    for (int k = 0; k < 4; ++k)
      for (int r = 0; r < 3; ++r) {
        out_p(out, k)[r] = p[r].c[k] * fact(k);
        for (int col = 0; col < 3; ++col) Rk[k](r, col) = R[r][col].c[k] * fact(k);
      }
    out.R = Rk[0];
    // Omega = R' R^T and its derivatives: w = vee(Omega), w' = vee(Omega'), w'' = vee(Omega'').
    out.w = vee(Rk[1] * Rk[0].transpose());
    out.dw = vee(Rk[2] * Rk[0].transpose() + Rk[1] * Rk[1].transpose());
    out.ddw = vee(Rk[3] * Rk[0].transpose() + 2 * Rk[2] * Rk[1].transpose() + Rk[1] * Rk[2].transpose());
  }

 private:
  static double fact(int k) { return k == 3 ? 6.0 : k == 2 ? 2.0 : 1.0; }
  static Eigen::Vector3d& out_p(ToolJet& j, int k) { return k == 0 ? j.p : k == 1 ? j.dp : k == 2 ? j.ddp : j.dddp; }
  std::vector<Row> rows_;
};

DhChain spatial3() { return DhChain({{0.0, 0.5, M_PI / 2}, {0.6, 0.0, 0.0}, {0.5, 0.0, 0.0}}); }
DhChain puma6() {  // PUMA 560 geometry (Corke's standard DH rows)
  return DhChain({{0.0, 0.0, M_PI / 2}, {0.4318, 0.0, 0.0}, {0.0203, 0.15005, -M_PI / 2},
                  {0.0, 0.4318, M_PI / 2}, {0.0, 0.0, -M_PI / 2}, {0.0, 0.0, 0.0}});
}

// q', q'', q''' of a path against fourth-order central differences of the path itself,
//   f'(s) ~ (8 (f(s+h) - f(s-h)) - (f(s+2h) - f(s-2h))) / (12 h),
// whose truncation error h^4 |f^(5)| / 30 stays small on tight arcs where q''' is of order 1e3.
void checkPathDerivatives(const Path& path) {
  const int n = path.dof();
  PathDerivatives d(n), p1(n), m1(n), p2(n), m2(n);
  const double h = 1e-4;
  for (int k = 0; k <= 20; ++k) {
    const double s = path.length() * (k + 0.37) / 21.3;
    path.evaluate(s, d);
    path.evaluate(s + h, p1);
    path.evaluate(s - h, m1);
    path.evaluate(s + 2 * h, p2);
    path.evaluate(s - 2 * h, m2);
    auto D = [&](const VectorXd PathDerivatives::*f) -> VectorXd {
      return (8.0 * (p1.*f - m1.*f) - (p2.*f - m2.*f)) / (12.0 * h);
    };
    SCOPED_TRACE(path.type() + " at s = " + std::to_string(s));
    // relative to the size of the derivative: truncation ~1e-16 |f^(5)|, rounding ~1e-16 |f| / h
    EXPECT_LT((d.dq - D(&PathDerivatives::q)).norm(), 1e-8 * (1 + d.dq.norm())) << d.dq.norm();
    EXPECT_LT((d.ddq - D(&PathDerivatives::dq)).norm(), 1e-8 * (1 + d.ddq.norm())) << d.ddq.norm();
    EXPECT_LT((d.dddq - D(&PathDerivatives::ddq)).norm(), 1e-8 * (1 + d.dddq.norm())) << d.dddq.norm();
  }
}

TEST(CartesianPath, TestChainKinematicsMatchFiniteDifferences) {
  checkKinematicsAgainstFiniteDifferences(spatial3(), 21);
  checkKinematicsAgainstFiniteDifferences(puma6(), 22);
}

TEST(CartesianPath, SpatialPositionPathsOnAThreeJointArm) {
  const DhChain arm = spatial3();
  VectorXd seed(3);
  seed << 0.3, 0.4, 1.2;
  Eigen::Vector3d p0;
  Eigen::Matrix3d R0;
  arm.toolPose(seed, p0, R0);
  const Eigen::Vector3d p1 = p0 + Eigen::Vector3d(-0.2, 0.15, 0.1);
  const Eigen::Vector3d centre = p0 + Eigen::Vector3d(-0.1, 0.0, 0.0), normal(0.0, 0.6, 0.8);
  const Eigen::Vector3d start = centre + 0.1 * normal.cross(Eigen::Vector3d::UnitZ()).normalized();
  std::vector<std::unique_ptr<CartesianPath>> paths;
  paths.push_back(std::make_unique<CartesianPath>(arm, std::make_unique<ToolLine>(p0, p1), seed));
  paths.push_back(std::make_unique<CartesianPath>(arm, std::make_unique<ToolArc>(centre, start, normal, 4.0), seed));
  for (const auto& path : paths) {
    EXPECT_FALSE(path->fixedOrientation());
    checkPathDerivatives(*path);
    PathDerivatives d(3);
    Eigen::Vector3d x;
    Eigen::Matrix3d R;
    CurvePoint ref;
    const ToolLine line(p0, p1);
    const ToolArc arc(centre, start, normal, 4.0);
    for (int k = 0; k <= 50; ++k) {
      const double s = path->length() * k / 50.0;
      path->evaluate(s, d);
      arm.toolPose(d.q, x, R);
      (path->type() == "tool_line" ? static_cast<const ToolCurve&>(line) : arc).evaluate(s, ref);
      EXPECT_LT((x - ref.x).norm(), 1e-12) << path->type() << " s = " << s;
    }
  }
}

TEST(CartesianPath, SixJointArmHoldsTheSeedOrientation) {
  const DhChain arm = puma6();
  VectorXd seed(6);
  seed << 0.1, -0.6, 0.3, 0.2, 0.9, 0.1;
  Eigen::Vector3d p0;
  Eigen::Matrix3d R0;
  arm.toolPose(seed, p0, R0);
  const Eigen::Vector3d p1 = p0 + Eigen::Vector3d(0.1, 0.1, -0.05);
  const CartesianPath line(arm, std::make_unique<ToolLine>(p0, p1), seed);
  const CartesianPath arc(arm, std::make_unique<ToolArc>(p0 + Eigen::Vector3d(0.05, 0, 0), p0, Eigen::Vector3d::UnitZ(), 3.0),
                          seed);
  for (const CartesianPath* path : {&line, &arc}) {
    EXPECT_TRUE(path->fixedOrientation());
    EXPECT_GT(path->smallestSingularValue(), 1e-3);
    checkPathDerivatives(*path);
    PathDerivatives d(6);
    Eigen::Vector3d x;
    Eigen::Matrix3d R;
    Jacobian J(6, 6);
    for (int k = 0; k <= 40; ++k) {
      const double s = path->length() * k / 40.0;
      path->evaluate(s, d);
      arm.toolPose(d.q, x, R);
      EXPECT_LT((R - R0).norm(), 1e-12) << path->type() << " s = " << s;
      arm.jacobian(d.q, J);
      EXPECT_NEAR((J.topRows<3>() * d.dq).norm(), 1.0, 1e-12);
      EXPECT_LT((J.bottomRows<3>() * d.dq).norm(), 1e-12);
    }
  }
  // The wrist singularity (q5 = 0) is refused with its s: a seed at q5 = 0.02 rad.
  seed[4] = 0.02;
  CartesianPathOptions opt;
  opt.min_singular_value = 0.05;
  EXPECT_THROW(CartesianPath(arm, std::make_unique<ToolLine>(p0, p1), seed, opt), std::invalid_argument);
}

// The PUMA geometry of puma6() as a production SerialChain (unit masses: the dynamics do not matter
// here, only that the chain is valid).
SerialChain pumaSerialChain() {
  std::vector<DHRow> rows(6);
  const double a[6] = {0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0}, d[6] = {0.0, 0.0, 0.15005, 0.4318, 0.0, 0.0},
               alpha[6] = {M_PI / 2, 0.0, -M_PI / 2, M_PI / 2, -M_PI / 2, 0.0};
  for (size_t i = 0; i < 6; ++i) {
    rows[i].a = a[i];
    rows[i].d = d[i];
    rows[i].alpha = alpha[i];
    rows[i].mass = 1.0;
    rows[i].inertia = 0.01 * Eigen::Matrix3d::Identity();
  }
  return SerialChain(chainFromDH(rows, false, Eigen::Vector3d(0, 0, -9.81)));
}

// SerialChain's kinematics (one forward pass for pose and Jacobian, the tool jet by the forward
// recursion of velocity, acceleration and jerk) against the independent Taylor-series chain, and
// its shortcuts against its own full functions bit for bit.
TEST(CartesianPath, SerialChainKinematicsAgreeWithTheIndependentChain) {
  const SerialChain chain = pumaSerialChain();
  const DhChain reference = puma6();
  checkKinematicsAgainstFiniteDifferences(chain, 23);
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  Jacobian J(6, 6), Jr(6, 6);
  for (int trial = 0; trial < 50; ++trial) {
    PathDerivatives d(6);
    for (int i = 0; i < 6; ++i) {
      d.q[i] = 3.0 * U(rng); d.dq[i] = U(rng); d.ddq[i] = U(rng); d.dddq[i] = U(rng);
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    ToolJet jet, jr;
    chain.toolJet(d, jet);
    reference.toolJet(d, jr);
    // Two roundings of O(1) sums of O(1) products (|q'| <= 2, links < 0.5 m): 1e-13 is ~500 ulps.
    for (auto [a, b] : {std::pair{&jet.p, &jr.p}, {&jet.dp, &jr.dp}, {&jet.ddp, &jr.ddp}, {&jet.dddp, &jr.dddp},
                        {&jet.w, &jr.w}, {&jet.dw, &jr.dw}, {&jet.ddw, &jr.ddw}})
      EXPECT_LT((*a - *b).norm(), 1e-13 * (1.0 + b->norm()));
    EXPECT_LT((jet.R - jr.R).norm(), 1e-13);
    chain.jacobian(d.q, J);
    reference.jacobian(d.q, Jr);
    EXPECT_LT((J - Jr).norm(), 1e-13);
    // The shortcuts: the same numbers as the functions they stand for.
    testing::expectKinematicsShortcutsExact(chain, d);
  }
}

// Cartesian paths on the SerialChain: the same q(s) as on the independent chain to rounding, the
// derivatives satisfy J_T q' = T' at the returned q to rounding (the LU newton leaves behind is the
// one used), and evaluateSecondOrder is evaluate without q''' bit for bit.
TEST(CartesianPath, SerialChainPathsMatchTheIndependentChain) {
  const SerialChain chain = pumaSerialChain();
  const DhChain reference = puma6();
  VectorXd seed(6);
  seed << 0.1, -0.6, 0.3, 0.2, 0.9, 0.1;
  Eigen::Vector3d p0;
  Eigen::Matrix3d R0;
  chain.toolPose(seed, p0, R0);
  const Eigen::Vector3d p1 = p0 + Eigen::Vector3d(0.1, 0.1, -0.05), centre = p0 + Eigen::Vector3d(0.05, 0, 0);
  for (int kind = 0; kind < 2; ++kind) {
    auto curve = [&]() -> std::unique_ptr<ToolCurve> {
      if (kind == 0) return std::make_unique<ToolLine>(p0, p1);
      return std::make_unique<ToolArc>(centre, p0, Eigen::Vector3d::UnitZ(), 3.0);
    };
    const CartesianPath path(chain, curve(), seed), ref(reference, curve(), seed);
    checkPathDerivatives(path);
    PathDerivatives d(6), dr(6), d2(6);
    Jacobian J(6, 6);
    CurvePoint c;
    const auto tool = curve();
    for (int k = 0; k <= 97; ++k) {
      const double s = path.length() * (k + 0.31) / 98.3;
      SCOPED_TRACE(path.type() + " at s = " + std::to_string(s));
      path.evaluate(s, d);
      ref.evaluate(s, dr);
      // q to rounding; derivatives to rounding times the conditioning of J_T (sigma_min > 0.05)
      EXPECT_LT((d.q - dr.q).lpNorm<Eigen::Infinity>(), 1e-13);
      EXPECT_LT((d.dq - dr.dq).norm(), 1e-11 * (1.0 + dr.dq.norm()));
      EXPECT_LT((d.ddq - dr.ddq).norm(), 1e-11 * (1.0 + dr.ddq.norm()));
      EXPECT_LT((d.dddq - dr.dddq).norm(), 1e-11 * (1.0 + dr.dddq.norm()));
      chain.jacobian(d.q, J);
      tool->evaluate(s, c);
      EXPECT_LT((J.topRows<3>() * d.dq - c.dx).norm(), 1e-13);
      EXPECT_LT((J.bottomRows<3>() * d.dq).norm(), 1e-13);
      path.evaluateSecondOrder(s, d2);
      EXPECT_EQ(d2.q, d.q);
      EXPECT_EQ(d2.dq, d.dq);
      EXPECT_EQ(d2.ddq, d.ddq);
    }
  }
}

// CartesianPath::rotationVector against Eigen's AngleAxis over random axes and angles from 1e-15
// to pi - 1e-3, on both sides of its small-angle switch (1e-4 rad): the same vector to rounding,
// ~1e-16 absolute (the matrix entries' rounding) plus 1e-15 relative.
TEST(CartesianPath, RotationVectorIsAngleAxisToRounding) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> U(-1.0, 1.0), E(-15.0, std::log10(M_PI - 1e-3));
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d axis = Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized();
    const double angle = std::pow(10.0, trial % 4 == 0 ? std::log10(1e-4) + 0.01 * U(rng) : E(rng));
    const Eigen::Matrix3d M = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    const Eigen::AngleAxisd aa(M);
    const Eigen::Vector3d ref = aa.angle() * aa.axis(), rv = CartesianPath::rotationVector(M);
    EXPECT_LT((rv - ref).norm(), 4e-16 + 1e-15 * angle) << "angle " << angle;
    EXPECT_LT((rv - angle * axis).norm(), 4e-16 + 1e-15 * angle) << "angle " << angle;
  }
}

// A reference for CartesianPath::evaluate at one s, by another route: Newton on the full 6-row
// task (position and the seed's orientation) iterated from a perturbed start to its rounding floor
// with Eigen's FullPivLU, then q', q'', q''' by the tool-jet drifts (Kinematics::toolJet, not the
// path's J' q' rule) with the Jacobian taken at the reference q.
void referenceEvaluate(const Kinematics& kin, const ToolCurve& curve, const Eigen::Matrix3d& R_target, double s,
                       const VectorXd& start, PathDerivatives& out) {
  CurvePoint c;
  curve.evaluate(s, c);
  VectorXd q = start;
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
  Jacobian J(6, 6);
  Eigen::Matrix<double, 6, 1> e;
  for (int it = 0; it < 12; ++it) {
    kin.toolPose(q, p, R);
    const Eigen::AngleAxisd aa(R_target * R.transpose());
    e << c.x - p, aa.angle() * aa.axis();
    kin.jacobian(q, J);
    q += Eigen::MatrixXd(J).fullPivLu().solve(Eigen::VectorXd(e));
  }
  kin.jacobian(q, J);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu{Eigen::MatrixXd(J)};
  out = PathDerivatives(6);
  out.q = q;
  e << c.dx, Eigen::Vector3d::Zero();
  out.dq = lu.solve(Eigen::VectorXd(e));
  ToolJet jet;
  kin.toolJet(out, jet);  // q'' = q''' = 0
  e << c.ddx - jet.ddp, -jet.dw;
  out.ddq = lu.solve(Eigen::VectorXd(e));
  kin.toolJet(out, jet);  // q''' = 0
  e << c.dddx - jet.dddp, -jet.ddw;
  out.dddq = lu.solve(Eigen::VectorXd(e));
}

// Seeded random tool lines and arcs (orientation held) on the catalogue's PUMA 560 (DH rows) and
// on the Panda (URDF, the seventh joint held at 0): evaluate and evaluateSecondOrder agree with the
// reference to 1e-12 relative in q, q', q'', q''' (the reference's own rounding is ~|J^-1| 1e-16
// relative, |J^-1| <= 20 with the margin 0.05 asked for here), evaluateSecondOrder is evaluate
// without q''' bit for bit, q(s) does not depend on the previous call, and the derivatives match
// finite differences.
TEST(CartesianPath, RandomToolPathsAgreeWithNewtonToConvergenceAndToolJetDrifts) {
  const PathProblem puma = loadProblem("puma560-tool-line");
  const SerialChain panda = [] {
    // The Panda's seven joints with the last held at 0 (its fixed transform folded into the tool).
    SerialChainSpec spec = chainFromUrdf(catalogueDir() + "/../robots/panda.urdf", "panda_link0", "panda_link8");
    const SerialJoint last = spec.joints.back();
    spec.joints.pop_back();
    spec.tool_p = last.pre_p + last.pre_R * spec.tool_p;
    spec.tool_R = last.pre_R * spec.tool_R;
    return SerialChain(spec);
  }();
  struct Arm {
    std::string name;
    const Kinematics* kin;
    VectorXd centre;  // the seeds are centre + U(-0.4, 0.4) per joint
  };
  VectorXd puma_centre(6), panda_centre(6);
  puma_centre << 0.0, 0.8, -2.4, 0.0, 0.8, 0.0;
  panda_centre << 0.0, -0.3, 0.0, -2.0, 0.0, 1.6;
  const Arm arms[] = {{"puma560", puma.robot().kinematics(), puma_centre}, {"panda", &panda, panda_centre}};
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto unit = [&]() {
    Eigen::Vector3d v(U(rng), U(rng), U(rng));
    return Eigen::Vector3d(v.normalized());
  };
  CartesianPathOptions opt;
  opt.min_singular_value = 0.05;
  for (const Arm& arm : arms) {
    ASSERT_NE(arm.kin, nullptr);
    int made[2] = {0, 0};
    for (int attempt = 0; attempt < 60 && (made[0] < 4 || made[1] < 4); ++attempt) {
      const int kind = attempt % 2;  // 0 line, 1 arc
      if (made[kind] >= 4) continue;
      VectorXd seed = arm.centre;
      for (int i = 0; i < 6; ++i) seed[i] += 0.4 * U(rng);
      Eigen::Vector3d p0;
      Eigen::Matrix3d R0;
      arm.kin->toolPose(seed, p0, R0);
      const Eigen::Vector3d dir = unit(), normal = unit();
      const double length = 0.1 + 0.05 * U(rng), radius = 0.055 + 0.025 * U(rng), angle = 2.0 * U(rng);
      const Eigen::Vector3d e1 = (dir - dir.dot(normal) * normal).normalized();
      auto curve = [&]() -> std::unique_ptr<ToolCurve> {
        if (kind == 0) return std::make_unique<ToolLine>(p0, p0 + length * dir);
        return std::make_unique<ToolArc>(p0 - radius * e1, p0, normal, angle);
      };
      std::unique_ptr<CartesianPath> path;
      try {
        path = std::make_unique<CartesianPath>(*arm.kin, curve(), seed, opt);
      } catch (const std::invalid_argument&) {
        continue;  // near a singularity or out of reach: another draw
      }
      ++made[kind];
      SCOPED_TRACE(arm.name + " " + path->type() + " from seed attempt " + std::to_string(attempt));
      const auto tool = curve();
      PathDerivatives d(6), d2(6), ref(6), again(6);
      for (int k = 0; k <= 60; ++k) {
        const double s = k == 60 ? path->length() : path->length() * (k + 0.5 * U(rng) + 0.5) / 61.0;
        path->evaluate(s, d);
        VectorXd start = d.q;
        for (int i = 0; i < 6; ++i) start[i] += 1e-6 * U(rng);
        referenceEvaluate(*arm.kin, *tool, R0, s, start, ref);
        auto close = [](const VectorXd& a, const VectorXd& b) {
          return (a - b).lpNorm<Eigen::Infinity>() <= 1e-12 * std::max(1.0, b.lpNorm<Eigen::Infinity>());
        };
        EXPECT_TRUE(close(d.q, ref.q)) << "s = " << s << ": " << (d.q - ref.q).transpose();
        EXPECT_TRUE(close(d.dq, ref.dq)) << "s = " << s << ": " << (d.dq - ref.dq).transpose();
        EXPECT_TRUE(close(d.ddq, ref.ddq)) << "s = " << s << ": " << (d.ddq - ref.ddq).transpose();
        EXPECT_TRUE(close(d.dddq, ref.dddq)) << "s = " << s << ": " << (d.dddq - ref.dddq).transpose();
        path->evaluateSecondOrder(s, d2);
        EXPECT_EQ(d2.q, d.q);
        EXPECT_EQ(d2.dq, d.dq);
        EXPECT_EQ(d2.ddq, d.ddq);
        path->evaluate(path->length() - s, again);  // another s in between: the same bits at s
        path->evaluate(s, again);
        EXPECT_EQ(again.q, d.q);
        EXPECT_EQ(again.dddq, d.dddq);
      }
      checkPathDerivatives(*path);
    }
    EXPECT_EQ(made[0], 4) << arm.name;
    EXPECT_EQ(made[1], 4) << arm.name;
  }
}

// The kinds of path, with gravity on so that g and g' are exercised.
std::vector<std::unique_ptr<PathProblem>> samplePaths() {
  std::vector<std::unique_ptr<PathProblem>> out;
  const Planar2RParams p = someArm(9.81);
  Limits lim{VectorXd::Constant(2, -60.0), VectorXd::Constant(2, 60.0), VectorXd()};
  out.push_back(std::make_unique<PathProblem>(
      "line", std::make_unique<Planar2R>(p),
      std::make_unique<Planar2RLinePath>(p.l1, p.l2, Eigen::Vector2d(1.2, 0.3), Eigen::Vector2d(0.2, 1.1), 1), lim));
  out.push_back(std::make_unique<PathProblem>(
      "joint-line", std::make_unique<Planar2R>(p),
      std::make_unique<JointLinePath>(Eigen::Vector2d(0.1, 0.5), Eigen::Vector2d(1.2, -0.7)), lim));
  std::vector<VectorXd> w = {Eigen::Vector2d(0.0, 0.3), Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(1.3, 0.8),
                             Eigen::Vector2d(1.5, 1.6)};
  out.push_back(std::make_unique<PathProblem>("spline", std::make_unique<Planar2R>(p),
                                              std::make_unique<JointSplinePath>(w), lim));
  SplineEnds clamped{Eigen::Vector2d(0.6, -0.8), Eigen::Vector2d(0.0, 1.0)};
  out.push_back(std::make_unique<PathProblem>("clamped-spline", std::make_unique<Planar2R>(p),
                                              std::make_unique<JointSplinePath>(w, clamped), lim));
  auto arm = std::make_unique<Planar2R>(p);
  auto arc = std::make_unique<CartesianPath>(
      *arm, std::make_unique<ToolArc>(Eigen::Vector3d(0.6, 0.4, 0), Eigen::Vector3d(1.1, 0.4, 0), Eigen::Vector3d::UnitZ(), 2.0),
      elbowUp(p, Eigen::Vector2d(1.1, 0.4)));
  out.push_back(std::make_unique<PathProblem>("tool-arc", std::move(arm), std::move(arc), lim));
  return out;
}

TEST(Paths, DerivativesMatchFiniteDifferences) {
  for (const auto& prob : samplePaths()) {
    const Path& path = prob->path();
    PathDerivatives d(2), dp(2), dm(2);
    const double h = 1e-6;
    for (int k = 1; k < 40; ++k) {
      const double s = path.length() * (k + 0.31) / 41.0;
      path.evaluate(s, d);
      path.evaluate(s + h, dp);
      path.evaluate(s - h, dm);
      SCOPED_TRACE(path.type() + " at s = " + std::to_string(s));
      EXPECT_LT((d.dq - (dp.q - dm.q) / (2 * h)).norm(), 1e-7);
      EXPECT_LT((d.ddq - (dp.dq - dm.dq) / (2 * h)).norm(), 1e-6);
      EXPECT_LT((d.dddq - (dp.ddq - dm.ddq) / (2 * h)).norm(), 1e-5);
    }
  }
}

// evaluateSecondOrder of the closed-form tip line: evaluate's q, q', q'' bit for bit, and the
// link vectors taken from the tip (no trigonometry) agree with the joint angles to rounding.
TEST(Paths, TipLineSecondOrderIsEvaluateWithoutTheThirdDerivative) {
  const Planar2RParams p = someArm(0.0);
  for (int elbow : {1, -1}) {
    const Planar2RLinePath path(p.l1, p.l2, Eigen::Vector2d(1.2, 0.3), Eigen::Vector2d(-0.6, 1.1), elbow);
    PathDerivatives full(2), second(2);
    for (int k = 0; k <= 50; ++k) {
      const double s = path.length() * k / 50.0;
      path.evaluate(s, full);
      second.dddq.setConstant(7.0);
      path.evaluateSecondOrder(s, second);
      for (int i = 0; i < 2; ++i) {
        EXPECT_EQ(second.q[i], full.q[i]);
        EXPECT_EQ(second.dq[i], full.dq[i]);
        EXPECT_EQ(second.ddq[i], full.ddq[i]);
        EXPECT_EQ(second.dddq[i], 7.0);  // not written
      }
      EXPECT_EQ(full.q[1] > 0.0, elbow > 0);
    }
  }
}

// q1 comes from one atan2 (of p conj(w)) and the turn is chosen by signs: it must be the value of
// the documented two-atan2 formula, branch included, over random lines in every quadrant (many
// cross the negative x axis, where atan2(y, x) jumps by 2 pi) and both elbows.
TEST(Paths, TipLineJointAngleIsTheTwoAtan2Formula) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> R(0.0, 1.0), A(-M_PI, M_PI);
  int lines = 0, crossings = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double l1 = 0.5 + R(rng), l2 = 0.5 + R(rng);
    const double lo = std::abs(l1 - l2), hi = l1 + l2;
    auto point = [&]() {
      const double r = lo + (hi - lo) * (0.05 + 0.9 * R(rng)), a = A(rng);
      return Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    };
    const Eigen::Vector2d a = point(), b = point();
    const int elbow = trial % 2 == 0 ? 1 : -1;
    std::unique_ptr<Planar2RLinePath> path;
    try {
      path = std::make_unique<Planar2RLinePath>(l1, l2, a, b, elbow);
    } catch (const std::invalid_argument&) {
      continue;  // leaves the workspace or passes a singularity
    }
    ++lines;
    if ((a.y() > 0) != (b.y() > 0) && a.x() + (b.x() - a.x()) * (-a.y() / (b.y() - a.y())) < 0) ++crossings;
    PathDerivatives d(2);
    for (int k = 0; k <= 64; ++k) {
      const double s = path->length() * k / 64.0;
      path->evaluate(s, d);
      const Eigen::Vector2d p = a + s * (b - a).normalized();
      const double q2 = d.q[1];
      const double q1 = std::atan2(p.y(), p.x()) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
      ASSERT_NEAR(d.q[0], q1, 1e-13) << "trial " << trial << " s = " << s;
    }
  }
  EXPECT_GT(lines, 100);
  EXPECT_GT(crossings, 10);
}

// The tip line hands the robot cos and sin of q from its inverse kinematics (has_trig): they must
// be those of its q to rounding, the same from evaluate and evaluateSecondOrder, and the arm's m,
// c, g and their s-derivatives from them must be those taken of q (has_trig off) to rounding, over
// random arms (with gravity) and lines in every quadrant, both elbows.
TEST(Paths, TipLineTrigIsThatOfItsAnglesAndGivesTheSameDynamics) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> R(0.0, 1.0), A(-M_PI, M_PI);
  int lines = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Planar2RParams par;
    par.l1 = 0.5 + R(rng), par.l2 = 0.5 + R(rng), par.lc1 = par.l1 * R(rng), par.lc2 = par.l2 * R(rng);
    par.m1 = 0.5 + R(rng), par.m2 = 0.5 + R(rng), par.I1 = 0.1 * R(rng), par.I2 = 0.1 * R(rng);
    par.gravity = trial % 3 == 0 ? 0.0 : 9.81;
    const Planar2R arm(par);
    const double lo = std::abs(par.l1 - par.l2), hi = par.l1 + par.l2;
    auto point = [&]() {
      const double r = lo + (hi - lo) * (0.05 + 0.9 * R(rng)), a = A(rng);
      return Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    };
    const Eigen::Vector2d a = point(), b = point();
    std::unique_ptr<Planar2RLinePath> path;
    try {
      path = std::make_unique<Planar2RLinePath>(par.l1, par.l2, a, b, trial % 2 == 0 ? 1 : -1);
    } catch (const std::invalid_argument&) {
      continue;
    }
    ++lines;
    auto ws = arm.makeWorkspace();
    PathDerivatives d(2), d2(2);
    PathCoefficients with(2), without(2), values(2);
    for (int k = 0; k <= 32; ++k) {
      const double s = path->length() * k / 32.0;
      SCOPED_TRACE("trial " + std::to_string(trial) + " s = " + std::to_string(s));
      path->evaluate(s, d);
      path->evaluateSecondOrder(s, d2);
      ASSERT_TRUE(d.has_trig);
      ASSERT_TRUE(d2.has_trig);
      PathDerivatives by_hand;  // sized q to q''' only, as some callers do: the path sizes the rest
      by_hand.q = by_hand.dq = by_hand.ddq = by_hand.dddq = VectorXd::Zero(2);
      path->evaluate(s, by_hand);
      EXPECT_EQ(by_hand.cos_q, d.cos_q);
      EXPECT_EQ(by_hand.sin_q, d.sin_q);
      EXPECT_EQ(d2.cos_q, d.cos_q);
      EXPECT_EQ(d2.sin_q, d.sin_q);
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(d.cos_q[i], std::cos(d.q[i]), 1e-14);
        EXPECT_NEAR(d.sin_q[i], std::sin(d.q[i]), 1e-14);
      }
      arm.pathCoefficients(d, with, *ws);
      arm.pathValues(d2, values, *ws);
      PathDerivatives plain = d;
      plain.has_trig = false;
      arm.pathCoefficients(plain, without, *ws);
      EXPECT_EQ(values.m, with.m);  // values and coefficients from the same trig: bit for bit
      EXPECT_EQ(values.c, with.c);
      EXPECT_EQ(values.g, with.g);
      auto close = [](const VectorXd& x, const VectorXd& y, const char* what) {
        const double scale = 1.0 + std::max(x.lpNorm<Eigen::Infinity>(), y.lpNorm<Eigen::Infinity>());
        EXPECT_LE((x - y).lpNorm<Eigen::Infinity>(), 1e-13 * scale) << what;
      };
      close(with.m, without.m, "m");
      close(with.c, without.c, "c");
      close(with.g, without.g, "g");
      close(with.dm, without.dm, "dm");
      close(with.dc, without.dc, "dc");
      close(with.dg, without.dg, "dg");
    }
  }
  EXPECT_GT(lines, 50);
}

TEST(Paths, TipLineFollowsTheLineAtUnitSpeed) {
  const Planar2RParams p = someArm(0.0);
  const Eigen::Vector2d a(1.2, 0.3), b(0.2, 1.1);
  const Planar2RLinePath path(p.l1, p.l2, a, b, 1);
  PathDerivatives d(2);
  for (int k = 0; k <= 20; ++k) {
    const double s = path.length() * k / 20.0;
    path.evaluate(s, d);
    const Eigen::Vector2d tip(p.l1 * std::cos(d.q[0]) + p.l2 * std::cos(d.q[0] + d.q[1]),
                              p.l1 * std::sin(d.q[0]) + p.l2 * std::sin(d.q[0] + d.q[1]));
    EXPECT_LT((tip - (a + s * (b - a).normalized())).norm(), 1e-12);
    EXPECT_GT(d.q[1], 0.0);
    EXPECT_LT(d.q[1], M_PI);
    // tip velocity J q' has unit length: s is the tip's arc length
    const Eigen::Vector2d v(-p.l1 * std::sin(d.q[0]) * d.dq[0] - p.l2 * std::sin(d.q[0] + d.q[1]) * (d.dq[0] + d.dq[1]),
                            p.l1 * std::cos(d.q[0]) * d.dq[0] + p.l2 * std::cos(d.q[0] + d.q[1]) * (d.dq[0] + d.dq[1]));
    EXPECT_NEAR(v.norm(), 1.0, 1e-12);
  }
}

TEST(Paths, SplineInterpolatesWaypointsWithNaturalEnds) {
  std::vector<VectorXd> w = {Eigen::Vector2d(0.0, 0.3), Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(1.3, 0.8),
                             Eigen::Vector2d(1.5, 1.6)};
  const JointSplinePath path(w);
  PathDerivatives d(2), l(2), r(2);
  double s = 0.0;
  for (size_t k = 0; k < w.size(); ++k) {
    if (k > 0) s += (w[k] - w[k - 1]).norm();
    path.evaluate(s, d);
    EXPECT_LT((d.q - w[k]).norm(), 1e-12) << "waypoint " << k;
  }
  path.evaluate(0.0, d);
  EXPECT_LT(d.ddq.norm(), 1e-12);
  path.evaluate(path.length(), d);
  EXPECT_LT(d.ddq.norm(), 1e-12);
  for (double knot : path.breakpoints()) {  // C2 at the knots
    path.evaluate(knot - 1e-9, l);
    path.evaluate(knot + 1e-9, r);
    EXPECT_LT((l.dq - r.dq).norm(), 1e-7);
    EXPECT_LT((l.ddq - r.ddq).norm(), 1e-6);
  }
}

TEST(Paths, ClampedSplineTakesTheGivenEndTangents) {
  std::vector<VectorXd> w = {Eigen::Vector2d(0.0, 0.3), Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(1.3, 0.8),
                             Eigen::Vector2d(1.5, 1.6)};
  const Eigen::Vector2d t0(0.6, -0.8), t1(0.0, 1.0);
  const JointSplinePath path(w, SplineEnds{t0, t1});
  PathDerivatives d(2), l(2), r(2);
  path.evaluate(0.0, d);
  EXPECT_LT((d.dq - t0).norm(), 1e-12);
  EXPECT_LT((d.q - w[0]).norm(), 1e-12);
  path.evaluate(path.length(), d);
  EXPECT_LT((d.dq - t1).norm(), 1e-12);
  EXPECT_LT((d.q - w[3]).norm(), 1e-12);
  ASSERT_EQ(path.breakpoints().size(), 2u);
  for (double knot : path.breakpoints()) {  // C2 at the knots
    path.evaluate(knot - 1e-9, l);
    path.evaluate(knot + 1e-9, r);
    EXPECT_LT((l.q - r.q).norm(), 1e-8);
    EXPECT_LT((l.dq - r.dq).norm(), 1e-7);
    EXPECT_LT((l.ddq - r.ddq).norm(), 1e-6);
  }
  // One end clamped, the other natural; two waypoints with both ends clamped is a Hermite cubic.
  const JointSplinePath half(w, SplineEnds{t0, VectorXd()});
  half.evaluate(half.length(), d);
  EXPECT_LT(d.ddq.norm(), 1e-12);
  half.evaluate(0.0, d);
  EXPECT_LT((d.dq - t0).norm(), 1e-12);
  const JointSplinePath hermite({w[0], w[1]}, SplineEnds{t0, t1});
  hermite.evaluate(hermite.length(), d);
  EXPECT_LT((d.dq - t1).norm(), 1e-12);
  EXPECT_THROW(JointSplinePath(w, SplineEnds{Eigen::Vector3d(1, 2, 3), VectorXd()}), std::invalid_argument);
}

TEST(Paths, EveryPathStatesTheUnitOfS) {
  for (const auto& prob : samplePaths()) {
    EXPECT_FALSE(prob->path().parameterMeaning().empty()) << prob->name();
    const std::string unit = prob->path().parameterUnit();
    const bool tool = prob->name() == "line" || prob->name() == "tool-arc";
    EXPECT_EQ(unit, tool ? "m" : "rad") << prob->name();
  }
  EXPECT_EQ(jointSpaceUnit({"rad", "rad"}), "rad");
  EXPECT_EQ(jointSpaceUnit({"m"}), "m");
  EXPECT_EQ(jointSpaceUnit({"rad", "m", "rad"}), "rad+m (mixed)");
  EXPECT_EQ(loadProblem("point-mass").path().parameterUnit(), "m");
}

TEST(PathProblem, ReductionEqualsDirectInverseDynamics) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (const auto& prob : samplePaths()) {
    MatrixXd M(2, 2);
    VectorXd h(2), g(2);
    PathDerivatives d(2);
    for (int k = 0; k <= 10; ++k) {
      const double s = prob->length() * k / 10.0;
      const PathPoint p = prob->evaluate(s);
      prob->path().evaluate(s, d);
      const double sd = U(rng), sdd = U(rng);
      const VectorXd qd = d.dq * sd, qdd = d.dq * sdd + d.ddq * sd * sd;
      prob->robot().inertia(d.q, M);
      prob->robot().velocityProduct(d.q, qd, h);
      prob->robot().gravity(d.q, g);
      const VectorXd direct = M * qdd + h + g;
      EXPECT_LT((direct - PathProblem::torque(p, sdd, sd * sd)).norm(), 1e-12 * (1 + direct.norm()))
          << prob->name() << " s = " << s;
    }
  }
}

TEST(PathProblem, SDerivativesMatchFiniteDifferences) {
  for (const auto& prob : samplePaths()) {
    const double h = 1e-6;
    for (int k = 1; k < 30; ++k) {
      const double s = prob->length() * (k + 0.37) / 31.0;
      const PathPoint p = prob->evaluate(s), pp = prob->evaluate(s + h), pm = prob->evaluate(s - h);
      SCOPED_TRACE(prob->name() + " at s = " + std::to_string(s));
      // central differences: error ~h^2 |f'''| + 1e-16 |f| / h, well below 1e-6 here
      EXPECT_LT((p.dm - (pp.m - pm.m) / (2 * h)).norm(), 1e-6);
      EXPECT_LT((p.dc - (pp.c - pm.c) / (2 * h)).norm(), 1e-6);
      EXPECT_LT((p.dg - (pp.g - pm.g) / (2 * h)).norm(), 1e-6);
    }
  }
}

TEST(PathProblem, MaximumVelocityCurveIsTheEdgeOfFeasibility) {
  const PathProblem prob = loadProblem("two-link-line");
  auto withVel = samplePaths();
  for (int k = 0; k <= 50; ++k) {
    const double s = prob.length() * k / 50.0;
    const PathPoint p = prob.evaluate(s);
    const double b = prob.mvcSquared(p);
    ASSERT_TRUE(std::isfinite(b));
    ASSERT_GT(b, 0.0);
    EXPECT_TRUE(prob.accelBounds(p, b * (1 - 1e-9)).feasible()) << "s = " << s;
    EXPECT_FALSE(prob.accelBounds(p, b * (1 + 1e-9)).feasible()) << "s = " << s;
    const AccelBounds ab = prob.accelBounds(p, b);
    EXPECT_NEAR(ab.lo, ab.hi, 1e-8 * (1 + std::abs(ab.hi)));
  }
  // With gravity, asymmetric limits and a velocity limit.
  const Planar2RParams par = someArm(9.81);
  Limits lim{Eigen::Vector2d(-50.0, -15.0), Eigen::Vector2d(70.0, 25.0), Eigen::Vector2d(3.0, 2.5)};
  const PathProblem g("gravity", std::make_unique<Planar2R>(par),
                      std::make_unique<Planar2RLinePath>(par.l1, par.l2, Eigen::Vector2d(1.2, 0.3),
                                                         Eigen::Vector2d(0.2, 1.1), 1),
                      lim);
  for (int k = 0; k <= 50; ++k) {
    const PathPoint p = g.evaluate(g.length() * k / 50.0);
    const double b = g.mvcSquared(p);
    EXPECT_TRUE(g.accelBounds(p, b * (1 - 1e-9)).feasible());
    EXPECT_FALSE(g.accelBounds(p, b * (1 + 1e-9)).feasible());
  }
}

TEST(PathProblem, FindsZeroInertiaPoints) {
  // On the joint-space line with direction (-1, 1)/sqrt(2), m_2 = M21 q1' + M22 q2' is
  // -k cos(q2)/sqrt(2): it vanishes where q2 = pi/2.
  const Planar2RParams par = someArm(0.0);
  Limits lim{VectorXd::Constant(2, -10.0), VectorXd::Constant(2, 10.0), VectorXd()};
  const PathProblem prob("zi", std::make_unique<Planar2R>(par),
                         std::make_unique<JointLinePath>(Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(-1.0, 2.0)), lim);
  const auto zi = prob.zeroInertiaPoints();
  ASSERT_EQ(zi.size(), 1u);
  const PathPoint p = prob.evaluate(zi[0]);
  EXPECT_NEAR(p.q[1], M_PI / 2, 1e-9);
  // There joint 2 bounds s'^2 directly: c_2 b <= 10.
  EXPECT_TRUE(std::isfinite(prob.mvcSquared(p)));
  EXPECT_TRUE(loadProblem("two-link-line").zeroInertiaPoints().empty());
}

// The problem on the joint-space line through q2 = pi/2 where m_2 changes sign (FindsZeroInertiaPoints).
PathProblem zeroInertiaProblem(double gravity, Limits lim) {
  const Planar2RParams par = someArm(gravity);
  return PathProblem("zi", std::make_unique<Planar2R>(par),
                     std::make_unique<JointLinePath>(Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(-1.0, 2.0)), lim);
}

PathProblem gravityProblem(bool velocity) {
  const Planar2RParams par = someArm(9.81);
  Limits lim{Eigen::Vector2d(-50.0, -15.0), Eigen::Vector2d(70.0, 25.0),
             velocity ? VectorXd(Eigen::Vector2d(3.0, 2.5)) : VectorXd()};
  return PathProblem("gravity", std::make_unique<Planar2R>(par),
                     std::make_unique<Planar2RLinePath>(par.l1, par.l2, Eigen::Vector2d(1.2, 0.3),
                                                        Eigen::Vector2d(0.2, 1.1), 1),
                     lim);
}

// Brute force: the top vertex of the feasible (s'', b) polygon over every crossing of two of the
// 2n torque lines m_i a + c_i b + g_i = limit, kept where every torque is within its limits.
struct BruteVertex {
  double b = -1.0, a = 0.0;
};
BruteVertex bruteForceVertex(const PathProblem& prob, const PathPoint& p) {
  const int n = prob.dof();
  std::vector<std::array<double, 3>> lines;  // (m, c, limit - g)
  for (int i = 0; i < n; ++i) {
    lines.push_back({p.m[i], p.c[i], prob.limits().tau_max[i] - p.g[i]});
    lines.push_back({p.m[i], p.c[i], prob.limits().tau_min[i] - p.g[i]});
  }
  BruteVertex best;
  for (size_t u = 0; u < lines.size(); ++u)
    for (size_t v = u + 1; v < lines.size(); ++v) {
      const double det = lines[u][0] * lines[v][1] - lines[u][1] * lines[v][0];
      if (std::abs(det) < 1e-14) continue;
      const double a = (lines[u][2] * lines[v][1] - lines[u][1] * lines[v][2]) / det;
      const double b = (lines[u][0] * lines[v][2] - lines[u][2] * lines[v][0]) / det;
      bool ok = b >= 0.0;
      for (int i = 0; i < n && ok; ++i) {
        const double tau = p.m[i] * a + p.c[i] * b + p.g[i];
        const double tol = 1e-9 * prob.torqueLimitScale(i, true);
        ok = tau <= prob.limits().tau_max[i] + tol && tau >= prob.limits().tau_min[i] - tol;
      }
      if (ok && b > best.b) best = BruteVertex{b, a};
    }
  return best;
}

TEST(PathProblem, MvcPointIsTheBruteForceVertexWithItsActivePairAndSlope) {
  std::vector<PathProblem> problems;
  problems.push_back(loadProblem("two-link-line"));
  problems.push_back(gravityProblem(false));
  for (const PathProblem& prob : problems) {
    SCOPED_TRACE(prob.name());
    const double h = 1e-6 * prob.length();
    int slopes_checked = 0;
    for (int k = 1; k < 60; ++k) {
      const double s = prob.length() * (k + 0.31) / 61.0;
      const PathPoint p = prob.evaluate(s);
      const MvcPoint v = prob.mvcPoint(p);
      const BruteVertex bf = bruteForceVertex(prob, p);
      ASSERT_TRUE(v.finite()) << "s = " << s;
      EXPECT_NEAR(v.b, bf.b, 1e-10 * bf.b) << "s = " << s;
      EXPECT_NEAR(v.a, bf.a, 1e-8 * (1.0 + std::abs(bf.a))) << "s = " << s;
      EXPECT_DOUBLE_EQ(prob.mvcSquared(p), std::max(v.b, 0.0));
      // The active pair: both torques are at the stated limits at (a, b).
      ASSERT_GE(v.up_joint, 0);
      ASSERT_GE(v.lo_joint, 0);
      const VectorXd tau = PathProblem::torque(p, v.a, v.b);
      EXPECT_NEAR(tau[v.up_joint], v.up_limit, 1e-9 * std::abs(v.up_limit));
      EXPECT_NEAR(tau[v.lo_joint], v.lo_limit, 1e-9 * std::abs(v.lo_limit));
      // The slope against central differences of the vertex, where the pair does not change.
      const MvcPoint vp = prob.mvcPoint(prob.evaluate(s + h)), vm = prob.mvcPoint(prob.evaluate(s - h));
      if (vp.up_joint == v.up_joint && vm.up_joint == v.up_joint && vp.lo_joint == v.lo_joint &&
          vm.lo_joint == v.lo_joint && vp.up_limit == v.up_limit && vm.up_limit == v.up_limit) {
        ++slopes_checked;
        // error h^2 |d3b/ds3| / 6 + rounding 1e-16 b / h: ~1e-9 relative here
        EXPECT_NEAR(v.db, (vp.b - vm.b) / (2 * h), 1e-6 * (std::abs(v.db) + v.b / prob.length())) << "s = " << s;
      }
    }
    EXPECT_GT(slopes_checked, 40);
  }
}

TEST(PathProblem, VelocityCapIsTheFastestSpeedEveryJointAllows) {
  const PathProblem prob = gravityProblem(true);
  const PathProblem free = gravityProblem(false);
  for (int k = 0; k <= 40; ++k) {
    const PathPoint p = prob.evaluate(prob.length() * k / 40.0);
    const double cap = prob.velocityCapSquared(p);
    ASSERT_TRUE(std::isfinite(cap));
    // At b = cap the binding joint runs exactly at its limit and none above.
    double worst = 0.0;
    for (int i = 0; i < 2; ++i)
      worst = std::max(worst, std::abs(p.dq[i]) * std::sqrt(cap) / prob.limits().velocity_max[i]);
    EXPECT_NEAR(worst, 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(prob.mvcSquared(p), std::min(prob.mvcPoint(p).b, cap));
    EXPECT_TRUE(std::isinf(free.velocityCapSquared(p)));
  }
}

TEST(PathProblem, JointAccelBoundsAreEachJointsLimits) {
  const PathProblem prob = gravityProblem(false);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  VectorXd lo(2), hi(2), tau(2);
  for (int k = 0; k < 200; ++k) {
    const PathPoint p = prob.evaluate(prob.length() * unit(rng));
    const double b = 1.2 * prob.mvcSquared(p) * unit(rng);
    prob.jointAccelBounds(p, b, lo, hi);
    const AccelBounds ab = prob.accelBounds(p, b);
    EXPECT_EQ(ab.lo, lo.maxCoeff());
    EXPECT_EQ(ab.hi, hi.minCoeff());
    // The stated limits give the bounds.
    PathProblem::torque(p, ab.hi, b, tau);
    EXPECT_NEAR(tau[ab.hi_joint], ab.hi_limit, 1e-9 * std::abs(ab.hi_limit));
    PathProblem::torque(p, ab.lo, b, tau);
    EXPECT_NEAR(tau[ab.lo_joint], ab.lo_limit, 1e-9 * std::abs(ab.lo_limit));
    // Joint by joint: a is admissible for joint i exactly when its torque is within its limits.
    for (int t = 0; t < 10; ++t) {
      const double a = (unit(rng) - 0.5) * 4.0 * (std::abs(hi.minCoeff()) + std::abs(lo.maxCoeff()) + 1.0);
      PathProblem::torque(p, a, b, tau);
      EXPECT_EQ(tau, PathProblem::torque(p, a, b));  // the two torque variants agree
      for (int i = 0; i < 2; ++i) {
        const bool inside = tau[i] <= prob.limits().tau_max[i] && tau[i] >= prob.limits().tau_min[i];
        // a on a bound: the torque test may go either way by rounding
        const double tol = 1e-12 * (1 + std::abs(a));
        const bool tight = std::abs(a - lo[i]) < tol || std::abs(a - hi[i]) < tol;
        if (!tight) {
          EXPECT_EQ(inside, a >= lo[i] && a <= hi[i]) << "joint " << i << ", a = " << a;
        }
      }
    }
  }
  // A zero-inertia joint bounds no s'' while c b + g is within its limits, and empties the set beyond.
  const PathProblem zi =
      zeroInertiaProblem(0.0, {VectorXd::Constant(2, -10.0), VectorXd::Constant(2, 10.0), VectorXd()});
  const PathPoint p = zi.evaluate(zi.zeroInertiaPoints().at(0));
  ASSERT_TRUE(PathProblem::isZeroInertia(p, 1));
  const double b_star = 10.0 / p.c[1];
  ASSERT_GT(b_star, 0.0);
  zi.jointAccelBounds(p, 0.5 * b_star, lo, hi);
  EXPECT_TRUE(std::isinf(hi[1]) && hi[1] > 0.0 && std::isinf(lo[1]) && lo[1] < 0.0);
  zi.jointAccelBounds(p, 1.5 * b_star, lo, hi);
  EXPECT_GT(lo[1], hi[1]);
  EXPECT_FALSE(zi.accelBounds(p, 1.5 * b_star).feasible());
}

TEST(PathProblem, ZeroInertiaSingularSlopeKeepsTheLimitToFirstOrder) {
  // On the joint line with direction (1, -1.5), m_2 = (I2 + m2 lc2^2)(1 - 1.5) + m2 l1 lc2 cos(q2)
  // vanishes at cos(q2) = 0.061 / 0.216 (q2 = 1.2845); there c_2' and (with gravity) g_2' are not
  // zero, so the singular acceleration is not zero either.
  for (double gravity : {0.0, 9.81}) {
    SCOPED_TRACE("gravity " + std::to_string(gravity));
    const Planar2RParams par = someArm(gravity);
    const PathProblem prob("zi2", std::make_unique<Planar2R>(par),
                           std::make_unique<JointLinePath>(Eigen::Vector2d(0.0, 1.6), Eigen::Vector2d(0.4, 1.0)),
                           Limits{VectorXd::Constant(2, -30.0), VectorXd::Constant(2, 30.0), VectorXd()});
    const auto zs = prob.zeroInertiaSingularities();
    ASSERT_EQ(zs.size(), 1u);
    const ZeroInertiaPoint& z = zs[0];
    EXPECT_EQ(z.joint, 1);
    EXPECT_EQ(prob.zeroInertiaPoints(), std::vector<double>{z.s});
    const PathPoint p = prob.evaluate(z.s);
    EXPECT_NEAR(std::cos(p.q[1]), (0.5 * (par.I2 + par.m2 * par.lc2 * par.lc2)) / (par.m2 * par.l1 * par.lc2), 1e-9);
    EXPECT_EQ(z.limit, p.c[1] > 0.0 ? 30.0 : -30.0);
    EXPECT_NEAR(p.c[1] * z.b + p.g[1], z.limit, 1e-12 * 30.0);
    ASSERT_TRUE(std::isfinite(z.a));
    EXPECT_GT(std::abs(z.a), 1e-2);  // not trivially zero
    // Along b(s) = b* + 2 a* (s - s*) with s'' = a*, joint i's torque stays at the limit to first
    // order: its central difference (from m, c, g only, not their derivatives) vanishes, while it
    // does not for a slightly different a.
    auto tau_i = [&](double s, double a) {
      const PathPoint q = prob.evaluate(s);
      return q.m[1] * a + q.c[1] * (z.b + 2.0 * a * (s - z.s)) + q.g[1];
    };
    const double h = 1e-5, a_off = 1.01 * z.a + 0.01;
    const double slope = (tau_i(z.s + h, z.a) - tau_i(z.s - h, z.a)) / (2 * h);
    const double off = (tau_i(z.s + h, a_off) - tau_i(z.s - h, a_off)) / (2 * h);
    // slope: O(h^2) truncation and 1e-16 * 30 / h rounding, ~1e-9
    EXPECT_LT(std::abs(slope), 1e-7) << "a* = " << z.a;
    EXPECT_GT(std::abs(off), 1e-4);
  }
}

TEST(PathProblem, TorqueViolationIsRelativeToTheViolatedLimitAndSafeAtZero) {
  const Planar2RParams par = someArm(0.0);
  Limits lim{Eigen::Vector2d(-40.0, 0.0), Eigen::Vector2d(20.0, 10.0), VectorXd()};
  const PathProblem prob("v", std::make_unique<Planar2R>(par),
                         std::make_unique<JointLinePath>(Eigen::Vector2d(0.0, 0.5), Eigen::Vector2d(0.5, 0.5)), lim);
  EXPECT_EQ(prob.torqueViolation(0, 0.0), 0.0);
  EXPECT_EQ(prob.torqueViolation(0, 20.0), 0.0);
  EXPECT_EQ(prob.torqueViolation(0, -40.0), 0.0);
  EXPECT_DOUBLE_EQ(prob.torqueViolation(0, 21.0), 1.0 / 20.0);
  EXPECT_DOUBLE_EQ(prob.torqueViolation(0, -42.0), 2.0 / 40.0);
  // Joint 1's lower limit is 0: measured against 1e-3 of its largest limit magnitude (10).
  EXPECT_DOUBLE_EQ(prob.torqueLimitScale(1, false), PathProblem::kTorqueScaleFloorRel * 10.0);
  EXPECT_DOUBLE_EQ(prob.torqueViolation(1, -0.005), 0.005 / (PathProblem::kTorqueScaleFloorRel * 10.0));
  EXPECT_DOUBLE_EQ(prob.torqueViolation(1, 10.5), 0.05);
}

TEST(PathProblem, RejectsLimitsThatCannotHoldTheArm) {
  const Planar2RParams par = someArm(9.81);
  Limits lim{VectorXd::Constant(2, -1.0), VectorXd::Constant(2, 1.0), VectorXd()};
  const PathProblem prob("weak", std::make_unique<Planar2R>(par),
                         std::make_unique<JointLinePath>(Eigen::Vector2d(0.0, 0.5), Eigen::Vector2d(0.5, 0.5)), lim);
  EXPECT_THROW(prob.checkHoldable(), std::invalid_argument);
}

}  // namespace
}  // namespace tebench
