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

# ---- telegrasp: the command line ----
add_executable(telegrasp
  cli/main.cpp
  cli/commands.cpp
)
target_link_libraries(telegrasp PRIVATE telegrasp::kinematics CLI11::CLI11 nlohmann_json::nlohmann_json telegrasp::warnings)
