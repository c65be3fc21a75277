# jig::physics: replays a plan in a top-down 2D physics world (Box2D 2.4, Debian's
# libbox2d-dev) with friction and forces, and names the physical failure.
# Box2D stays inside src/ (world.cpp); CGAL's convex partition inside partition.cpp.
find_package(box2d REQUIRED)
file(GLOB JIG_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jig_physics ${JIG_PHYSICS_SOURCES})
add_library(jig::physics ALIAS jig_physics)
jig_target(jig_physics)
target_include_directories(jig_physics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(jig_physics PUBLIC jig::core jig::draw
  PRIVATE jig::geometry box2d::box2d fmt::fmt nlohmann_json::nlohmann_json)
