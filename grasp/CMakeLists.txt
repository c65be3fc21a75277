# jig::grasp: contact sampling, the 9 grasp features, exact grasp closure,
# indexed 3-contact enumeration and the learned (libsvm) grasp ranker.
# Sources are globbed so that planner files can be added to src/ without
# editing this file.
file(GLOB JIG_GRASP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jig_grasp ${JIG_GRASP_SOURCES})
add_library(jig::grasp ALIAS jig_grasp)
jig_target(jig_grasp)
target_include_directories(jig_grasp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(jig_grasp PUBLIC jig::core jig::geometry
                                PRIVATE libsvm::svm Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
# The fast SVM ranking loops vectorise only when sqrt need not set errno nor
# honour a changed rounding mode: ranker.cpp has no CGAL (which needs
# -frounding-math) and nothing in jig reads errno.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/ranker.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-rounding-math")
