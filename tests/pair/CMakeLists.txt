jig_test(pair_tests
  SOURCES test_match.cpp test_pair.cpp
  LIBS jig::pair jig::geometry jig::corpus)
target_link_libraries(pair_tests PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
# Internal headers of jig::pair (the matching filter and its brute-force reference).
target_include_directories(pair_tests PRIVATE ${CMAKE_SOURCE_DIR}/pair/src)

# The command as a user's script calls it, and the demo without goal.json. They share one
# working folder and run in parallel: each writes its own files.
if(TARGET jig)
  add_test(NAME pair_cli COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/pair_cli.py $<TARGET_FILE:jig> ${CMAKE_CURRENT_BINARY_DIR}/pair_cli)
  add_test(NAME pair_demo_auto_pair COMMAND sh -c
    "$<TARGET_FILE:jig> demo --auto-pair --out ${CMAKE_CURRENT_BINARY_DIR}/demo_auto 2>demo_auto_err.txt && grep -q 'insertion_guess' demo_auto_err.txt && grep -q '^check       valid' demo_auto_err.txt && grep -q '^arm         executed' demo_auto_err.txt")
  # jig scene --auto-pair from the demo's image: a scene another process plans and checks.
  set(_d ${JIG_DATASETS}/demo)
  add_test(NAME pair_scene_auto_pair COMMAND sh -c
    "$<TARGET_FILE:jig> bg learn ${_d}/background1.jpg ${_d}/background2.jpg -o bg.yml 2>/dev/null && $<TARGET_FILE:jig> calib fit ${_d}/points.json -o calib.json >/dev/null 2>&1 && $<TARGET_FILE:jig> scene ${_d}/image.jpg --background bg.yml --calib calib.json --auto-pair -o ap.json 2>scene_auto_err.txt && grep -q 'insertion_guess' scene_auto_err.txt && $<TARGET_FILE:jig> plan ap.json -o ap-plan.json 2>/dev/null && $<TARGET_FILE:jig> check ap.json ap-plan.json >/dev/null && $<TARGET_FILE:jig> scene ${_d}/image.jpg --background bg.yml --calib calib.json --auto-pair --goal ${_d}/goal.json -o x.json 2>scene_auto_err2.txt; test $? -eq 2 && grep -q 'give one of --goal, --interactive and --auto-pair' scene_auto_err2.txt && test ! -e x.json")
  set_tests_properties(pair_cli pair_demo_auto_pair pair_scene_auto_pair PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} TIMEOUT 300)
endif()
