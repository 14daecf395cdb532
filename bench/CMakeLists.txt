find_package(benchmark REQUIRED)
add_executable(kinematics_bench kinematics_bench.cpp)
target_link_libraries(kinematics_bench PRIVATE telegrasp::kinematics benchmark::benchmark telegrasp::warnings)
target_compile_definitions(kinematics_bench PRIVATE TELEGRASP_BENCH_ROBOTS_DIR="${TELEGRASP_ROBOTS_DIR}")

add_executable(teleop_bench teleop_bench.cpp)
target_link_libraries(teleop_bench PRIVATE telegrasp::mapping telegrasp::pipeline benchmark::benchmark telegrasp::warnings)
target_compile_definitions(teleop_bench PRIVATE TELEGRASP_BENCH_ROBOTS_DIR="${TELEGRASP_ROBOTS_DIR}")

add_executable(collision_bench collision_bench.cpp)
target_link_libraries(collision_bench PRIVATE telegrasp::collision benchmark::benchmark telegrasp::warnings)
target_compile_definitions(collision_bench PRIVATE TELEGRASP_BENCH_ROBOTS_DIR="${TELEGRASP_ROBOTS_DIR}")

add_executable(planning_bench planning_bench.cpp)
target_link_libraries(planning_bench PRIVATE telegrasp::planning benchmark::benchmark telegrasp::warnings)
target_compile_definitions(planning_bench PRIVATE TELEGRASP_BENCH_ROBOTS_DIR="${TELEGRASP_ROBOTS_DIR}")

add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE telegrasp::sim benchmark::benchmark telegrasp::warnings)
target_compile_definitions(sim_bench PRIVATE TELEGRASP_BENCH_ROBOTS_DIR="${TELEGRASP_ROBOTS_DIR}"
                                            TELEGRASP_BENCH_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")

add_executable(feedback_bench feedback_bench.cpp)
target_link_libraries(feedback_bench PRIVATE telegrasp::feedback benchmark::benchmark telegrasp::warnings)
target_compile_definitions(feedback_bench PRIVATE TELEGRASP_BENCH_ROBOTS_DIR="${TELEGRASP_ROBOTS_DIR}")

add_executable(robotiq_bench robotiq_bench.cpp ../tests/support/robotiq_peer.cpp)
target_include_directories(robotiq_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(robotiq_bench PRIVATE telegrasp::driver PkgConfig::MODBUS benchmark::benchmark telegrasp::warnings)
target_compile_definitions(robotiq_bench PRIVATE TELEGRASP_BENCH_ROBOTS_DIR="${TELEGRASP_ROBOTS_DIR}")

add_executable(svh_bench svh_bench.cpp ../tests/support/svh_peer.cpp)
target_include_directories(svh_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(svh_bench PRIVATE telegrasp::driver benchmark::benchmark telegrasp::warnings)
target_compile_definitions(svh_bench PRIVATE TELEGRASP_BENCH_ROBOTS_DIR="${TELEGRASP_ROBOTS_DIR}")

add_executable(operator_link_bench operator_link_bench.cpp)
target_link_libraries(operator_link_bench PRIVATE telegrasp::operator benchmark::benchmark telegrasp::warnings)

add_executable(service_bench service_bench.cpp)
target_link_libraries(service_bench PRIVATE telegrasp::runtime benchmark::benchmark telegrasp::warnings)
