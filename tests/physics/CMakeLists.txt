jig_test(physics_tests
  SOURCES test_physics.cpp
  LIBS jig::physics jig::geometry)
target_link_libraries(physics_tests PRIVATE fmt::fmt)
# Internal headers of jig::physics (the Box2D world, the convex pieces) for the textbook cases.
target_include_directories(physics_tests PRIVATE ${CMAKE_SOURCE_DIR}/physics/src)

# The command as a user's script calls it: a planned regression instance replayed, --json, --png, bad input.
if(TARGET jig)
  add_test(NAME replay_cli COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/replay_cli.py $<TARGET_FILE:jig>
           ${JIG_DATASETS}/regression ${CMAKE_CURRENT_BINARY_DIR}/replay_cli)
  set_tests_properties(replay_cli PROPERTIES TIMEOUT 300)
endif()

# jig label --physics (labels from replays) and jig plan --friction-margin, as a script calls them.
if(TARGET jig)
  add_test(NAME label_physics_cli COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/label_cli.py $<TARGET_FILE:jig>
           ${JIG_DATASETS}/regression ${CMAKE_CURRENT_BINARY_DIR}/label_cli)
  set_tests_properties(label_physics_cli PROPERTIES TIMEOUT 600)
endif()
