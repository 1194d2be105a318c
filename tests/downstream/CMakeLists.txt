# A project outside liraco that uses the installed package: find_package(liraco), one target.
cmake_minimum_required(VERSION 3.25)
project(liraco_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(liraco 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE liraco::liraco)
