# A render host's build against an installed wake: find_package(wake) and wake::client only.
cmake_minimum_required(VERSION 3.25)
project(wake_consumer LANGUAGES CXX)
find_package(wake 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE wake::client)
