# Joint and support kinds (docs/theory.md §5), compiled into ancfdae::engine.
target_sources(ancfdae_engine PRIVATE
  common.cpp
  linear_constraint.cpp
  clamp.cpp
  spherical_to_ground.cpp
  roller.cpp
  torsion_lock.cpp
  revolute_to_ground.cpp
  node_spherical.cpp
  node_weld.cpp
  prescribed_motion.cpp
  joints.cpp
  force_elements.cpp
)
