jig_test(pair_tests
  SOURCES test_match.cpp test_pair.cpp
  LIBS jig::pair jig::geometry jig::corpus)
target_link_libraries(pair_tests PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
# Internal headers of jig::pair (the matching filter and its brute-force reference).
target_include_directories(pair_tests PRIVATE ${CMAKE_SOURCE_DIR}/pair/src)

# The command as a user's script calls it, and the demo without goal.json.
if(TARGET jig)
  add_test(NAME pair_cli COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/pair_cli.py $<TARGET_FILE:jig> ${CMAKE_CURRENT_BINARY_DIR}/pair_cli)
  add_test(NAME pair_demo_auto_pair COMMAND sh -c
    "$<TARGET_FILE:jig> demo --auto-pair --out ${CMAKE_CURRENT_BINARY_DIR}/demo_auto 2>err.txt && grep -q 'insertion_guess' err.txt && grep -q '^check       valid' err.txt && grep -q '^arm         executed' err.txt")
  set_tests_properties(pair_cli pair_demo_auto_pair PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} TIMEOUT 300)
endif()
