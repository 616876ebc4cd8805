// Serial chains read from URDF files (parsed by urdfdom; its types stay in urdf_chain.cpp).
#pragma once

#include <string>

#include "problems/serial_chain.h"

namespace tebench {

// The chain of joints from link `base` to link `tip` of the URDF file `filename`. Revolute and
// continuous joints become revolute joints, prismatic ones prismatic; fixed joints fold into the
// next joint's fixed transform (or, after the last moving joint, into the tool frame), and the
// inertia of a link attached by a fixed joint is added to the body it is fixed to. Links fixed to
// the base do not move and are ignored. Gravity is left at the SerialChainSpec default.
// Throws std::invalid_argument naming the file, the link or joint and the value for: a file that
// cannot be read or parsed, an unknown link, a tip that does not descend from base, a joint type
// other than those, a negative mass, an inertia tensor that is not positive semidefinite, and a
// moving link with a branch that carries mass or joints (not a serial chain).
SerialChainSpec chainFromUrdf(const std::string& filename, const std::string& base, const std::string& tip);

}  // namespace tebench
