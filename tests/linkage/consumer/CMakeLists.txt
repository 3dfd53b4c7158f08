# An outside project that uses an installed doline.
cmake_minimum_required(VERSION 3.25)
project(doline_consumer LANGUAGES C)
find_package(doline CONFIG REQUIRED)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE doline::io doline::plot doline::dem doline::bem doline::coupling)
