// Declared capabilities (methods/common/capabilities.h): the problem attributes are computed
// right, explanations name the attribute and its value, and every method returns not_applicable
// exactly where its declaration says so, with the declared explanation as its message.
#include <gtest/gtest.h>

#include <memory>

#include "harness/registry.h"
#include "problems/paths.h"
#include "problems/planar2r.h"
#include "problems/point_mass.h"
#include "problems/problem_file.h"

namespace tebench {
namespace {

PathProblem pointMass(double gravity_force, double tau_min, bool velocity_limit) {
  Limits lim;
  lim.tau_max = VectorXd::Constant(1, 10.0);
  lim.tau_min = VectorXd::Constant(1, tau_min);
  if (velocity_limit) lim.velocity_max = VectorXd::Constant(1, 1.0);
  return PathProblem("pm", std::make_unique<PointMass>(2.0, gravity_force),
                     std::make_unique<JointLinePath>(VectorXd::Zero(1), VectorXd::Constant(1, 1.5)), lim);
}

// Joint 0 goes out and back: m_0(s) = (M q')_0 changes sign on the way.
PathProblem twoLinkOutAndBack() {
  std::vector<VectorXd> w = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.5), Eigen::Vector2d(0.0, 1.0)};
  Limits lim;
  lim.tau_max = Eigen::Vector2d(40.0, 20.0);
  lim.tau_min = -lim.tau_max;
  return PathProblem("out-and-back", std::make_unique<Planar2R>(Planar2RParams{}),
                     std::make_unique<JointSplinePath>(w), lim);
}

TEST(Capabilities, AttributesOfCatalogueProblems) {
  const ProblemAttributes pm = attributesOf(loadProblem("point-mass"));
  EXPECT_EQ(pm.problem, "point-mass");
  EXPECT_EQ(pm.dof, 1);
  EXPECT_FALSE(pm.velocity_limits);
  EXPECT_TRUE(pm.zero_inertia_points.empty());
  EXPECT_FALSE(pm.hasGravity());
  EXPECT_FALSE(pm.hasVelocityProduct());
  EXPECT_TRUE(pm.constantPositiveInertia());
  EXPECT_FALSE(pm.asymmetricLimits());
  EXPECT_DOUBLE_EQ(pm.min_inertia, 2.0);  // m = M q' = 2 kg x 1 (s is the joint coordinate)

  const ProblemAttributes tl = attributesOf(loadProblem("two-link-line"));
  EXPECT_EQ(tl.dof, 2);
  EXPECT_TRUE(tl.hasVelocityProduct());  // a Cartesian line in a 2R arm: c(s) != 0
  EXPECT_FALSE(tl.constantPositiveInertia());
}

TEST(Capabilities, AttributesSeeGravityAsymmetryVelocityLimitsAndZeroInertia) {
  const ProblemAttributes g = attributesOf(pointMass(3.0, -10.0, false));
  EXPECT_TRUE(g.hasGravity());
  EXPECT_DOUBLE_EQ(g.max_abs_gravity, 3.0);
  const ProblemAttributes a = attributesOf(pointMass(0.0, -4.0, true));
  EXPECT_TRUE(a.asymmetricLimits());
  EXPECT_DOUBLE_EQ(a.max_limit_asymmetry, 6.0);
  EXPECT_TRUE(a.velocity_limits);
  const PathProblem ob = twoLinkOutAndBack();
  const ProblemAttributes z = attributesOf(ob);
  ASSERT_FALSE(z.zero_inertia_points.empty());
  EXPECT_EQ(z.zero_inertia_points, ob.zeroInertiaPoints());
}

TEST(Capabilities, ExplanationNamesEachUnsatisfiedAttributeAndItsValue) {
  Capabilities c;
  const ProblemAttributes a = attributesOf(pointMass(3.0, -4.0, true));
  EXPECT_EQ(explainNotApplicable("m", c, a, 0.0), "");  // the defaults handle everything
  EXPECT_EQ(explainNotApplicable("m", c, a, 0.5), "");
  c.eps2_positive = false;
  c.velocity_limits = false;
  c.gravity = false;
  c.asymmetric_limits = false;
  const std::string at_zero = explainNotApplicable("m", c, a, 0.0);  // not applicable, but not for eps2
  EXPECT_NE(at_zero.find("velocity_limits = yes"), std::string::npos) << at_zero;
  EXPECT_EQ(at_zero.find("> 0"), std::string::npos) << at_zero;
  const std::string why = explainNotApplicable("m", c, a, 0.5);
  for (const char* part : {"m does not apply to problem 'pm' at eps2 = 0.5", "eps2 = 0.5 > 0", "velocity_limits = yes",
                           "max |g(s)| = 3", "max |tau_min + tau_max| = 6"})
    EXPECT_NE(why.find(part), std::string::npos) << "'" << part << "' not in: " << why;
  c = Capabilities{};
  c.eps2_zero = false;
  c.max_dof = 1;
  c.zero_inertia_points = false;
  const ProblemAttributes z = attributesOf(twoLinkOutAndBack());
  const std::string zw = explainNotApplicable("m", c, z, 0.0);
  for (const char* part : {"eps2 = 0 (", "joints = 2", "zero_inertia_points = "})
    EXPECT_NE(zw.find(part), std::string::npos) << "'" << part << "' not in: " << zw;
  EXPECT_NE(describe(c).find("eps2 > 0 only"), std::string::npos) << describe(c);
  EXPECT_NE(describe(c).find("zero-inertia points"), std::string::npos) << describe(c);
}

// Where a declaration says a method does not apply, it says so itself, in the same words.
TEST(Capabilities, EveryMethodKeepsToItsDeclaration) {
  std::vector<PathProblem> problems;
  problems.push_back(pointMass(0.0, -10.0, true));
  problems.push_back(twoLinkOutAndBack());
  problems.push_back(loadProblem("point-mass"));
  int checked = 0;
  for (const auto& info : methodRegistry()) {
    for (const auto& p : problems) {
      const ProblemAttributes a = attributesOf(p);
      for (double e : {0.0, 0.1}) {
        const std::string why = explainNotApplicable(info, a, e);
        if (why.empty()) continue;
        const Solution sol = info.make({})->solveSweep(p, {e}).front();
        EXPECT_EQ(sol.status, Status::kNotApplicable) << info.name << " on " << p.name() << " at " << e;
        EXPECT_EQ(sol.message, why);
        ++checked;
      }
    }
  }
  if (!methodRegistry().empty()) {
    EXPECT_GT(checked, 0);
  }
}

// The harness's options come from the declaration: a declared option is a documented one.
TEST(Capabilities, DeclaredHarnessOptionsAreDocumented) {
  for (const auto& info : methodRegistry()) {
    for (const std::string& opt : {info.capabilities.threads_option, info.capabilities.time_limit_option}) {
      if (opt.empty()) {
        continue;
      }
      bool documented = false;
      for (const auto& o : info.options) documented = documented || o.name == opt;
      EXPECT_TRUE(documented) << info.name << " declares option '" << opt << "' it does not document";
      EXPECT_NO_THROW(info.make({{opt, "1"}})) << info.name << ": " << opt << "=1";
    }
  }
}

}  // namespace
}  // namespace tebench
