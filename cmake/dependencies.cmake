# All third-party dependencies come from Debian packages (scripts/setup.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d video)
find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)

# SuiteSparse 5.x on Debian ships no CMake config: find CHOLMOD by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(suitesparse_cholmod INTERFACE)
target_include_directories(suitesparse_cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(suitesparse_cholmod INTERFACE ${CHOLMOD_LIBRARY})

# HDF5 C++ API as one interface target.
add_library(hdf5_cpp_iface INTERFACE)
target_include_directories(hdf5_cpp_iface INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(hdf5_cpp_iface INTERFACE ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_compile_definitions(hdf5_cpp_iface INTERFACE ${HDF5_DEFINITIONS})

# OpenBLAS (OpenMP build) for the big GEMMs in nn, when available.
set(STICKBOT_HAVE_BLAS OFF)
if(STICKBOT_BLAS)
  find_path(OPENBLAS_INCLUDE_DIR cblas.h PATHS /usr/include/x86_64-linux-gnu/openblas-openmp
            /usr/include/openblas NO_DEFAULT_PATH)
  find_library(OPENBLAS_LIBRARY openblas PATHS /usr/lib/x86_64-linux-gnu/openblas-openmp)
  if(OPENBLAS_INCLUDE_DIR AND OPENBLAS_LIBRARY)
    set(STICKBOT_HAVE_BLAS ON)
    message(STATUS "stickbot: nn GEMMs use OpenBLAS ${OPENBLAS_LIBRARY}")
  else()
    message(STATUS "stickbot: OpenBLAS (libopenblas-openmp-dev) not found, nn GEMMs use Eigen")
  endif()
endif()

find_package(GTest)
find_package(benchmark)
