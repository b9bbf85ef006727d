# Every dependency is a Debian package. A missing one stops configure with the package to install
# (scripts/setup.sh installs them all).

macro(wingrock_require package apt_package)
  find_package(${package} ${ARGN} QUIET)
  if(NOT ${package}_FOUND)
    message(FATAL_ERROR
      "wingrock: dependency '${package}' not found. Install it with:\n"
      "    apt-get install ${apt_package}\n"
      "or run scripts/setup.sh, which installs every dependency.")
  endif()
endmacro()

wingrock_require(Eigen3 libeigen3-dev 3.4 NO_MODULE)
wingrock_require(SUNDIALS libsundials-dev 6.4)
wingrock_require(HDF5 libhdf5-dev COMPONENTS C)
wingrock_require(tomlplusplus libtomlplusplus-dev)
wingrock_require(CLI11 libcli11-dev)
wingrock_require(nlohmann_json nlohmann-json3-dev)
# Identification: nonlinear least squares (automatic derivatives, covariance) and global search.
wingrock_require(Ceres libceres-dev 2.1)
wingrock_require(NLopt libnlopt-dev 2.7)
# Meshes and flow solutions exchanged with Pointwise, Gmsh, Centaur and ParaView.
wingrock_require(CGNS libcgns-dev)
# Cell partitions for OpenMP now and MPI domain decomposition later (fullorder/cell_partition.hpp).
wingrock_require(METIS libmetis-dev)
wingrock_require(OpenMP "libgomp1 (part of g++)")
# Campaigns spread whole cases over MPI ranks (mpirun, or srun on a cluster).
wingrock_require(MPI "libopenmpi-dev openmpi-bin" COMPONENTS CXX)
if(WINGROCK_BUILD_TESTS)
  wingrock_require(GTest libgtest-dev)
endif()
if(WINGROCK_BUILD_BENCHMARKS)
  wingrock_require(benchmark libbenchmark-dev)
endif()

# Plots are drawn by matplotlib from Debian's python3 (python3-matplotlib); prefer /usr/bin/python3 over
# any other python3 on PATH, which may lack it. The environment variable WINGROCK_PYTHON overrides at run time.
find_program(WINGROCK_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT WINGROCK_PYTHON)
  find_program(WINGROCK_PYTHON NAMES python3)
endif()
if(NOT WINGROCK_PYTHON)
  message(FATAL_ERROR "wingrock: python3 not found (plots). Install it with:\n    apt-get install python3 python3-matplotlib")
endif()
