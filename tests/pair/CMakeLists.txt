jig_test(pair_tests
  SOURCES test_match.cpp test_pair.cpp
  LIBS jig::pair jig::geometry jig::corpus)
target_link_libraries(pair_tests PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
# Internal headers of jig::pair (the matching filter and its brute-force reference).
target_include_directories(pair_tests PRIVATE ${CMAKE_SOURCE_DIR}/pair/src)
