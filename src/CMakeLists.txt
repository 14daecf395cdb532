# The libraries, one per module. Each module lives in src/<module>/: its public headers under
# include/telegrasp/<module>/ (the only include root it exports), its sources and private headers beside
# them. A module sees the headers of the modules it links and no others. Installed as the exported
# targets telegrasp::<module> (see the install rules at the end and cmake/telegraspConfig.cmake.in).
include(GNUInstallDirs)

# telegrasp_module(NAME SOURCES ... [PUBLIC ...] [PRIVATE ...])
function(telegrasp_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(telegrasp_${name} ${M_SOURCES})
  add_library(telegrasp::${name} ALIAS telegrasp_${name})
  set_target_properties(telegrasp_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(telegrasp_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${name}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${name})
  target_link_libraries(telegrasp_${name} PUBLIC ${M_PUBLIC} PRIVATE $<BUILD_INTERFACE:telegrasp::warnings> ${M_PRIVATE})
  install(TARGETS telegrasp_${name} EXPORT telegraspTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${name}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# ---- util: poses, the single-producer ring, histograms, the priority-inheritance mutex, sampling ----
telegrasp_module(util
  SOURCES util/histogram.cpp util/xml_escape.cpp util/excerpt.cpp util/output_file.cpp
  PUBLIC Eigen3::Eigen Threads::Threads)

# ---- yaml: the checks every reader of a YAML mapping makes on its keys (scalar, once, known), one wording ----
telegrasp_module(yaml
  SOURCES yaml/keys.cpp
  PUBLIC yaml-cpp
  PRIVATE telegrasp::util)

# ---- model: hand descriptions (URDF + actuation file) and the grasp taxonomy ----
telegrasp_module(model
  SOURCES model/hand_model.cpp model/loader.cpp model/urdf_tree.cpp model/urdf_check.cpp model/mesh_io.cpp model/grasp_taxonomy.cpp
  PUBLIC Eigen3::Eigen telegrasp::util
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2 telegrasp::yaml yaml-cpp assimp::assimp)
target_compile_definitions(telegrasp_model PRIVATE TELEGRASP_DEFAULT_ROBOTS_DIR="${TELEGRASP_ROBOTS_DIR}")

# ---- kinematics: FK, Jacobians, coupling, IK ----
telegrasp_module(kinematics
  SOURCES kinematics/kinematics.cpp kinematics/ik.cpp kinematics/robotiq_linear_map.cpp
  PUBLIC telegrasp::model)

# ---- geometry: minimal enclosing sphere ----
telegrasp_module(geometry
  SOURCES geometry/min_sphere.cpp
  PUBLIC Eigen3::Eigen)

# ---- operator: operator samples and devices (CSV, simulated operator, glove FK, UDP link), calibration ----
telegrasp_module(operator
  SOURCES operator/operator_sample.cpp operator/grasp_metrics.cpp operator/calibration.cpp operator/glove_fk.cpp
          operator/operator_csv.cpp operator/simulated_operator.cpp operator/operator_device.cpp operator/udp_link.cpp
  PUBLIC telegrasp::kinematics telegrasp::util Threads::Threads
  PRIVATE telegrasp::geometry telegrasp::yaml yaml-cpp PkgConfig::SODIUM)

# ---- intent: grasp intent detection (seed 001) and its scoring against labelled gestures ----
telegrasp_module(intent
  SOURCES intent/intent_detector.cpp intent/intent_evaluation.cpp
  PUBLIC telegrasp::operator)

# ---- mapping: operator → hand commands (seed 000): contact sphere, joint, pose mappers ----
telegrasp_module(mapping
  SOURCES mapping/mapper.cpp
  PUBLIC telegrasp::intent telegrasp::kinematics
  PRIVATE telegrasp::geometry)

# ---- collision: FCL checks, allowed-collision matrix, continuous step check, the independent check ----
telegrasp_module(collision
  SOURCES collision/allowed_collisions.cpp collision/narrow_phase.cpp collision/fcl_geometry.cpp
          collision/collision_checker.cpp collision/independent_check.cpp
  PUBLIC telegrasp::kinematics
  PRIVATE telegrasp::dep_fcl)

# ---- planning: OMPL transition planning, mode roadmap, transition supervisor ----
telegrasp_module(planning
  SOURCES planning/transition_planner.cpp planning/mode_roadmap.cpp planning/supervisor.cpp planning/async_planner.cpp
  PUBLIC telegrasp::collision
  PRIVATE telegrasp::dep_ompl)

# ---- driver: the HandDriver interface; Robotiq 3F over Modbus TCP/RTU, Schunk SVH over serial ----
telegrasp_module(driver
  SOURCES driver/hand_driver.cpp driver/robotiq_registers.cpp driver/robotiq_driver.cpp driver/serial_port.cpp driver/svh_protocol.cpp
          driver/svh_driver.cpp
  PUBLIC telegrasp::model telegrasp::util Threads::Threads
  PRIVATE telegrasp::kinematics PkgConfig::MODBUS)

# ---- pipeline: one teleoperation tick (intent → mapping → supervisor, safety states, feedback) ----
telegrasp_module(pipeline
  SOURCES pipeline/teleop_pipeline.cpp
  PUBLIC telegrasp::mapping telegrasp::planning telegrasp::driver telegrasp::operator
  PRIVATE telegrasp::feedback)

# ---- sim: the Bullet world (hand btMultiBody, objects), hold validation, grasp planning, simulated gripper ----
telegrasp_module(sim
  SOURCES sim/grasp_planner.cpp sim/grasp_quality.cpp sim/grasping_test.cpp sim/hold.cpp sim/object_file.cpp
          sim/sim_driver.cpp sim/sim_world.cpp sim/tactile.cpp sim/simulated_task.cpp sim/bullet_shapes.cpp
          sim/bullet_distance.cpp
  PUBLIC telegrasp::kinematics telegrasp::collision telegrasp::driver telegrasp::operator telegrasp::pipeline
  PRIVATE telegrasp::dep_bullet urdfdom::urdfdom_model Qhull::qhull_r)

# ---- feedback: tactile cells to contact forces, forces back to the operator (seed 000 §4) ----
telegrasp_module(feedback
  SOURCES feedback/glove_feedback.cpp feedback/grasp_force_limiter.cpp feedback/grasp_type.cpp
          feedback/master_feedback.cpp feedback/tactile_estimator.cpp
  PUBLIC telegrasp::kinematics)

# ---- session: the session log (record schema, checksummed writer and reader) ----
telegrasp_module(session
  SOURCES session/session_log.cpp session/records.cpp session/record_reader.cpp
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE telegrasp::util ZLIB::ZLIB)

# ---- runtime: the teleoperation service (telegrasp run) and its configuration ----
telegrasp_module(runtime
  SOURCES runtime/service.cpp runtime/service_config.cpp runtime/driver_factory.cpp runtime/session_recorder.cpp
  PUBLIC telegrasp::driver nlohmann_json::nlohmann_json
  PRIVATE telegrasp::pipeline telegrasp::planning telegrasp::mapping telegrasp::feedback telegrasp::driver
          telegrasp::operator telegrasp::sim telegrasp::session telegrasp::yaml yaml-cpp)

# ---- analysis: offline validation of a session log and its HTML report ----
telegrasp_module(analysis
  SOURCES analysis/validate.cpp analysis/validation_input.cpp analysis/actuator_limits.cpp analysis/collision_recheck.cpp
          analysis/command_check.cpp analysis/transition_check.cpp analysis/hold_replay.cpp analysis/problems.cpp
          analysis/validation_report.cpp analysis/report.cpp analysis/svg_plot.cpp
  PUBLIC telegrasp::model telegrasp::session nlohmann_json::nlohmann_json
  PRIVATE telegrasp::collision telegrasp::sim)

# ---- regress: the collision regression suite (golden results, shards, JUnit) ----
telegrasp_module(regress
  SOURCES regress/shard.cpp regress/golden.cpp regress/runner.cpp regress/results.cpp regress/reports.cpp
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE telegrasp::pipeline telegrasp::planning telegrasp::mapping)

# ---- telegrasp: the command line (a library of the commands, so the tests can call them in-process) ----
add_library(telegrasp_cli STATIC
  cli/cli_app.cpp
  cli/cli_support.cpp
  cli/commands.cpp
  cli/teleop_commands.cpp
  cli/collision_commands.cpp
  cli/feedback_commands.cpp
  cli/sim_commands.cpp
  cli/driver_commands.cpp
  cli/validate_commands.cpp
  cli/regress_commands.cpp
  cli/run_commands.cpp
)
target_include_directories(telegrasp_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(telegrasp_cli PRIVATE telegrasp::mapping telegrasp::planning telegrasp::sim telegrasp::feedback
                      telegrasp::driver telegrasp::operator telegrasp::session telegrasp::analysis telegrasp::regress
                      telegrasp::runtime telegrasp::pipeline CLI11::CLI11 nlohmann_json::nlohmann_json telegrasp::warnings)
# telegrasp-core is the program; telegrasp, the command users run, is a front door that loads only the C
# library, holds run's signals (cli/launcher.cpp) and executes telegrasp-core beside it.
add_executable(telegrasp_core cli/main.cpp)
set_target_properties(telegrasp_core PROPERTIES OUTPUT_NAME telegrasp-core)
target_link_libraries(telegrasp_core PRIVATE telegrasp_cli telegrasp::warnings)
add_executable(telegrasp cli/launcher.cpp)
target_link_libraries(telegrasp PRIVATE telegrasp::warnings)
target_link_options(telegrasp PRIVATE -static)  # no loader work at all before main (libc.a: libc6-dev)
add_dependencies(telegrasp telegrasp_core)
install(TARGETS telegrasp telegrasp_core EXPORT telegraspTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
