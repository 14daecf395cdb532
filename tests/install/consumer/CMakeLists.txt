# A project outside telegrasp that uses an installed copy: find_package(telegrasp), link the exported
# module targets, and compile every installed header on its own (each must be self-contained).
cmake_minimum_required(VERSION 3.25)
project(telegrasp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(telegrasp 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE telegrasp::planning telegrasp::model)
target_compile_definitions(consumer PRIVATE CONSUMER_DATA_DIR="${telegrasp_DATA_DIR}")

# One translation unit per installed header, including only that header.
get_target_property(_inc telegrasp::util INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB_RECURSE _headers RELATIVE "${_inc}" "${_inc}/telegrasp/*.hpp")
list(LENGTH _headers _n)
if(_n LESS 40)
  message(FATAL_ERROR "expected the installed headers under ${_inc}/telegrasp, found ${_n}")
endif()
# Each compiled with only its own module linked: a public header may include only what its module
# links publicly.
foreach(h IN LISTS _headers)
  string(MAKE_C_IDENTIFIER "${h}" _id)
  string(REGEX REPLACE "^telegrasp/([a-z_]+)/.*" "\\1" _module "${h}")
  set(_tu "${CMAKE_CURRENT_BINARY_DIR}/alone/${_id}.cpp")
  file(WRITE "${_tu}.in" "#include \"${h}\"\n")
  configure_file("${_tu}.in" "${_tu}" COPYONLY)
  add_library(alone_${_id} OBJECT "${_tu}")
  target_compile_options(alone_${_id} PRIVATE -O0)
  target_link_libraries(alone_${_id} PRIVATE telegrasp::${_module})
endforeach()
