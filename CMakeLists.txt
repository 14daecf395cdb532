cmake_minimum_required(VERSION 3.25)
project(telegrasp VERSION 0.1.0 LANGUAGES CXX)

# telegrasp: dexterous teleoperation core. See README.md.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TELEGRASP_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(TELEGRASP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TELEGRASP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

find_program(TELEGRASP_CCACHE ccache)
if(TELEGRASP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${TELEGRASP_CCACHE})
endif()

# ---- Dependencies: Debian 12 packages (scripts/setup-deps.sh installs them) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
# FCL: use its CMake config (fcl.pc injects -std=c++11). Target is a plain `fcl`.
find_package(fcl 0.7 REQUIRED)
# OMPL: variables only; OMPL_LIBRARIES names unversioned Boost .so files Debian's libompl-dev does not
# install, so link libompl alone (it already links the versioned Boost libraries).
find_package(ompl REQUIRED)
find_library(TELEGRASP_OMPL_LIBRARY NAMES ompl REQUIRED)
# Bullet: CMake's own FindBullet module (Bullet's CONFIG file is broken on Debian).
find_package(Bullet REQUIRED MODULE)
find_package(Qhull REQUIRED)  # Debian libqhull-dev: the reentrant C library Qhull::qhull_r
# Device links: libmodbus (Robotiq Modbus TCP/RTU) and libsodium (the operator station's UDP link).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus>=3.1)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium>=1.0.18)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 of the session log's records

# Interface targets for the heavy geometry/planning/physics libraries, used by later stages.
add_library(telegrasp_dep_fcl INTERFACE)
target_link_libraries(telegrasp_dep_fcl INTERFACE fcl)
add_library(telegrasp::dep_fcl ALIAS telegrasp_dep_fcl)
add_library(telegrasp_dep_ompl INTERFACE)
target_include_directories(telegrasp_dep_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(telegrasp_dep_ompl INTERFACE ${TELEGRASP_OMPL_LIBRARY})
add_library(telegrasp::dep_ompl ALIAS telegrasp_dep_ompl)
add_library(telegrasp_dep_bullet INTERFACE)
target_include_directories(telegrasp_dep_bullet SYSTEM INTERFACE ${BULLET_INCLUDE_DIRS})
target_link_libraries(telegrasp_dep_bullet INTERFACE ${BULLET_LIBRARIES})
add_library(telegrasp::dep_bullet ALIAS telegrasp_dep_bullet)

# Common warning set for the project's own targets.
add_library(telegrasp_warnings INTERFACE)
target_compile_options(telegrasp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                    -Wold-style-cast -Wcast-align -Woverloaded-virtual)
if(TELEGRASP_WERROR)
  target_compile_options(telegrasp_warnings INTERFACE -Werror)
endif()
add_library(telegrasp::warnings ALIAS telegrasp_warnings)

# Where the bundled hand descriptions live when running from the build tree (an installed telegrasp finds
# them relative to its executable, <prefix>/share/telegrasp/robots; TELEGRASP_ROBOTS_DIR overrides both).
set(TELEGRASP_ROBOTS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/robots" CACHE PATH "Bundled hand descriptions")
# Reference material for cross-check tests (skipped when absent).
set(TELEGRASP_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH "Reference material (../shared)")

add_subdirectory(src)

# ---- Installation: libraries, headers, the CLI, the bundled robots, planner data and the regression
# golden results, and a relocatable CMake package (find_package(telegrasp) → telegrasp::<module>) ----
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(telegrasp_dep_fcl PROPERTIES EXPORT_NAME dep_fcl)
set_target_properties(telegrasp_dep_ompl PROPERTIES EXPORT_NAME dep_ompl)
set_target_properties(telegrasp_dep_bullet PROPERTIES EXPORT_NAME dep_bullet)
install(TARGETS telegrasp_dep_fcl telegrasp_dep_ompl telegrasp_dep_bullet EXPORT telegraspTargets)
set(TELEGRASP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/telegrasp)
install(EXPORT telegraspTargets NAMESPACE telegrasp:: DESTINATION ${TELEGRASP_INSTALL_CMAKEDIR})
configure_package_config_file(src/telegraspConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/telegraspConfig.cmake
                              INSTALL_DESTINATION ${TELEGRASP_INSTALL_CMAKEDIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/telegraspConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/telegraspConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/telegraspConfigVersion.cmake
        DESTINATION ${TELEGRASP_INSTALL_CMAKEDIR})
install(DIRECTORY robots planners regress DESTINATION ${CMAKE_INSTALL_DATADIR}/telegrasp)

if(TELEGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TELEGRASP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
