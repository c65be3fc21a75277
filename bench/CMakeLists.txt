# Google Benchmark binaries: bench_<module>. Results committed under bench/results/.
function(jig_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  jig_target(${name})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE JIG_SHARED_DATASETS="${JIG_SHARED_DATASETS}" JIG_DATASETS="${JIG_DATASETS}")
endfunction()

foreach(module ${JIG_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
