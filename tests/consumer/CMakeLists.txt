# A downstream project: finds an installed apfc and runs a few controller updates.
cmake_minimum_required(VERSION 3.22)
project(apfc_consumer CXX)
find_package(apfc REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE apfc::apfc)
