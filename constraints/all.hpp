// Every joint and support kind (docs/theory.md §5.2), for code that builds constraints by kind.
#pragma once

#include "constraints/clamp.hpp"
#include "constraints/joints.hpp"
#include "constraints/node_spherical.hpp"
#include "constraints/node_weld.hpp"
#include "constraints/prescribed_motion.hpp"
#include "constraints/revolute_to_ground.hpp"
#include "constraints/roller.hpp"
#include "constraints/spherical_to_ground.hpp"
#include "constraints/torsion_lock.hpp"
