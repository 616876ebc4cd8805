// PointMass is header-only; this unit keeps one source per model.
#include "problems/point_mass.h"
