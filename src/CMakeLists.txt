# ---- telegrasp::model: hand descriptions (URDF + actuation file) ----
add_library(telegrasp_model
  model/hand_model.cpp
  model/loader.cpp
  model/mesh_io.cpp
)
add_library(telegrasp::model ALIAS telegrasp_model)
target_include_directories(telegrasp_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(telegrasp_model
  PUBLIC Eigen3::Eigen
  PRIVATE telegrasp::warnings urdfdom::urdfdom_model tinyxml2::tinyxml2 yaml-cpp assimp::assimp)
target_compile_definitions(telegrasp_model PRIVATE TELEGRASP_DEFAULT_ROBOTS_DIR="${TELEGRASP_ROBOTS_DIR}")

# ---- telegrasp::kinematics: FK, Jacobians, coupling, IK ----
add_library(telegrasp_kinematics
  kinematics/kinematics.cpp
  kinematics/ik.cpp
  kinematics/robotiq_linear_map.cpp
)
add_library(telegrasp::kinematics ALIAS telegrasp_kinematics)
target_link_libraries(telegrasp_kinematics PUBLIC telegrasp::model PRIVATE telegrasp::warnings)

# ---- telegrasp::geometry: minimal enclosing sphere ----
add_library(telegrasp_geometry
  geometry/min_sphere.cpp
)
add_library(telegrasp::geometry ALIAS telegrasp_geometry)
target_include_directories(telegrasp_geometry PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(telegrasp_geometry PUBLIC Eigen3::Eigen PRIVATE telegrasp::warnings)

# ---- telegrasp::intent: grasp intent detection (seed 001), operator streams, simulated operator ----
add_library(telegrasp_intent
  intent/grasp_taxonomy.cpp
  intent/operator_sample.cpp
  intent/grasp_metrics.cpp
  intent/calibration.cpp
  intent/intent_detector.cpp
  intent/glove_fk.cpp
  intent/operator_csv.cpp
  intent/simulated_operator.cpp
  intent/intent_evaluation.cpp
)
add_library(telegrasp::intent ALIAS telegrasp_intent)
target_link_libraries(telegrasp_intent PUBLIC telegrasp::kinematics telegrasp::geometry PRIVATE telegrasp::warnings yaml-cpp)

# ---- telegrasp::mapping: operator → hand commands (seed 000): contact sphere, joint, pose mappers ----
add_library(telegrasp_mapping
  mapping/mapper.cpp
)
add_library(telegrasp::mapping ALIAS telegrasp_mapping)
target_link_libraries(telegrasp_mapping PUBLIC telegrasp::intent PRIVATE telegrasp::warnings)

# ---- telegrasp::collision: FCL checks, allowed-collision matrix, continuous step check ----
add_library(telegrasp_collision
  collision/collision_checker.cpp
  collision/independent_check.cpp
)
add_library(telegrasp::collision ALIAS telegrasp_collision)
target_link_libraries(telegrasp_collision PUBLIC telegrasp::kinematics PRIVATE telegrasp::dep_fcl telegrasp::warnings)

# ---- telegrasp::planning: OMPL transition planning, mode roadmap, transition supervisor ----
add_library(telegrasp_planning
  planning/transition_planner.cpp
  planning/mode_roadmap.cpp
  planning/supervisor.cpp
  planning/async_planner.cpp
)
add_library(telegrasp::planning ALIAS telegrasp_planning)
target_link_libraries(telegrasp_planning PUBLIC telegrasp::collision PRIVATE telegrasp::dep_ompl telegrasp::warnings)

# ---- telegrasp::sim: the Bullet world (hand btMultiBody, objects, hold validation) ----
add_library(telegrasp_sim
  sim/grasp_planner.cpp
  sim/grasp_quality.cpp
  sim/grasping_test.cpp
  sim/hold.cpp
  sim/object_file.cpp
  sim/sim_driver.cpp
  sim/sim_world.cpp
  sim/tactile.cpp
)
add_library(telegrasp::sim ALIAS telegrasp_sim)
target_link_libraries(telegrasp_sim PUBLIC telegrasp::kinematics telegrasp::intent PRIVATE telegrasp::dep_bullet telegrasp::warnings urdfdom::urdfdom_model Qhull::qhull_r)

# ---- telegrasp::feedback: tactile cells to contact forces, forces back to the operator (issue 6) ----
add_library(telegrasp_feedback
  feedback/glove_feedback.cpp
  feedback/grasp_force_limiter.cpp
  feedback/grasp_type.cpp
  feedback/master_feedback.cpp
  feedback/tactile_estimator.cpp
)
add_library(telegrasp::feedback ALIAS telegrasp_feedback)
target_link_libraries(telegrasp_feedback PUBLIC telegrasp::kinematics PRIVATE telegrasp::warnings)

# ---- telegrasp::driver: hand drivers (issue 7): Robotiq 3F over Modbus TCP/RTU, Schunk SVH serial ----
add_library(telegrasp_driver
  driver/robotiq_registers.cpp
  driver/robotiq_driver.cpp
  driver/serial_port.cpp
  driver/svh_protocol.cpp
  driver/svh_driver.cpp
)
add_library(telegrasp::driver ALIAS telegrasp_driver)
target_include_directories(telegrasp_driver PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(telegrasp_driver PUBLIC telegrasp::model Threads::Threads PRIVATE telegrasp::kinematics PkgConfig::MODBUS telegrasp::warnings)

# ---- telegrasp::operator: operator devices both ways, the authenticated UDP operator-station link ----
add_library(telegrasp_operator
  operator/udp_link.cpp
  operator/operator_device.cpp
)
add_library(telegrasp::operator ALIAS telegrasp_operator)
target_link_libraries(telegrasp_operator PUBLIC telegrasp::intent Threads::Threads PRIVATE PkgConfig::SODIUM telegrasp::warnings)

# ---- telegrasp::session: the session log (checksummed records), offline validation and its report ----
add_library(telegrasp_session
  service/session_log.cpp
  service/validate.cpp
  service/report.cpp
)
add_library(telegrasp::session ALIAS telegrasp_session)
target_link_libraries(telegrasp_session PUBLIC telegrasp::collision telegrasp::sim nlohmann_json::nlohmann_json
                      PRIVATE telegrasp::dep_fcl ZLIB::ZLIB telegrasp::warnings)

# ---- telegrasp::regress: the collision regression suite (golden results, shards, JUnit) ----
add_library(telegrasp_regress
  service/regress.cpp
)
add_library(telegrasp::regress ALIAS telegrasp_regress)
target_link_libraries(telegrasp_regress PUBLIC telegrasp::planning telegrasp::mapping nlohmann_json::nlohmann_json PRIVATE telegrasp::warnings)

# ---- telegrasp::service: the teleoperation service (telegrasp run) ----
add_library(telegrasp_service
  service/service.cpp
  service/service_config.cpp
)
add_library(telegrasp::service ALIAS telegrasp_service)
target_link_libraries(telegrasp_service PUBLIC telegrasp::planning telegrasp::mapping telegrasp::feedback telegrasp::driver
                      telegrasp::operator telegrasp::sim telegrasp::session nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp telegrasp::warnings)

# ---- telegrasp: the command line ----
add_executable(telegrasp
  cli/main.cpp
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
target_link_libraries(telegrasp PRIVATE telegrasp::mapping telegrasp::planning telegrasp::sim telegrasp::feedback telegrasp::driver telegrasp::operator telegrasp::session telegrasp::regress telegrasp::service CLI11::CLI11 nlohmann_json::nlohmann_json telegrasp::warnings)
