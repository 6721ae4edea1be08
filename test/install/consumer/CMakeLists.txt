# A project outside libquad that uses its installed package (test/install/run.cmake).
cmake_minimum_required(VERSION 3.16)
project(libquad_consumer LANGUAGES CXX)

find_package(libquad 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE libquad::libquad)
