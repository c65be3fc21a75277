jig_test(grasp_tests
  SOURCES test_closure.cpp test_features.cpp test_contacts.cpp test_enumerate.cpp test_learning.cpp test_plan_labels.cpp
  LIBS jig::grasp jig::geometry jig::corpus)
target_link_libraries(grasp_tests PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
# Internal headers of jig::grasp (the SVM fast path's features, for test_learning.cpp).
target_include_directories(grasp_tests PRIVATE ${CMAKE_SOURCE_DIR}/grasp/src)

# The CLI's exit codes and messages (cli.md): bad input is one line on stderr, exit 2.
if(TARGET jig)
  set(_d ${JIG_DATASETS}/grasp)
  add_test(NAME grasp_cli_grasps_json COMMAND sh -c
    "out=$($<TARGET_FILE:jig> grasps ${_d}/pen_cap.json --json 2>/dev/null) && echo \"$out\" | grep -Eq '^\\{\"candidates\":[1-9][0-9]*,\"closed\":[0-9]+,\"time_ms\":[0-9.]+\\}$'")
  add_test(NAME grasp_cli_grasps_brute_same_count COMMAND sh -c
    "a=$($<TARGET_FILE:jig> grasps ${_d}/screwdriver_sheath.json --json 2>/dev/null | cut -d, -f1,2) && b=$($<TARGET_FILE:jig> grasps ${_d}/screwdriver_sheath.json --json --brute 2>/dev/null | cut -d, -f1,2) && test -n \"$a\" && test \"$a\" = \"$b\"")
  add_test(NAME grasp_cli_grasps_unassemblable COMMAND sh -c
    "$<TARGET_FILE:jig> grasps ${_d}/bad_overlap.json 2>err.txt; rc=$?; test $rc -eq 2 && test $(wc -l < err.txt) -eq 1 && grep -q 'cannot be assembled' err.txt")
  add_test(NAME grasp_cli_grasps_unknown_id COMMAND sh -c
    "$<TARGET_FILE:jig> grasps ${_d}/bad_unknown_id.json 2>err2.txt; rc=$?; test $rc -eq 2 && grep -q 'pencil' err2.txt")
  add_test(NAME grasp_cli_train_bad_csv COMMAND sh -c
    "printf 'p1x,p1y\\n1,2\\n' > bad.csv; $<TARGET_FILE:jig> train bad.csv -o m.model 2>err3.txt; rc=$?; test $rc -eq 2 && grep -q 'bad.csv:1: expected the header' err3.txt && test ! -e m.model")
  add_test(NAME grasp_cli_label_train_roundtrip COMMAND sh -c
    "$<TARGET_FILE:jig> label ${_d}/pen_cap.json ${_d}/screwdriver_sheath.json --per-scene 60 -o rt.csv 2>/dev/null && $<TARGET_FILE:jig> train rt.csv -o rt.model --folds 3 --json 2>/dev/null | grep -q '\"folds\":3' && test -s rt.model")
  add_test(NAME grasp_cli_train_poly2 COMMAND sh -c
    "$<TARGET_FILE:jig> label ${_d}/pen_cap.json --per-scene 60 --noise 0.3 --simplify 1 -o p2.csv 2>/dev/null && $<TARGET_FILE:jig> train p2.csv -o p2.model --folds 3 --kernel poly2 --c-grid 10,100 --gamma-grid 0.1 --json 2>/dev/null | grep -q '\"kernel\":\"poly2\"' && grep -q 'jig-svm/2' p2.model && $<TARGET_FILE:jig> train p2.csv -o bad.model --kernel cubic 2>err4.txt; rc=$?; test $rc -eq 2 && grep -q -- '--kernel: cubic not in' err4.txt && test ! -e bad.model")
  set_tests_properties(grasp_cli_grasps_json grasp_cli_grasps_brute_same_count grasp_cli_grasps_unassemblable
    grasp_cli_grasps_unknown_id grasp_cli_train_bad_csv grasp_cli_label_train_roundtrip grasp_cli_train_poly2
    PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} TIMEOUT 300)
endif()

# libFuzzer targets of the labels CSV and SVM model readers (-DJIG_FUZZ=ON,
# scripts/fuzz): their sources (no CGAL), instrumented, on core's (tests/core).
if(JIG_FUZZ)
  set(_grasp ${PROJECT_SOURCE_DIR}/grasp/src)
  jig_fuzz(fuzz_labels SOURCES fuzz/labels_fuzz.cpp ${_grasp}/labels.cpp ${_grasp}/features.cpp
    INCLUDES ${PROJECT_SOURCE_DIR}/grasp/include ${_grasp} ${PROJECT_SOURCE_DIR}/tests/core/fuzz
    LIBS jig_fuzz_core fmt::fmt)
  jig_fuzz(fuzz_svm SOURCES fuzz/svm_fuzz.cpp ${_grasp}/svm.cpp ${_grasp}/labels.cpp ${_grasp}/features.cpp
    INCLUDES ${PROJECT_SOURCE_DIR}/grasp/include ${_grasp} ${PROJECT_SOURCE_DIR}/tests/core/fuzz
    LIBS jig_fuzz_core libsvm::svm Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
endif()
