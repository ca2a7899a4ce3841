# Tests of constraints/ (one test file per kind, plus the shared finite-difference harness).
target_sources(ancfdae_tests PRIVATE
  clamp_test.cpp
  spherical_to_ground_test.cpp
  roller_test.cpp
  torsion_lock_test.cpp
  revolute_to_ground_test.cpp
  node_spherical_test.cpp
  node_weld_test.cpp
  prescribed_motion_test.cpp
  constraint_kinds_test.cpp
  joints_test.cpp
  force_elements_test.cpp
)
