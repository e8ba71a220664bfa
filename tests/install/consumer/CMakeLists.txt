# A project of someone else's that uses an installed coba.
cmake_minimum_required(VERSION 3.22)
project(coba_consumer LANGUAGES CXX)
find_package(coba REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE coba::temporal)
