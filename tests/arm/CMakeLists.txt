# Tests of jig::arm: protocol, parser, simulator, bus, config, kinematics,
# trajectory, executor (in-process), and `jig exec` against `jig sim` (processes).
jig_test(arm_tests
  SOURCES protocol_test.cpp parser_test.cpp sim_test.cpp bus_test.cpp config_test.cpp
          kinematics_test.cpp trajectory_test.cpp executor_test.cpp
  LIBS jig::arm Threads::Threads)
if(TARGET jig)
  jig_test(arm_cli_tests SOURCES cli_test.cpp LIBS jig::arm Threads::Threads)
  target_compile_definitions(arm_cli_tests PRIVATE JIG_BINARY="$<TARGET_FILE:jig>")
  add_dependencies(arm_cli_tests jig)
endif()

# libFuzzer target for the packet parser (clang only): -DJIG_FUZZ=ON, or scripts/fuzz-arm.
option(JIG_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(JIG_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # The parser's own sources are compiled in, so that libFuzzer's coverage instrumentation sees them.
  add_executable(fuzz_arm_parser fuzz/parser_fuzz.cpp
    ${PROJECT_SOURCE_DIR}/arm/src/parser.cpp ${PROJECT_SOURCE_DIR}/arm/src/protocol.cpp
    ${PROJECT_SOURCE_DIR}/core/src/assert.cpp)  # protocol.cpp's JIG_ASSERT
  jig_target(fuzz_arm_parser)
  target_include_directories(fuzz_arm_parser PRIVATE ${PROJECT_SOURCE_DIR}/arm/include ${PROJECT_SOURCE_DIR}/core/include)
  target_link_libraries(fuzz_arm_parser PRIVATE fmt::fmt)
  target_compile_options(fuzz_arm_parser PRIVATE -fsanitize=fuzzer,address)
  target_link_options(fuzz_arm_parser PRIVATE -fsanitize=fuzzer,address)
endif()
