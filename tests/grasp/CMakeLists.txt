jig_test(grasp_tests
  SOURCES test_closure.cpp test_features.cpp test_contacts.cpp test_enumerate.cpp
  LIBS jig::grasp jig::geometry)
