# A minimal program using the installed ancfdae package (built by CI against the install tree).
cmake_minimum_required(VERSION 3.18)
project(ancfdae_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ancfdae CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ancfdae::engine)
