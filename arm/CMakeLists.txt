# jig::arm: Dynamixel AX-12A protocol 1.0, serial bus (Boost.Asio), simulator,
# arm kinematics, plan-to-trajectory and execution.
file(GLOB JIG_ARM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jig_arm ${JIG_ARM_SOURCES})
add_library(jig::arm ALIAS jig_arm)
jig_target(jig_arm)
target_include_directories(jig_arm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jig_arm PUBLIC jig::core jig::draw nlohmann_json::nlohmann_json fmt::fmt
                              PRIVATE Boost::boost Eigen3::Eigen Threads::Threads util)
