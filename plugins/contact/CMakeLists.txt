# The LAMMPS plugin of the saltation project, built against the LAMMPS of the PyPI wheel.
# saltation/plugins/contact_plugin.py runs this (part of `make setup`); by hand:
#   cmake -S plugins/contact -B plugins/contact/build -DLAMMPS_ROOT=<site-packages>/lammps \
#         -DMPI_CXX_COMPILER=<venv>/bin/mpicxx -DSALTATION_LAMMPS_VERSION="22 Jul 2025"
#   cmake --build plugins/contact/build
cmake_minimum_required(VERSION 3.16)
project(saltation_contact CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -fno-math-errno: sqrt of a negative number is never taken here; it lets sqrt inline
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -fno-math-errno")

if(NOT SALTATION_LAMMPS_VERSION)
  message(FATAL_ERROR "set -DSALTATION_LAMMPS_VERSION to the LAMMPS version string, e.g. \"22 Jul 2025\"")
endif()

# The wheel ships LAMMPS's package config, but its paths point one folder above the
# wheel's files (site-packages/include, site-packages/liblammps.so.0), so the target
# is declared here from LAMMPS_ROOT, the wheel's `lammps` folder: its headers, its
# library, the LAMMPS_SMALLBIG integer sizes it was built with, and MPICH (from the
# mpich wheel; give -DMPI_CXX_COMPILER=<venv>/bin/mpicxx).
if(NOT LAMMPS_ROOT OR NOT EXISTS "${LAMMPS_ROOT}/include/lammps/pair.h")
  message(FATAL_ERROR "set -DLAMMPS_ROOT to the folder of the LAMMPS wheel (site-packages/lammps)")
endif()
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(lammps_wheel SHARED IMPORTED)
set_target_properties(lammps_wheel PROPERTIES
  IMPORTED_LOCATION "${LAMMPS_ROOT}/liblammps.so.0"
  INTERFACE_INCLUDE_DIRECTORIES "${LAMMPS_ROOT}/include/lammps"
  INTERFACE_COMPILE_DEFINITIONS "LAMMPS_SMALLBIG"
  INTERFACE_LINK_LIBRARIES MPI::MPI_CXX)

add_library(saltation_contact MODULE
  plugin.cpp pair_saltation_contact.cpp fix_saltation_step.cpp discrete_damping.cpp)
target_link_libraries(saltation_contact PRIVATE lammps_wheel)
target_compile_definitions(saltation_contact PRIVATE
  SALTATION_LAMMPS_VERSION="${SALTATION_LAMMPS_VERSION}")
set_target_properties(saltation_contact PROPERTIES PREFIX "" SUFFIX ".so")
