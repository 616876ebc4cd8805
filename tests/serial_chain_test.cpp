// The serial chain's recursive dynamics and kinematics against independent references: KDL (an
// independent RNEA, composite-body inertia, Coriolis and gravity), the planar2r closed form,
// central finite differences for every derivative, and the explicit PUMA 560 model of
// Armstrong, Khatib & Burdick (1986).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>

#include "problems/paths.h"
#include "problems/planar2r.h"
#include "problems/problem_file.h"
#include "problems/serial_chain.h"
#include "problems/urdf_chain.h"
#include "tests/testing/kinematics_check.h"

namespace tebench {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// A random chain: random fixed frames, axes, joint types and inertial data (seeded).
SerialChainSpec randomSpec(int n, unsigned seed, bool prismatic = true, bool motors = true) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.2, 2.0);
  SerialChainSpec spec;
  for (int i = 0; i < n; ++i) {
    SerialJoint j;
    j.type = prismatic && u(rng) > 0.4 ? SerialJoint::Type::kPrismatic : SerialJoint::Type::kRevolute;
    j.pre_R = randomRotation(rng);
    j.pre_p = Vector3d(u(rng), u(rng), u(rng)) * 0.5;
    j.axis = Vector3d(u(rng), u(rng), u(rng)).normalized();
    j.mass = pos(rng);
    j.com = Vector3d(u(rng), u(rng), u(rng)) * 0.3;
    const Matrix3d R = randomRotation(rng);
    j.inertia = R * Vector3d(pos(rng), pos(rng), pos(rng)).asDiagonal() * R.transpose() * 0.1;
    j.motor_inertia = motors ? 0.5 * pos(rng) : 0.0;
    spec.joints.push_back(j);
  }
  spec.gravity = Vector3d(0.3, -1.2, -9.81);
  spec.tool_R = randomRotation(rng);
  spec.tool_p = Vector3d(0.1, -0.2, 0.3);
  return spec;
}

// The same chain with every axis along z (the DH convention): the path route has its own
// branch for z axes (problems/serial_chain.cpp, pathPasses).
SerialChainSpec withZAxes(SerialChainSpec spec) {
  for (SerialJoint& j : spec.joints) j.axis = Vector3d::UnitZ();
  return spec;
}

KDL::Vector kv(const Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }
KDL::Rotation kr(const Matrix3d& R) {
  return KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
}

// The same chain in KDL: segment i's joint sits at pre_p with axis pre_R * axis (parent
// coordinates), and its tip frame is (pre_R, pre_p), so the segment's pose is pre * motion(q) and
// its inertia lives in J_i. The tool is a last fixed segment.
KDL::Chain toKdl(const SerialChainSpec& spec) {
  KDL::Chain chain;
  for (const SerialJoint& j : spec.joints) {
    const auto type = j.type == SerialJoint::Type::kRevolute ? KDL::Joint::RotAxis : KDL::Joint::TransAxis;
    const KDL::Joint joint(j.name, kv(j.pre_p), kv(j.pre_R * j.axis), type, 1.0, 0.0, j.motor_inertia);
    const KDL::RotationalInertia I(j.inertia(0, 0), j.inertia(1, 1), j.inertia(2, 2), j.inertia(0, 1),
                                   j.inertia(0, 2), j.inertia(1, 2));
    chain.addSegment(KDL::Segment(joint, KDL::Frame(kr(j.pre_R), kv(j.pre_p)),
                                  KDL::RigidBodyInertia(j.mass, kv(j.com), I)));
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame(kr(spec.tool_R), kv(spec.tool_p))));
  return chain;
}

VectorXd randomVector(int n, std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

KDL::JntArray ka(const VectorXd& v) {
  KDL::JntArray a(static_cast<unsigned>(v.size()));
  a.data = v;
  return a;
}

TEST(SerialChain, RneaAndMatricesAgreeWithKdl) {
  for (int n : {1, 2, 3, 6, 7}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const SerialChainSpec spec = randomSpec(n, seed * 17u + static_cast<unsigned>(n));
      const SerialChain chain(spec);
      const KDL::Chain kc = toKdl(spec);
      KDL::ChainIdSolver_RNE id(kc, kv(spec.gravity));
      KDL::ChainDynParam dyn(kc, kv(spec.gravity));
      std::mt19937 rng(seed);
      for (int trial = 0; trial < 5; ++trial) {
        const VectorXd q = randomVector(n, rng, 3.0), v = randomVector(n, rng, 2.0), a = randomVector(n, rng, 2.0);
        VectorXd tau(n);
        chain.inverseDynamics(q, v, a, tau);
        KDL::JntArray kt(static_cast<unsigned>(n));
        KDL::Wrenches f_ext(kc.getNrOfSegments(), KDL::Wrench::Zero());
        ASSERT_GE(id.CartToJnt(ka(q), ka(v), ka(a), f_ext, kt), 0);
        EXPECT_LE((tau - kt.data).norm(), 1e-12 * (1.0 + kt.data.norm())) << "n = " << n << " seed " << seed;

        MatrixXd M(n, n);
        chain.inertia(q, M);
        KDL::JntSpaceInertiaMatrix kM(static_cast<unsigned>(n));
        ASSERT_GE(dyn.JntToMass(ka(q), kM), 0);
        EXPECT_LE((M - kM.data).norm(), 1e-12 * (1.0 + kM.data.norm())) << "n = " << n;
        VectorXd h(n), g(n);
        chain.velocityProduct(q, v, h);
        chain.gravity(q, g);
        KDL::JntArray kh(static_cast<unsigned>(n)), kg(static_cast<unsigned>(n));
        ASSERT_GE(dyn.JntToCoriolis(ka(q), ka(v), kh), 0);
        ASSERT_GE(dyn.JntToGravity(ka(q), kg), 0);
        EXPECT_LE((h - kh.data).norm(), 1e-12 * (1.0 + kh.data.norm())) << "n = " << n;
        EXPECT_LE((g - kg.data).norm(), 1e-12 * (1.0 + kg.data.norm())) << "n = " << n;
        // M symmetric (exactly, by construction) and positive definite.
        EXPECT_EQ((M - M.transpose()).norm(), 0.0);
        EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(M).eigenvalues().minCoeff(), 0.0);

        // Kinematics: tool pose and geometric Jacobian (reference point: the tool origin).
        Vector3d p;
        Matrix3d R;
        chain.toolPose(q, p, R);
        KDL::Frame kf;
        ASSERT_GE(KDL::ChainFkSolverPos_recursive(kc).JntToCart(ka(q), kf), 0);
        const Vector3d kp(kf.p.x(), kf.p.y(), kf.p.z());
        Matrix3d kR;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) kR(r, c) = kf.M(r, c);
        EXPECT_LE((p - kp).norm(), 1e-12);
        EXPECT_LE((R - kR).norm(), 1e-12);
        Jacobian J(6, n);
        chain.jacobian(q, J);
        KDL::Jacobian kJ(static_cast<unsigned>(n));
        ASSERT_GE(KDL::ChainJntToJacSolver(kc).JntToJac(ka(q), kJ), 0);
        EXPECT_LE((J - kJ.data).norm(), 1e-12 * (1.0 + kJ.data.norm()));
      }
    }
  }
}

// chainFromDH against KDL's own DH frames (KDL::Frame::DH, Frame::DH_Craig1989), with revolute
// and prismatic rows and inertial data given in the DH link frames, as a problem file does.
TEST(SerialChain, DhRowsAgreeWithKdlDhFrames) {
  for (bool modified : {false, true}) {
    std::mt19937 rng(modified ? 2u : 1u);
    std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.2, 2.0);
    const int n = 6;
    std::vector<DHRow> rows(n);
    KDL::Chain kc;
    for (auto& r : rows) {
      r.a = u(rng);
      r.alpha = 3 * u(rng);
      r.d = u(rng);
      r.theta = 3 * u(rng);
      r.prismatic = u(rng) > 0.5;
      r.mass = pos(rng);
      r.com = Vector3d(u(rng), u(rng), u(rng)) * 0.3;
      const Matrix3d R = randomRotation(rng);
      r.inertia = R * Vector3d(pos(rng), pos(rng), pos(rng)).asDiagonal() * R.transpose() * 0.1;
      r.motor_inertia = 0.3 * pos(rng);
      const KDL::RotationalInertia I(r.inertia(0, 0), r.inertia(1, 1), r.inertia(2, 2), r.inertia(0, 1),
                                     r.inertia(0, 2), r.inertia(1, 2));
      const KDL::RigidBodyInertia body(r.mass, kv(r.com), I);
      if (!modified) {
        // The joint moves about (along) z of the previous frame, then Rz(theta) Tz(d) Tx(a) Rx(alpha).
        const KDL::Joint j("j", r.prismatic ? KDL::Joint::TransZ : KDL::Joint::RotZ, 1.0, 0.0, r.motor_inertia);
        kc.addSegment(KDL::Segment(j, KDL::Frame::DH(r.a, r.alpha, r.d, r.theta), body));
      } else {
        // Rx(alpha) Tx(a), then the joint about (along) that frame's z, then Rz(theta) Tz(d).
        const KDL::Vector origin(r.a, 0.0, 0.0);
        const KDL::Vector axis = KDL::Rotation::RotX(r.alpha) * KDL::Vector(0, 0, 1);
        const KDL::Joint j("j", origin, axis, r.prismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis, 1.0, 0.0,
                           r.motor_inertia);
        kc.addSegment(KDL::Segment(j, KDL::Frame::DH_Craig1989(r.a, r.alpha, r.d, r.theta), body));
      }
    }
    const Vector3d gravity(0.0, 0.0, -9.81);
    const SerialChain chain(chainFromDH(rows, modified, gravity));
    KDL::ChainIdSolver_RNE id(kc, kv(gravity));
    for (int trial = 0; trial < 5; ++trial) {
      const VectorXd q = randomVector(n, rng, 2.0), v = randomVector(n, rng), a = randomVector(n, rng);
      VectorXd tau(n);
      chain.inverseDynamics(q, v, a, tau);
      KDL::JntArray kt(n);
      KDL::Wrenches f_ext(kc.getNrOfSegments(), KDL::Wrench::Zero());
      ASSERT_GE(id.CartToJnt(ka(q), ka(v), ka(a), f_ext, kt), 0);
      EXPECT_LE((tau - kt.data).norm(), 1e-12 * (1.0 + kt.data.norm())) << (modified ? "modified" : "standard");
      Vector3d p;
      Matrix3d R;
      chain.toolPose(q, p, R);
      KDL::Frame kf;
      ASSERT_GE(KDL::ChainFkSolverPos_recursive(kc).JntToCart(ka(q), kf), 0);
      EXPECT_LE((p - Vector3d(kf.p.x(), kf.p.y(), kf.p.z())).norm(), 1e-12);
    }
  }
}

// A smooth path with exact derivatives: q_i(s) = A_i sin(w_i s + p_i) + B_i s.
class SinePath final : public Path {
 public:
  SinePath(int n, unsigned seed) : A_(n), w_(n), p_(n), B_(n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.3, 1.5);
    for (int i = 0; i < n; ++i) {
      A_[i] = u(rng);
      w_[i] = u(rng);
      p_[i] = 2.0 * u(rng);
      B_[i] = u(rng) - 0.9;
    }
  }
  int dof() const override { return static_cast<int>(A_.size()); }
  std::string type() const override { return "sine"; }
  double length() const override { return 2.0; }
  std::string parameterUnit() const override { return "rad"; }
  std::string parameterMeaning() const override { return "s = a test parameter of a sum of sines per joint"; }
  void evaluate(double s, PathDerivatives& o) const override {
    for (int i = 0; i < dof(); ++i) {
      const double x = w_[i] * s + p_[i], sn = std::sin(x), cs = std::cos(x), w = w_[i];
      o.q[i] = A_[i] * sn + B_[i] * s;
      o.dq[i] = A_[i] * w * cs + B_[i];
      o.ddq[i] = -A_[i] * w * w * sn;
      o.dddq[i] = -A_[i] * w * w * w * cs;
    }
  }

 private:
  VectorXd A_, w_, p_, B_;
};

PathCoefficients coefficientsAt(const RobotModel& robot, const Path& path, double s) {
  const int n = robot.dof();
  PathDerivatives d(n);
  path.evaluate(s, d);
  PathCoefficients out(n);
  auto ws = robot.makeWorkspace();
  robot.pathCoefficients(d, out, *ws);
  return out;
}

TEST(SerialChain, PathCoefficientsMatchTheMatrixRouteAndFiniteDifferences) {
  for (int k = 0; k < 10; ++k) {
    const int n = std::array{1, 2, 3, 6, 7}[static_cast<size_t>(k % 5)];
    const bool z = k >= 5;  // the second round with every axis along z
    const SerialChainSpec spec = randomSpec(n, 100u + static_cast<unsigned>(n));
    const SerialChain chain(z ? withZAxes(spec) : spec);
    const SinePath path(n, 7u * static_cast<unsigned>(n));
    PathDerivatives d(n);
    PathCoefficients rnea(n), matrix(n);
    auto ws = chain.makeWorkspace();
    auto mws = chain.RobotModel::makeWorkspace();
    for (double s : {0.1, 0.7, 1.3, 1.9}) {
      path.evaluate(s, d);
      chain.pathCoefficients(d, rnea, *ws);
      chain.RobotModel::pathCoefficients(d, matrix, *mws);
      const double scale = 1.0 + rnea.m.norm() + rnea.c.norm() + rnea.g.norm();
      for (const auto& [a, b] : {std::pair{&rnea.m, &matrix.m}, {&rnea.c, &matrix.c}, {&rnea.g, &matrix.g},
                                 {&rnea.dm, &matrix.dm}, {&rnea.dc, &matrix.dc}, {&rnea.dg, &matrix.dg}})
        EXPECT_LE((*a - *b).norm(), 1e-12 * scale) << "n = " << n << " s = " << s;
      // Central differences, h = 1e-5: truncation ~h^2 |x'''| ~ 1e-10, rounding ~1e-16 |x| / h.
      const double h = 1e-5;
      const PathCoefficients p = coefficientsAt(chain, path, s + h), m = coefficientsAt(chain, path, s - h);
      EXPECT_LE(((p.m - m.m) / (2 * h) - rnea.dm).norm(), 1e-7 * scale) << "n = " << n;
      EXPECT_LE(((p.c - m.c) / (2 * h) - rnea.dc).norm(), 1e-7 * scale) << "n = " << n;
      EXPECT_LE(((p.g - m.g) / (2 * h) - rnea.dg).norm(), 1e-7 * scale) << "n = " << n;
      // The coefficients themselves: tau = m s'' + c s'^2 + g is ID along q(s) at any (s', s'').
      const double sd = 0.7, sdd = -1.3;
      VectorXd tau(n);
      chain.inverseDynamics(d.q, d.dq * sd, d.ddq * sd * sd + d.dq * sdd, tau);
      EXPECT_LE((tau - (rnea.m * sdd + rnea.c * sd * sd + rnea.g)).norm(), 1e-12 * scale);
    }
  }
}

// pathValues (plain doubles, or the matrix route without derivativesAlong) gives pathCoefficients'
// m, c, g (the chain's bit for bit, with general and with z axes) and marks the derivatives as not
// computed, for the chain and for the default route.
TEST(SerialChain, PathValuesAreThePathCoefficientsWithoutDerivatives) {
  for (int k = 0; k < 10; ++k) {
    const int n = std::array{1, 2, 3, 6, 7}[static_cast<size_t>(k % 5)];
    const bool z = k >= 5;  // the second round with every axis along z
    const SerialChainSpec spec = randomSpec(n, 500u + static_cast<unsigned>(n));
    const SerialChain chain(z ? withZAxes(spec) : spec);
    const SinePath path(n, 13u * static_cast<unsigned>(n));
    PathDerivatives d(n);
    PathCoefficients full(n), values(n), matrix(n), matrix_values(n);
    auto ws = chain.makeWorkspace();
    auto mws = chain.RobotModel::makeWorkspace();
    for (double s : {0.0, 0.3, 1.1, 1.7}) {
      path.evaluate(s, d);
      chain.pathCoefficients(d, full, *ws);
      chain.pathValues(d, values, *ws);
      chain.RobotModel::pathCoefficients(d, matrix, *mws);
      chain.RobotModel::pathValues(d, matrix_values, *mws);
      const double scale = 1.0 + full.m.norm() + full.c.norm() + full.g.norm();
      // The chain runs one template on doubles and on dual numbers: the value parts bit for bit.
      for (const auto& [a, b] : {std::pair{&values.m, &full.m}, {&values.c, &full.c}, {&values.g, &full.g}})
        for (int i = 0; i < a->size(); ++i)
          EXPECT_EQ((*a)[i], (*b)[i]) << "n = " << n << " z = " << z << " s = " << s;
      // The one-sweep passes do rnea()'s operations: g is gravity()'s, bit for bit.
      VectorXd g(n);
      chain.gravity(d.q, g);
      for (int i = 0; i < n; ++i) EXPECT_EQ(values.g[i], g[i]) << "n = " << n << " z = " << z << " s = " << s;
      // The matrix route's values come from other operations: equal up to rounding.
      for (const auto& [a, b] : {std::pair{&matrix_values.m, &matrix.m}, {&matrix_values.c, &matrix.c},
                                 {&matrix_values.g, &matrix.g}})
        EXPECT_LE((*a - *b).norm(), 1e-14 * scale) << "n = " << n << " s = " << s;
      for (const VectorXd* v : {&values.dm, &values.dc, &values.dg, &matrix_values.dm, &matrix_values.dc,
                                &matrix_values.dg})
        EXPECT_TRUE(v->array().isNaN().all()) << "n = " << n << ": derivatives must read as not computed";
    }
  }
}

// DH chains: standard DH with zero theta offsets gives fixed frames that are rotations about x
// (first row and column exactly (1, 0, 0)), for which the path passes leave out the zero products
// (problems/serial_chain.cpp, pathToChild). Their g is still gravity()'s (the general rnea())
// bit for bit, m and c the matrix route's and tau the inverse dynamics' to rounding; with random
// offsets and modified DH the general frames are exercised on the same rows.
TEST(SerialChain, PathValuesOnDhChainsFollowRnea) {
  const double kPi = std::acos(-1.0);
  int x_frames = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.2, 2.0);
    const int n = 2 + static_cast<int>(seed % 6);
    const bool modified = seed % 3 == 0, offsets = seed % 4 == 1;
    std::vector<DHRow> rows(static_cast<size_t>(n));
    for (DHRow& r : rows) {
      const double alphas[] = {0.0, kPi / 2, -kPi / 2, kPi, u(rng)};
      r.alpha = alphas[static_cast<size_t>(std::abs(u(rng)) * 4.999)];
      r.a = 0.5 * u(rng);
      r.d = 0.5 * u(rng);
      r.theta = offsets ? u(rng) : 0.0;
      r.prismatic = u(rng) > 0.7;
      r.mass = pos(rng);
      r.com = Vector3d(u(rng), u(rng), u(rng)) * 0.3;
      const Matrix3d R = randomRotation(rng);
      r.inertia = R * Vector3d(pos(rng), pos(rng), pos(rng)).asDiagonal() * R.transpose() * 0.1;
      r.motor_inertia = 0.3 * pos(rng);
    }
    const SerialChainSpec spec = chainFromDH(rows, modified, Vector3d(0.3, -1.2, -9.81));
    for (const SerialJoint& j : spec.joints)
      if (j.pre_R(0, 0) == 1.0 && j.pre_R(0, 1) == 0.0 && j.pre_R(0, 2) == 0.0 && j.pre_R(1, 0) == 0.0 &&
          j.pre_R(2, 0) == 0.0)
        ++x_frames;
    const SerialChain chain(spec);
    const SinePath path(n, 31u * seed);
    PathDerivatives d(n);
    PathCoefficients full(n), values(n), matrix(n);
    auto ws = chain.makeWorkspace();
    auto mws = chain.RobotModel::makeWorkspace();
    for (double s : {0.0, 0.4, 1.2, 1.8}) {
      path.evaluate(s, d);
      chain.pathValues(d, values, *ws);
      chain.pathCoefficients(d, full, *ws);
      chain.RobotModel::pathCoefficients(d, matrix, *mws);
      VectorXd g(n), tau(n);
      chain.gravity(d.q, g);
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(values.g[i], g[i]) << "seed " << seed << " s = " << s;
        EXPECT_EQ(values.m[i], full.m[i]) << "seed " << seed << " s = " << s;
        EXPECT_EQ(values.c[i], full.c[i]) << "seed " << seed << " s = " << s;
      }
      const double scale = 1.0 + values.m.norm() + values.c.norm() + values.g.norm();
      EXPECT_LE((values.m - matrix.m).norm(), 1e-12 * scale) << "seed " << seed;
      EXPECT_LE((values.c - matrix.c).norm(), 1e-12 * scale) << "seed " << seed;
      EXPECT_LE((full.dm - matrix.dm).norm(), 1e-12 * scale) << "seed " << seed;
      EXPECT_LE((full.dc - matrix.dc).norm(), 1e-12 * scale) << "seed " << seed;
      EXPECT_LE((full.dg - matrix.dg).norm(), 1e-12 * scale) << "seed " << seed;
      const double sd = -0.8, sdd = 1.1;
      chain.inverseDynamics(d.q, d.dq * sd, d.ddq * sd * sd + d.dq * sdd, tau);
      EXPECT_LE((tau - (values.m * sdd + values.c * sd * sd + values.g)).norm(), 1e-12 * scale) << "seed " << seed;
      // pathTorque's pass (the path passes' frames) is the plain RNEA's bit for bit.
      VectorXd one(n), ref(n);
      PathCoefficients scratch(n);
      for (const auto& [a, b] : {std::pair{0.0, 0.0}, {1.1, 0.64}, {-2.3, 1.7}}) {
        chain.pathTorque(d, a, b, scratch, one, *ws);
        chain.inverseDynamics(d.q, d.dq * std::sqrt(b), d.dq * a + d.ddq * b, ref);
        for (int i = 0; i < n; ++i) EXPECT_EQ(one[i], ref[i]) << "seed " << seed << " s = " << s << " a = " << a;
      }
    }
  }
  EXPECT_GT(x_frames, 12);  // the rotation-about-x frames are exercised
}

// A workspace keeps the frames of the chain that made it (set once, makeWorkspace): two chains of
// the same size used in turn, each with its own workspace, give each chain's own numbers.
TEST(SerialChain, WorkspacesKeepTheirChainsFrames) {
  const int n = 5;
  const SerialChain a(randomSpec(n, 41u)), b(withZAxes(randomSpec(n, 42u)));
  auto wa = a.makeWorkspace(), wb = b.makeWorkspace();
  const SinePath path(n, 7u);
  PathDerivatives d(n);
  PathCoefficients va(n), vb(n), scratch(n);
  VectorXd ta(n), tb(n), ga(n), gb(n), ra(n), rb(n);
  for (double s : {0.1, 0.9, 1.6}) {
    path.evaluate(s, d);
    a.pathValues(d, va, *wa);
    b.pathValues(d, vb, *wb);
    a.pathTorque(d, 0.7, 0.4, scratch, ta, *wa);
    b.pathTorque(d, 0.7, 0.4, scratch, tb, *wb);
    a.gravity(d.q, ga);
    b.gravity(d.q, gb);
    a.inverseDynamics(d.q, d.dq * std::sqrt(0.4), d.dq * 0.7 + d.ddq * 0.4, ra);
    b.inverseDynamics(d.q, d.dq * std::sqrt(0.4), d.dq * 0.7 + d.ddq * 0.4, rb);
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(va.g[i], ga[i]);
      EXPECT_EQ(vb.g[i], gb[i]);
      EXPECT_EQ(ta[i], ra[i]);
      EXPECT_EQ(tb[i], rb[i]);
    }
    EXPECT_GT((ta - tb).norm(), 1e-3);  // different chains: the check above could fail
  }
}

// pathTorque (one RNEA pass at (q, q' s', q' s'' + q'' s'^2)) is m s'' + c s'^2 + g of pathValues
// to rounding, with general and z axes, prismatic joints and motors, at rest (b = 0) and moving;
// the default route is that combination bit for bit.
TEST(SerialChain, PathTorqueIsTheValuesCombination) {
  for (int k = 0; k < 10; ++k) {
    const int n = std::array{1, 2, 3, 6, 7}[static_cast<size_t>(k % 5)];
    const bool z = k >= 5;
    const SerialChainSpec spec = randomSpec(n, 900u + static_cast<unsigned>(k));
    const SerialChain chain(z ? withZAxes(spec) : spec);
    const SinePath path(n, 17u * static_cast<unsigned>(k + 1));
    PathDerivatives d(n);
    PathCoefficients values(n), scratch(n);
    VectorXd tau(n), ref(n), def(n);
    auto ws = chain.makeWorkspace();
    for (double s : {0.0, 0.5, 1.4}) {
      path.evaluate(s, d);
      chain.pathValues(d, values, *ws);
      for (const auto& [a, b] : {std::pair{0.0, 0.0}, {2.5, 0.0}, {-1.7, 0.64}, {0.3, 3.1}}) {
        chain.pathTorque(d, a, b, scratch, tau, *ws);
        // The one pass is the plain RNEA at (q, q' s', q' s'' + q'' s'^2) bit for bit.
        chain.inverseDynamics(d.q, d.dq * std::sqrt(b), d.dq * a + d.ddq * b, ref);
        for (int i = 0; i < n; ++i) EXPECT_EQ(tau[i], ref[i]) << "n = " << n << " s = " << s << " a = " << a;
        ref = values.m * a + values.c * b + values.g;
        EXPECT_LE((tau - ref).norm(), 1e-13 * (1.0 + ref.norm() + values.m.norm() + values.c.norm()))
            << "n = " << n << " s = " << s << " a = " << a << " b = " << b;
        // The default (through the chain's pathValues, its workspace): the combination itself.
        chain.RobotModel::pathTorque(d, a, b, scratch, def, *ws);
        for (int i = 0; i < n; ++i) EXPECT_EQ(def[i], ref[i]);
      }
    }
  }
}

TEST(SerialChain, ToolJetMatchesFiniteDifferencesAndTheJacobian) {
  for (int n : {2, 3, 6, 7}) {
    const SerialChain chain(randomSpec(n, 300u + static_cast<unsigned>(n)));
    const SinePath path(n, 11u * static_cast<unsigned>(n));
    auto jet = [&](double s) {
      PathDerivatives d(n);
      path.evaluate(s, d);
      ToolJet j;
      chain.toolJet(d, j);
      return j;
    };
    for (double s : {0.2, 1.1, 1.8}) {
      const ToolJet j = jet(s);
      PathDerivatives d(n);
      path.evaluate(s, d);
      Vector3d p;
      Matrix3d R;
      chain.toolPose(d.q, p, R);
      EXPECT_LE((j.p - p).norm(), 1e-14);
      EXPECT_LE((j.R - R).norm(), 1e-14);
      // x' = J q' exactly.
      Jacobian J(6, n);
      chain.jacobian(d.q, J);
      const Eigen::Matrix<double, 6, 1> twist = J * d.dq;
      EXPECT_LE((twist.head<3>() - j.dp).norm(), 1e-12);
      EXPECT_LE((twist.tail<3>() - j.w).norm(), 1e-12);
      const double h = 1e-5;
      const ToolJet jp = jet(s + h), jm = jet(s - h);
      const double tol = 1e-7;  // as above: central differences of O(1) quantities with h = 1e-5
      EXPECT_LE(((jp.p - jm.p) / (2 * h) - j.dp).norm(), tol);
      EXPECT_LE(((jp.dp - jm.dp) / (2 * h) - j.ddp).norm(), tol);
      EXPECT_LE(((jp.ddp - jm.ddp) / (2 * h) - j.dddp).norm(), tol);
      // R' = [w] R
      const Matrix3d dR = (jp.R - jm.R) / (2 * h);
      const Matrix3d W = dR * j.R.transpose();
      EXPECT_LE((Vector3d(W(2, 1), W(0, 2), W(1, 0)) - j.w).norm(), tol);
      EXPECT_LE(((jp.w - jm.w) / (2 * h) - j.dw).norm(), tol);
      EXPECT_LE(((jp.dw - jm.dw) / (2 * h) - j.ddw).norm(), tol);
    }
  }
}

// The inverse-kinematics shortcuts give the functions' numbers bit for bit, on chains with
// prismatic joints and general axes and on the same chains with z axes (the rotation's own branch):
// poseAndJacobian = (toolPose, jacobian), toolJetSecondOrder = toolJet without p''' and w''.
TEST(SerialChain, KinematicsShortcutsGiveTheSameNumbers) {
  for (int n : {2, 3, 6, 7})
    for (bool z_axes : {false, true}) {
      const SerialChainSpec spec = randomSpec(n, 400u + static_cast<unsigned>(n));
      const SerialChain chain(z_axes ? withZAxes(spec) : spec);
      const SinePath path(n, 13u * static_cast<unsigned>(n));
      for (double s : {0.3, 0.9, 1.7}) {
        SCOPED_TRACE("n = " + std::to_string(n) + (z_axes ? " z axes" : "") + " s = " + std::to_string(s));
        PathDerivatives d(n);
        path.evaluate(s, d);
        testing::expectKinematicsShortcutsExact(chain, d);
      }
    }
}

// The planar two-link arm as standard DH rows: a = l_i, alpha = 0, centre of mass at
// (lc_i - l_i, 0, 0) in the link's DH frame (which sits at the link's far end), gravity along -y.
SerialChainSpec planarSpec(const Planar2RParams& p) {
  std::vector<DHRow> rows(2);
  const double l[2] = {p.l1, p.l2}, lc[2] = {p.lc1, p.lc2}, m[2] = {p.m1, p.m2}, I[2] = {p.I1, p.I2};
  for (size_t i = 0; i < 2; ++i) {
    rows[i].a = l[i];
    rows[i].mass = m[i];
    rows[i].com = Vector3d(lc[i] - l[i], 0.0, 0.0);
    rows[i].inertia = Vector3d(0.01, 0.02, I[i]).asDiagonal();  // only Izz enters a planar motion
  }
  return chainFromDH(rows, false, Vector3d(0.0, -p.gravity, 0.0));
}

TEST(SerialChain, ReproducesThePlanar2RClosedForm) {
  Planar2RParams p;
  p.l1 = 1.1;
  p.l2 = 0.8;
  p.lc1 = 0.45;
  p.lc2 = 0.35;
  p.m1 = 1.7;
  p.m2 = 0.9;
  p.I1 = 0.08;
  p.I2 = 0.05;
  p.gravity = 9.81;
  const Planar2R ref(p);
  const SerialChain chain(planarSpec(p));
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = randomVector(2, rng, 3.0), v = randomVector(2, rng, 2.0), dq = randomVector(2, rng);
    MatrixXd M(2, 2), Mr(2, 2), dM(2, 2), dMr(2, 2);
    VectorXd h(2), hr(2), g(2), gr(2), dh(2), dhr(2), dg(2), dgr(2);
    chain.inertia(q, M);
    ref.inertia(q, Mr);
    chain.velocityProduct(q, v, h);
    ref.velocityProduct(q, v, hr);
    chain.gravity(q, g);
    ref.gravity(q, gr);
    chain.derivativesAlong(q, v, dq, dM, dh, dg);
    ref.derivativesAlong(q, v, dq, dMr, dhr, dgr);
    EXPECT_LE((M - Mr).norm(), 1e-12);
    EXPECT_LE((h - hr).norm(), 1e-12);
    EXPECT_LE((g - gr).norm(), 1e-12);
    EXPECT_LE((dM - dMr).norm(), 1e-12);
    EXPECT_LE((dh - dhr).norm(), 1e-12);
    EXPECT_LE((dg - dgr).norm(), 1e-12);
  }
  const SinePath path(2, 3);
  for (double s : {0.0, 0.5, 1.5, 2.0}) {
    const PathCoefficients a = coefficientsAt(chain, path, s), b = coefficientsAt(ref, path, s);
    EXPECT_LE((a.m - b.m).norm() + (a.c - b.c).norm() + (a.g - b.g).norm(), 1e-12) << s;
    EXPECT_LE((a.dm - b.dm).norm() + (a.dc - b.dc).norm() + (a.dg - b.dg).norm(), 1e-12) << s;
  }
  EXPECT_EQ(chain.taskDimension(), 2);
}

// Armstrong, Khatib & Burdick (1986): modified DH rows and inertial data of their PUMA 560 model
// (../shared/design/puma560.md), without motor inertia.
SerialChainSpec akbPuma() {
  const double h = M_PI / 2;
  const double d[6] = {0, 0.2435, -0.0934, 0.4331, 0, 0}, a[6] = {0, 0, 0.4318, -0.0203, 0, 0},
               al[6] = {0, -h, 0, h, -h, h}, m[6] = {0, 17.4, 4.8, 0.82, 0.34, 0.09};
  const Vector3d r[6] = {{0, 0, 0}, {0.068, 0.006, -0.016}, {0, -0.070, 0.014},
                         {0, 0, -0.019}, {0, 0, 0}, {0, 0, 0.032}};
  const Vector3d I[6] = {{0, 0, 0.35}, {0.13, 0.524, 0.539}, {0.066, 0.0125, 0.066},
                         {1.8e-3, 1.8e-3, 1.3e-3}, {0.3e-3, 0.3e-3, 0.4e-3}, {0.15e-3, 0.15e-3, 0.04e-3}};
  std::vector<DHRow> rows(6);
  for (size_t i = 0; i < 6; ++i) {
    rows[i].d = d[i];
    rows[i].a = a[i];
    rows[i].alpha = al[i];
    rows[i].mass = m[i];
    rows[i].com = r[i];
    rows[i].inertia = I[i].asDiagonal();
  }
  return chainFromDH(rows, true, Vector3d(0, 0, -9.81));
}

TEST(SerialChain, PumaAgreesWithTheExplicitModelOfArmstrongKhatibBurdick) {
  const SerialChain chain(akbPuma());
  // Their gravity constants g1..g5 [N m] and the constant inertia entries they tabulate,
  // I17 = M55 and I23 = M66 [kg m^2] (without motor inertia). The published constants have three
  // significant digits, so agreement is to their rounding, 0.5 % (measured: 0.18 % of the gravity
  // torque, 0.025 % on M55, M66 exact).
  const double g1 = -37.2, g2 = -8.44, g3 = 1.02, g4 = 0.249, g5 = -0.0282, I17 = 0.000642, I23 = 0.00004;
  std::mt19937 rng(1986);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = randomVector(6, rng, 3.0);
    VectorXd g(6);
    chain.gravity(q, g);
    const double S2 = std::sin(q[1]), C2 = std::cos(q[1]), S23 = std::sin(q[1] + q[2]),
                 C23 = std::cos(q[1] + q[2]), S4 = std::sin(q[3]), C4 = std::cos(q[3]), S5 = std::sin(q[4]),
                 C5 = std::cos(q[4]);
    VectorXd ref(6);
    ref[0] = 0.0;
    ref[2] = g2 * S23 + g4 * C23 + g5 * (S23 * C5 + C23 * C4 * S5);
    ref[1] = g1 * C2 + g3 * S2 + ref[2];
    ref[3] = -g5 * S23 * S4 * S5;
    ref[4] = g5 * (C23 * S5 + S23 * C4 * C5);
    ref[5] = 0.0;
    // Per joint: 0.5 % of the constants that enter its torque (joints 1 and 6 carry none).
    const double a2 = std::abs(g2) + std::abs(g4) + std::abs(g5);
    const double tol[6] = {1e-12, 0.005 * (std::abs(g1) + std::abs(g3) + a2), 0.005 * a2, 0.005 * std::abs(g5),
                           0.005 * std::abs(g5), 1e-12};
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(g[i], ref[i], tol[i]) << "joint " << i + 1 << " at q = " << q.transpose();
    MatrixXd M(6, 6);
    chain.inertia(q, M);
    EXPECT_NEAR(M(4, 4), I17, 0.005 * I17);
    EXPECT_NEAR(M(5, 5), I23, 0.005 * I23);
  }
}

// The shipped PUMA 560 DH problem and the URDF written from the same parameters.
TEST(SerialChain, PumaUrdfAndDhDescriptionsAgree) {
  const PathProblem dh = loadProblem("puma560-joint-spline-motors");
  const PathProblem urdf = loadProblem("puma560-urdf-joint-spline");
  ASSERT_EQ(dh.dof(), 6);
  ASSERT_EQ(urdf.dof(), 6);
  const auto* kd = dh.robot().kinematics();
  const auto* ku = urdf.robot().kinematics();
  ASSERT_NE(kd, nullptr);
  ASSERT_NE(ku, nullptr);
  EXPECT_EQ(kd->taskDimension(), 6);
  for (double s = 0.0; s <= dh.length(); s += dh.length() / 7) {
    const PathPoint a = dh.evaluate(s), b = urdf.evaluate(s);
    const double scale = 1.0 + a.g.norm() + a.m.norm() + a.c.norm();
    EXPECT_LE((a.m - b.m).norm() + (a.c - b.c).norm() + (a.g - b.g).norm(), 1e-12 * scale) << s;
    EXPECT_LE((a.dm - b.dm).norm() + (a.dc - b.dc).norm() + (a.dg - b.dg).norm(), 1e-12 * scale) << s;
    Vector3d pa, pb;
    Matrix3d Ra, Rb;
    kd->toolPose(a.q, pa, Ra);
    ku->toolPose(b.q, pb, Rb);
    EXPECT_LE((pa - pb).norm() + (Ra - Rb).norm(), 1e-12);
  }
}

// The Franka Emika Panda URDF shipped in the catalogue (problems/robots/panda.urdf) against KDL
// fed directly from the publication: the modified DH table and the identified inertial parameters
// of Gaz et al. (IEEE RA-L 2019, supplementary Tables VIII-IX; authors' repository
// FrankaEmikaPandaDynModel, Load_Franka_DH.m and DynPars2VREP.m), transcribed here a second time.
// A wrong frame, sign or inertia entry in the URDF file (or in the URDF reader) shows up in M, the
// velocity product C(q, v) v, g or the flange pose.
TEST(SerialChain, PandaUrdfAgreesWithKdlFromThePublishedTables) {
  constexpr double kHalfPi = 1.5707963267948966;
  // a_{i-1}, alpha_{i-1}, d_i (Craig's convention), then mass, centre of mass, and the inertia about
  // the centre of mass in the link frame: Ixx, Ixy, Ixz, Iyy, Iyz, Izz.
  struct Row {
    double a, alpha, d, m, cx, cy, cz, ixx, ixy, ixz, iyy, iyz, izz;
  };
  const Row rows[7] = {
      {0, 0, 0.333, 4.970684, 3.875e-03, 2.081e-03, 0, 7.0337e-01, -1.3900e-04, 6.7720e-03, 7.0661e-01, 1.9169e-02,
       9.1170e-03},
      {0, -kHalfPi, 0, 0.646926, -3.141e-03, -2.872e-02, 3.495e-03, 7.9620e-03, -3.9250e-03, 1.0254e-02, 2.8110e-02,
       7.0400e-04, 2.5995e-02},
      {0, kHalfPi, 0.316, 3.228604, 2.7518e-02, 3.9252e-02, -6.6502e-02, 3.7242e-02, -4.7610e-03, -1.1396e-02,
       3.6155e-02, -1.2805e-02, 1.0830e-02},
      {0.0825, kHalfPi, 0, 3.587895, -5.317e-02, 1.04419e-01, 2.7454e-02, 2.5853e-02, 7.7960e-03, -1.3320e-03,
       1.9552e-02, 8.6410e-03, 2.8323e-02},
      {-0.0825, -kHalfPi, 0.384, 1.225946, -1.1953e-02, 4.1065e-02, -3.8437e-02, 3.5549e-02, -2.1170e-03, -4.0370e-03,
       2.9474e-02, 2.2900e-04, 8.6270e-03},
      {0, kHalfPi, 0, 1.666555, 6.0149e-02, -1.4117e-02, -1.0517e-02, 1.9640e-03, 1.0900e-04, -1.1580e-03, 4.3540e-03,
       3.4100e-04, 5.4330e-03},
      {0.088, kHalfPi, 0, 7.35522e-01, 1.0517e-02, -4.252e-03, 6.1597e-02, 1.2516e-02, -4.2800e-04, -1.1960e-03,
       1.0027e-02, -7.4100e-04, 4.8150e-03},
  };
  KDL::Chain kc;
  for (const Row& r : rows) {
    const KDL::Joint j("j", KDL::Vector(r.a, 0.0, 0.0), KDL::Rotation::RotX(r.alpha) * KDL::Vector(0, 0, 1),
                       KDL::Joint::RotAxis);
    const KDL::RigidBodyInertia body(r.m, KDL::Vector(r.cx, r.cy, r.cz),
                                     KDL::RotationalInertia(r.ixx, r.iyy, r.izz, r.ixy, r.ixz, r.iyz));
    kc.addSegment(KDL::Segment(j, KDL::Frame::DH_Craig1989(r.a, r.alpha, r.d, 0.0), body));
  }
  kc.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame(KDL::Vector(0.0, 0.0, 0.107))));

  SerialChainSpec spec =
      chainFromUrdf(catalogueDir() + "/../robots/panda.urdf", "panda_link0", "panda_link8");
  ASSERT_EQ(spec.joints.size(), 7u);
  spec.gravity = Vector3d(0.0, 0.0, -9.81);
  const SerialChain chain(spec);
  const int n = 7;
  KDL::ChainIdSolver_RNE id(kc, kv(spec.gravity));
  KDL::ChainDynParam dyn(kc, kv(spec.gravity));
  std::mt19937 rng(2019);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = randomVector(n, rng, 3.0), v = randomVector(n, rng, 2.5), a = randomVector(n, rng, 5.0);
    MatrixXd M(n, n);
    chain.inertia(q, M);
    KDL::JntSpaceInertiaMatrix kM(n);
    ASSERT_GE(dyn.JntToMass(ka(q), kM), 0);
    EXPECT_LE((M - kM.data).norm(), 1e-12 * (1.0 + kM.data.norm())) << "trial " << trial;
    VectorXd h(n), g(n), tau(n);
    chain.velocityProduct(q, v, h);
    chain.gravity(q, g);
    chain.inverseDynamics(q, v, a, tau);
    KDL::JntArray kh(n), kg(n), kt(n);
    ASSERT_GE(dyn.JntToCoriolis(ka(q), ka(v), kh), 0);
    ASSERT_GE(dyn.JntToGravity(ka(q), kg), 0);
    KDL::Wrenches f_ext(kc.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(id.CartToJnt(ka(q), ka(v), ka(a), f_ext, kt), 0);
    EXPECT_LE((h - kh.data).norm(), 1e-12 * (1.0 + kh.data.norm())) << "trial " << trial;
    EXPECT_LE((g - kg.data).norm(), 1e-12 * (1.0 + kg.data.norm())) << "trial " << trial;
    EXPECT_LE((tau - kt.data).norm(), 1e-12 * (1.0 + kt.data.norm())) << "trial " << trial;
    // The gravity load is that of a real arm: the shoulder holds tens of N m, not zero.
    EXPECT_GT(kg.data.norm(), 1.0);
    EXPECT_EQ((M - M.transpose()).norm(), 0.0);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(M).eigenvalues().minCoeff(), 0.0) << "trial " << trial;
    Vector3d p;
    Matrix3d R;
    chain.toolPose(q, p, R);
    KDL::Frame kf;
    ASSERT_GE(KDL::ChainFkSolverPos_recursive(kc).JntToCart(ka(q), kf), 0);
    EXPECT_LE((p - Vector3d(kf.p.x(), kf.p.y(), kf.p.z())).norm(), 1e-12);
  }
  // At q = 0 the arm stands upright with the flange pointing down (by hand from the DH table): the
  // flange is at (a3 + a4 + a6, 0, d1 + d3 + d5 - d_flange) = (0.088, 0, 0.926) m.
  Vector3d p0;
  Matrix3d R0;
  chain.toolPose(VectorXd::Zero(n), p0, R0);
  EXPECT_LE((p0 - Vector3d(0.088, 0.0, 0.926)).norm(), 1e-12);
}

TEST(SerialChain, RejectsBadChains) {
  SerialChainSpec spec = randomSpec(3, 1);
  EXPECT_THROW(SerialChain(SerialChainSpec{}), std::invalid_argument);
  SerialChainSpec bad = spec;
  bad.joints[1].mass = -1.0;
  EXPECT_THROW((SerialChain(bad)), std::invalid_argument);
  bad = spec;
  bad.joints[2].inertia(0, 0) = -1.0;
  EXPECT_THROW((SerialChain(bad)), std::invalid_argument);
  bad = spec;
  bad.joints[0].axis = Vector3d(0, 0, 2);
  EXPECT_THROW((SerialChain(bad)), std::invalid_argument);
  // A last joint that moves nothing makes M singular.
  bad = spec;
  bad.joints[2].mass = 0.0;
  bad.joints[2].inertia.setZero();
  bad.joints[2].motor_inertia = 0.0;
  EXPECT_THROW((SerialChain(bad)), std::invalid_argument);
}

}  // namespace
}  // namespace tebench
