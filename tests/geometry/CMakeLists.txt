jig_test(geometry_tests
  SOURCES test_polygon.cpp test_predicates.cpp test_contact.cpp test_scene.cpp test_real.cpp test_simplify.cpp
  LIBS jig::geometry)
