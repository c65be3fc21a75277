# A program outside jig's build that uses an installed jig:
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build/consumer
# (scripts/check-install does this in CI, and builds the same main.cpp through pkg-config's jig.pc.)
cmake_minimum_required(VERSION 3.25)
project(jig_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(jig 0.1 REQUIRED)
add_executable(jig_consumer main.cpp)
target_link_libraries(jig_consumer PRIVATE jig::grasp jig::geometry jig::core)
# Where the installed demo scene is, for `jig_consumer` without arguments.
target_compile_definitions(jig_consumer PRIVATE JIG_CONSUMER_DATA="${jig_DATA_DIR}")
