# doline: coupled DEM-BEM solver for cavity growth and sinkhole collapse.
cmake_minimum_required(VERSION 3.25)
project(doline VERSION 0.1.0 LANGUAGES C
        DESCRIPTION "Coupled 2-D DEM-BEM solver for cavity growth and sinkhole collapse")

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DOLINE_OPENMP   "Use OpenMP threads in the DEM loops" ON)
option(DOLINE_MPI      "Build the MPI ensemble driver (needs Open MPI)" ON)
option(DOLINE_WERROR   "Treat compiler warnings as errors" OFF)
option(DOLINE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DOLINE_TESTS    "Build the test suite" ON)

include(GNUInstallDirs)
include(cmake/DolineDependencies.cmake)
include(cmake/DolineHelpers.cmake)
include(cmake/DolineModule.cmake)

# Libraries in dependency order: io <- plot, dem, bem <- coupling <- apps.
if(DOLINE_TESTS)
  enable_testing()
endif()
foreach(dir io plot dem bem coupling apps)
  add_subdirectory(${dir})
endforeach()
if(DOLINE_TESTS)
  add_subdirectory(tests)
endif()

include(cmake/DolinePackage.cmake)
