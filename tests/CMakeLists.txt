find_package(GTest REQUIRED)
include(GoogleTest)

# Test support: a small xacro subset expander (to read the upstream reference descriptions) and paths.
add_library(telegrasp_test_support STATIC support/mini_xacro.cpp support/test_paths.cpp support/reference_models.cpp
            support/reference_collision.cpp support/independent_check.cpp support/cli_run.cpp)
target_include_directories(telegrasp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${PROJECT_SOURCE_DIR}/src/collision)  # the FCL geometry factory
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
telegrasp_test(grasp_metrics_test operator/grasp_metrics_test.cpp)
target_link_libraries(grasp_metrics_test PRIVATE telegrasp::geometry)
telegrasp_test(intent_detector_test intent/intent_detector_test.cpp)
telegrasp_test(mapper_test mapping/mapper_test.cpp)
target_link_libraries(mapper_test PRIVATE telegrasp::geometry)
telegrasp_test(util_test util/util_test.cpp)
telegrasp_test(teleop_pipeline_test pipeline/teleop_pipeline_test.cpp)
target_link_libraries(teleop_pipeline_test PRIVATE telegrasp::pipeline telegrasp_alloc_counter)
telegrasp_test(teleop_no_alloc_test mapping/teleop_no_alloc_test.cpp)
target_link_libraries(teleop_no_alloc_test PRIVATE telegrasp_alloc_counter)
telegrasp_test(collision_conservative_test collision/conservative_test.cpp)
telegrasp_test(collision_checker_test collision/collision_checker_test.cpp)
target_link_libraries(collision_checker_test PRIVATE telegrasp::dep_fcl)
target_include_directories(collision_checker_test PRIVATE ${PROJECT_SOURCE_DIR}/src/collision)
# One contract for every collision backend (the checker, the independent FCL check, Bullet's distances).
telegrasp_test(conformance_test collision/conformance_test.cpp collision/dense_reference.cpp)
target_link_libraries(conformance_test PRIVATE telegrasp::collision telegrasp::sim)
telegrasp_test(planner_test planning/planner_test.cpp)
telegrasp_test(supervisor_test planning/supervisor_test.cpp)
telegrasp_test(async_supervisor_test planning/async_supervisor_test.cpp)
target_link_libraries(async_supervisor_test PRIVATE telegrasp_alloc_counter)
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
telegrasp_test(bullet_collision_test sim/bullet_collision_test.cpp)
target_link_libraries(bullet_collision_test PRIVATE telegrasp::sim telegrasp::collision telegrasp::dep_fcl)
telegrasp_test(taxonomy_test sim/taxonomy_test.cpp)
target_link_libraries(taxonomy_test PRIVATE telegrasp::sim)
telegrasp_test(sim_cli_test cli/sim_cli_test.cpp)
add_dependencies(sim_cli_test telegrasp)
target_link_libraries(sim_cli_test PRIVATE nlohmann_json::nlohmann_json)
telegrasp_test(tactile_estimator_test feedback/tactile_estimator_test.cpp)
target_link_libraries(tactile_estimator_test PRIVATE telegrasp::feedback telegrasp::sim telegrasp_alloc_counter)
telegrasp_test(master_feedback_test feedback/master_feedback_test.cpp)
target_link_libraries(master_feedback_test PRIVATE telegrasp::feedback telegrasp_alloc_counter)
telegrasp_test(feedback_cli_test cli/feedback_cli_test.cpp)
add_dependencies(feedback_cli_test telegrasp)
target_link_libraries(feedback_cli_test PRIVATE nlohmann_json::nlohmann_json)
telegrasp_test(glove_feedback_test feedback/glove_feedback_test.cpp)
target_link_libraries(glove_feedback_test PRIVATE telegrasp::feedback telegrasp_alloc_counter)
telegrasp_test(grasp_force_limiter_test feedback/grasp_force_limiter_test.cpp)
target_link_libraries(grasp_force_limiter_test PRIVATE telegrasp::feedback)
telegrasp_test(grasp_type_test feedback/grasp_type_test.cpp)
target_link_libraries(grasp_type_test PRIVATE telegrasp::feedback telegrasp::sim)
telegrasp_test(gravity_test kinematics/gravity_test.cpp)
target_link_libraries(gravity_test PRIVATE telegrasp::sim)
# Drivers (issue 7): real peers started by the tests on loopback (Modbus TCP server, pseudo-terminals).
telegrasp_test(robotiq_registers_test driver/robotiq_registers_test.cpp)
target_link_libraries(robotiq_registers_test PRIVATE telegrasp::driver)
telegrasp_test(robotiq_driver_test driver/robotiq_driver_test.cpp support/robotiq_peer.cpp)
target_link_libraries(robotiq_driver_test PRIVATE telegrasp::driver PkgConfig::MODBUS telegrasp_alloc_counter)
telegrasp_test(svh_protocol_test driver/svh_protocol_test.cpp)
target_link_libraries(svh_protocol_test PRIVATE telegrasp::driver)
telegrasp_test(svh_driver_test driver/svh_driver_test.cpp support/svh_peer.cpp)
target_link_libraries(svh_driver_test PRIVATE telegrasp::driver telegrasp_alloc_counter)
telegrasp_test(udp_link_test operator/udp_link_test.cpp)
target_link_libraries(udp_link_test PRIVATE telegrasp::operator telegrasp_alloc_counter)
telegrasp_test(operator_device_test operator/operator_device_test.cpp)
target_link_libraries(operator_device_test PRIVATE telegrasp::operator)
telegrasp_test(driver_cli_test cli/driver_cli_test.cpp support/robotiq_peer.cpp)
add_dependencies(driver_cli_test telegrasp)
target_link_libraries(driver_cli_test PRIVATE telegrasp::driver PkgConfig::MODBUS nlohmann_json::nlohmann_json)
# The service (issue 8): session log and its record schema, validation, regression suite.
telegrasp_test(session_log_test session/session_log_test.cpp)
target_link_libraries(session_log_test PRIVATE telegrasp::session)
telegrasp_test(session_records_test session/records_test.cpp)
target_link_libraries(session_records_test PRIVATE telegrasp::session)
telegrasp_test(service_log_records_test session/service_log_records_test.cpp)
target_link_libraries(service_log_records_test PRIVATE telegrasp::runtime telegrasp::session)
telegrasp_test(validate_test analysis/validate_test.cpp)
target_link_libraries(validate_test PRIVATE telegrasp::analysis telegrasp::session telegrasp::sim)
telegrasp_test(regress_test regress/regress_test.cpp)
target_link_libraries(regress_test PRIVATE telegrasp::regress)
telegrasp_test(run_cli_test cli/run_cli_test.cpp support/robotiq_peer.cpp)
add_dependencies(run_cli_test telegrasp)
target_link_libraries(run_cli_test PRIVATE telegrasp::driver PkgConfig::MODBUS nlohmann_json::nlohmann_json)
add_dependencies(validate_test telegrasp)

# The installed package: cmake --install into a fresh prefix (then moved), a consumer project built
# against it (find_package(telegrasp), telegrasp::planning, every installed header compiled alone), and
# the installed CLI finding its data beside its executable.
add_test(NAME install_consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install_consumer)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900)

# The mutation suite (issue 22): every input format mutated, each case in a forked child through run_cli
# (and a few hundred through the binary). `ctest -L full` runs it at 10x the cases.
telegrasp_test(mutation_test mutation/mutation_test.cpp mutation/mutators.cpp mutation/case_runner.cpp)
target_link_libraries(mutation_test PRIVATE telegrasp_cli tinyxml2::tinyxml2 yaml-cpp ZLIB::ZLIB nlohmann_json::nlohmann_json)
add_dependencies(mutation_test telegrasp)
# GCC 12 reports string concatenation as overlapping memcpy (a false positive, GCC PR 105329).
target_compile_options(mutation_test PRIVATE -Wno-restrict)
add_test(NAME mutation_full COMMAND mutation_test)
set_tests_properties(mutation_full PROPERTIES LABELS full ENVIRONMENT TELEGRASP_MUTATION_SCALE=10 TIMEOUT 3600)

# Issue 22, `telegrasp run`: bad configuration, gripper URIs and recordings (exit 2 naming file:line:
# field), signals at any moment of a run, the operator-side inputs run reads.
telegrasp_test(operator_input_test operator/operator_input_test.cpp)
target_link_libraries(operator_input_test PRIVATE telegrasp::operator)
telegrasp_test(robotiq_host_test driver/robotiq_host_test.cpp support/robotiq_peer.cpp)
target_link_libraries(robotiq_host_test PRIVATE telegrasp::driver PkgConfig::MODBUS)
telegrasp_test(run_bad_input_test service/run_bad_input_test.cpp)
add_dependencies(run_bad_input_test telegrasp)
target_link_libraries(run_bad_input_test PRIVATE telegrasp::runtime)
telegrasp_test(run_signals_test service/run_signals_test.cpp)
add_dependencies(run_signals_test telegrasp)
target_link_libraries(run_signals_test PRIVATE telegrasp::session nlohmann_json::nlohmann_json)
telegrasp_test(service_log_closed_test service/service_log_closed_test.cpp)
target_link_libraries(service_log_closed_test PRIVATE telegrasp::runtime telegrasp::session telegrasp::driver)

# Issue 22, the command line's bad input (h/cli): numeric options, numbers, plan's ends and limits,
# quoting, the tactile CSV, third-party output.
telegrasp_test(bad_options_cli_test cli/bad_options_test.cpp)
add_dependencies(bad_options_cli_test telegrasp)
target_link_libraries(bad_options_cli_test PRIVATE telegrasp::planning telegrasp::collision telegrasp::dep_ompl)

# Issue 22, the hand-model loader: hostile URDFs, actuation files and meshes (tests/model/bad_input_test.cpp).
telegrasp_test(model_bad_input_test model/bad_input_test.cpp)

# Issue 22, output files and the session log's files: the one output helper (util/output_file), and
# through the binary the exclusive session log and summary, validate --report, write errors, outputs
# onto inputs, regress --merge DIR, map --mapper joint without glove columns, duplicated/backward ticks.
telegrasp_test(output_file_test util/output_file_test.cpp)
target_link_libraries(output_file_test PRIVATE telegrasp::util)
telegrasp_test(output_files_cli_test cli/output_files_test.cpp)
add_dependencies(output_files_cli_test telegrasp)
target_link_libraries(output_files_cli_test PRIVATE telegrasp::regress telegrasp::session nlohmann_json::nlohmann_json ZLIB::ZLIB)

# Issue 22, one strict YAML-mapping reader (h/yaml): telegrasp::yaml's key checks (scalar, once, known).
telegrasp_test(yaml_keys_test yaml/keys_test.cpp)
target_link_libraries(yaml_keys_test PRIVATE telegrasp::yaml)

# Issue 22 (tactile): feedback and the service read the tactile CSV through one reader.
telegrasp_test(tactile_csv_reader_test cli/tactile_csv_reader_test.cpp)
add_dependencies(tactile_csv_reader_test telegrasp)
target_link_libraries(tactile_csv_reader_test PRIVATE telegrasp::operator)
target_compile_options(tactile_csv_reader_test PRIVATE -Wno-restrict)  # GCC 12 false positive on string concatenation, as for mutation_test
