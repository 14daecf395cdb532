find_package(GTest REQUIRED)
include(GoogleTest)

# Test support: a small xacro subset expander (to read the upstream reference descriptions) and paths.
add_library(telegrasp_test_support STATIC support/mini_xacro.cpp support/test_paths.cpp support/reference_models.cpp
            support/reference_collision.cpp support/independent_check.cpp)
target_include_directories(telegrasp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(telegrasp_test_support PUBLIC telegrasp::mapping telegrasp::planning tinyxml2::tinyxml2
                                              urdfdom::urdfdom_model PRIVATE telegrasp::dep_fcl telegrasp::warnings)
target_compile_definitions(telegrasp_test_support PUBLIC
  TELEGRASP_TEST_SHARED_DIR="${TELEGRASP_SHARED_DIR}"
  TELEGRASP_TEST_ROBOTS_DIR="${TELEGRASP_ROBOTS_DIR}"
  TELEGRASP_TEST_BINARY="$<TARGET_FILE:telegrasp>")

# Replaces operator new to count allocations: linked only into the no-allocation tests.
add_library(telegrasp_alloc_counter STATIC support/alloc_counter.cpp)
target_include_directories(telegrasp_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(telegrasp_alloc_counter PRIVATE telegrasp::warnings)

function(telegrasp_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE telegrasp_test_support GTest::gtest GTest::gtest_main telegrasp::warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

telegrasp_test(hand_model_loader_test model/hand_model_loader_test.cpp)
telegrasp_test(collision_geometry_test model/collision_geometry_test.cpp)
telegrasp_test(forward_kinematics_test kinematics/forward_kinematics_test.cpp)
telegrasp_test(jacobian_test kinematics/jacobian_test.cpp)
telegrasp_test(ik_test kinematics/ik_test.cpp)
telegrasp_test(kinematics_no_alloc_test kinematics/no_alloc_test.cpp)
target_link_libraries(kinematics_no_alloc_test PRIVATE telegrasp_alloc_counter)
telegrasp_test(robotiq_linear_map_test kinematics/robotiq_linear_map_test.cpp)
telegrasp_test(grasp_metrics_test intent/grasp_metrics_test.cpp)
telegrasp_test(intent_detector_test intent/intent_detector_test.cpp)
telegrasp_test(mapper_test mapping/mapper_test.cpp)
telegrasp_test(teleop_no_alloc_test mapping/teleop_no_alloc_test.cpp)
target_link_libraries(teleop_no_alloc_test PRIVATE telegrasp_alloc_counter)
telegrasp_test(collision_conservative_test collision/conservative_test.cpp)
telegrasp_test(collision_checker_test collision/collision_checker_test.cpp)
target_link_libraries(collision_checker_test PRIVATE telegrasp::dep_fcl)
telegrasp_test(planner_test planning/planner_test.cpp)
telegrasp_test(supervisor_test planning/supervisor_test.cpp)
# The full 100,000-target property run: ctest -L full (scripts/test.sh runs the 10,000 subset).
add_test(NAME supervisor_property_full COMMAND supervisor_test --gtest_filter=Hands/SupervisorProperty.*)
set_tests_properties(supervisor_property_full PROPERTIES LABELS full ENVIRONMENT TELEGRASP_PROPERTY_TARGETS=100000 TIMEOUT 3000)
telegrasp_test(telegrasp_cli_test cli/telegrasp_cli_test.cpp)
add_dependencies(telegrasp_cli_test telegrasp)
target_link_libraries(telegrasp_cli_test PRIVATE nlohmann_json::nlohmann_json)
telegrasp_test(teleop_cli_test cli/teleop_cli_test.cpp)
telegrasp_test(collision_cli_test cli/collision_cli_test.cpp)
add_dependencies(collision_cli_test telegrasp)
target_link_libraries(collision_cli_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(teleop_cli_test telegrasp)
target_link_libraries(teleop_cli_test PRIVATE nlohmann_json::nlohmann_json)

# Tool (not a test): fits collision boxes around the upstream meshes for the bundled URDFs.
add_executable(fit_collision_boxes tools/fit_collision_boxes.cpp)
target_link_libraries(fit_collision_boxes PRIVATE telegrasp_test_support telegrasp::warnings)
telegrasp_test(sim_world_test sim/sim_world_test.cpp)
target_link_libraries(sim_world_test PRIVATE telegrasp::sim)
telegrasp_test(hold_test sim/hold_test.cpp)
target_link_libraries(hold_test PRIVATE telegrasp::sim)
telegrasp_test(object_file_test sim/object_file_test.cpp)
target_link_libraries(object_file_test PRIVATE telegrasp::sim)
telegrasp_test(tactile_test sim/tactile_test.cpp)
target_link_libraries(tactile_test PRIVATE telegrasp::sim)
telegrasp_test(sim_driver_test sim/sim_driver_test.cpp)
target_link_libraries(sim_driver_test PRIVATE telegrasp::sim)
telegrasp_test(grasp_quality_test sim/grasp_quality_test.cpp)
target_link_libraries(grasp_quality_test PRIVATE telegrasp::sim)
telegrasp_test(grasp_planner_test sim/grasp_planner_test.cpp)
target_link_libraries(grasp_planner_test PRIVATE telegrasp::sim)
