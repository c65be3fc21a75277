# `cmake --install BUILD --prefix P`: the module libraries (static), their public
# headers, the `jig` command, its data (P/share/jig, found at run time next to
# the executable: core/include/jig/core/data_dir.hpp), CMake's jig:: targets
# (find_package(jig)) and jig.pc (pkg-config). examples/consumer uses both.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# What a planner user links; corpus and bench_runner are the benchmarks' own.
set(_jig_installed_modules)
foreach(module core opencv_io geometry draw draw_png grasp pair physics calib vision arm)
  if(TARGET jig_${module})
    list(APPEND _jig_installed_modules ${module})
  endif()
endforeach()

set(_jig_install_targets)
foreach(module ${_jig_installed_modules})
  set(t jig_${module})
  # The module CMakeLists give their include folder as a plain source path; the
  # export needs it as a build-tree path only, the installed include/ otherwise.
  get_target_property(_dirs ${t} INTERFACE_INCLUDE_DIRECTORIES)
  if(NOT _dirs)
    set(_dirs)
  endif()
  set(_wrapped)
  foreach(d ${_dirs})
    if(d MATCHES "^\\$<")
      list(APPEND _wrapped "${d}")
    else()
      list(APPEND _wrapped "$<BUILD_INTERFACE:${d}>")
    endif()
  endforeach()
  list(APPEND _wrapped "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  set_target_properties(${t} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_wrapped}" EXPORT_NAME ${module})
  list(APPEND _jig_install_targets ${t})
  # The module's public headers (draw_png and opencv_io have none of their own: draw's, core's).
  if(EXISTS ${PROJECT_SOURCE_DIR}/${module}/include)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()

install(TARGETS ${_jig_install_targets} EXPORT jigTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT jigTargets NAMESPACE jig:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/jig)
# OpenCV's imgcodecs, videoio and highgui for jig::opencv_io, loaded on first use: found from
# bin/jig as ../LIBDIR/jig, and by programs linking the installed libraries through the
# RUNPATH jigConfig.cmake and jig.pc add (jig/core/opencv_io.hpp).
foreach(part imgcodecs videoio highgui)
  if(TARGET jig_opencv_${part})
    install(TARGETS jig_opencv_${part} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/jig)
  endif()
endforeach()
if(TARGET jig)
  # bin/ and share/jig side by side: data_dir() looks for EXE_DIR/../share/jig.
  install(TARGETS jig RUNTIME DESTINATION bin)
endif()
# The data `jig demo`, `jig bench` (regression set), `jig exec` (default arm) and the grasp fixtures read.
install(DIRECTORY ${JIG_DATASETS}/demo ${JIG_DATASETS}/arm ${JIG_DATASETS}/grasp ${JIG_DATASETS}/regression
        DESTINATION share/jig)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/jigConfig.cmake.in ${PROJECT_BINARY_DIR}/jigConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/jig)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/jigConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/jigConfig.cmake ${PROJECT_BINARY_DIR}/jigConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/jig)

# jig.pc: relocatable (prefix from the .pc file's own folder), every library in link order.
file(RELATIVE_PATH JIG_PC_PREFIX_FROM_PCDIR "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
set(JIG_PC_LIBS "")
foreach(module vision physics pair grasp arm draw_png calib draw opencv_io geometry core)
  if(module IN_LIST _jig_installed_modules)
    string(APPEND JIG_PC_LIBS " -ljig_${module}")
  endif()
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/cmake/jig.pc.in ${PROJECT_BINARY_DIR}/jig.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/jig.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
