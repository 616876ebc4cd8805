// One prismatic joint carrying a mass m, with an optional constant force (gravity) on it:
//   m q'' + f_g = tau.  With f_g = 0 this is the rest-to-rest double integrator.
#pragma once

#include "problems/robot_model.h"

namespace tebench {

class PointMass final : public RobotModel {
 public:
  PointMass(double mass, double gravity_force) : mass_(mass), gravity_force_(gravity_force) {}
  int dof() const override { return 1; }
  std::string type() const override { return "point_mass"; }
  std::string jointUnit(int) const override { return "m"; }
  double mass() const { return mass_; }
  double gravityForce() const { return gravity_force_; }

  void inertia(const VectorXd&, MatrixXd& M) const override { M(0, 0) = mass_; }
  void velocityProduct(const VectorXd&, const VectorXd&, VectorXd& h) const override { h[0] = 0.0; }
  void gravity(const VectorXd&, VectorXd& g) const override { g[0] = gravity_force_; }
  void derivativesAlong(const VectorXd&, const VectorXd&, const VectorXd&, MatrixXd& dM,
                        VectorXd& dh, VectorXd& dg) const override {
    dM(0, 0) = 0.0;
    dh[0] = 0.0;
    dg[0] = 0.0;
  }

 private:
  double mass_;
  double gravity_force_;
};

}  // namespace tebench
