cmake_minimum_required(VERSION 3.16)
project(neutral_curve CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NEUTRAL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NEUTRAL_BUILD_BENCH "Build the Google Benchmark programs" OFF)
# The instructions of the machine that builds (AVX2 / AVX-512 where it has them): the AD's
# fixed-length derivative loops and Eigen's kernels vectorise, figure 6 about 12% faster, the
# second-order AD of the long-wave gradients 2-3 times (docs/performance.md, session 11). OFF
# for a binary that must run on other x86-64 machines (a cluster's older nodes).
option(NEUTRAL_NATIVE "Compile for the building machine's CPU (-march=native)" ON)

find_package(NOX REQUIRED)          # Trilinos: NOX, LOCA, Sacado, Teuchos (trilinos-all-dev)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(LAPACK REQUIRED)
# Dense LU factorisations (Eigen's PartialPivLU, the largest cost of a trace) through LAPACKE
# into OpenBLAS, about 2x Eigen's own kernels at the pencils' sizes (docs/performance.md). The
# pthread variant, pinned by path: the serial one has no locks, and the tool calls LAPACK from
# several threads at once; OpenBLAS's own threads are set to one (src/core/dense_kernels.cpp).
find_library(OPENBLAS_LIBRARY openblas PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/openblas-pthread NO_DEFAULT_PATH REQUIRED)
find_library(LAPACKE_LIBRARY lapacke REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)   # Debian builds Trilinos with Open MPI
# SuiteSparse UMFPACK (libsuitesparse-dev) for the sparse shift-invert eigensolver.
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)

set(NEUTRAL_WARNINGS -Wall -Wextra -Wpedantic)
if(NEUTRAL_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native NEUTRAL_HAS_MARCH_NATIVE)
  if(NEUTRAL_HAS_MARCH_NATIVE)
    # Without fusing a * b + c into one rounding: with FMA available GCC would fuse where its
    # optimiser happens to see the pattern, and two assemblies of one matrix that make "the
    # same products and sums" (tests/stability/pencil_test.cpp) would differ in the last bit.
    add_compile_options(-march=native -ffp-contract=off)
    # GCC 12's own AVX-512 headers trip its -Wmaybe-uninitialized (GCC bug 105593, the
    # `__Y = __Y` idiom) in every file that includes Eigen: hundreds of false warnings.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      list(APPEND NEUTRAL_WARNINGS -Wno-maybe-uninitialized)
    endif()
  endif()
endif()
# Sacado marks its expression-template members only `inline`, and GCC leaves the larger ones
# (a product's dx(i)) as calls per derivative component: forced, the AD of a residual node
# runs about twice as fast, with the same operations in the same order (no result changes).
add_compile_definitions("SACADO_INLINE_FUNCTION=inline __attribute__((always_inline))")

# The engine: knows nothing of any particular physics.
file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER ENGINE_SOURCES EXCLUDE REGEX "src/app/|src/core/dense_kernels.cpp")
add_library(neutral_engine STATIC ${ENGINE_SOURCES})
# Compiled into each program that links the engine (an initialiser a static library would drop).
target_sources(neutral_engine INTERFACE ${CMAKE_SOURCE_DIR}/src/core/dense_kernels.cpp)
target_compile_definitions(neutral_engine PUBLIC EIGEN_USE_LAPACKE_STRICT)
target_include_directories(neutral_engine PUBLIC include)
target_include_directories(neutral_engine SYSTEM PUBLIC ${NOX_INCLUDE_DIRS} ${UMFPACK_INCLUDE_DIR})
target_link_libraries(neutral_engine PUBLIC ${OPENBLAS_LIBRARY} ${LAPACKE_LIBRARY} Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  trilinos_localapack trilinos_loca trilinos_noxlapack trilinos_nox trilinos_teuchoscore
  trilinos_teuchosparameterlist MPI::MPI_CXX Threads::Threads ${UMFPACK_LIBRARY} ${LAPACK_LIBRARIES})
target_compile_options(neutral_engine PRIVATE ${NEUTRAL_WARNINGS})

# Problems register themselves at static-initialisation time: an OBJECT library keeps every
# registration in the final link.
file(GLOB_RECURSE PROBLEM_SOURCES CONFIGURE_DEPENDS problems/*.cpp)
add_library(neutral_problems OBJECT ${PROBLEM_SOURCES})
target_include_directories(neutral_problems PUBLIC problems)
target_link_libraries(neutral_problems PUBLIC neutral_engine)
target_compile_options(neutral_problems PRIVATE ${NEUTRAL_WARNINGS})

add_executable(neutral_curve src/app/neutral_curve.cpp)
target_link_libraries(neutral_curve PRIVATE neutral_problems neutral_engine CLI11::CLI11)
target_compile_options(neutral_curve PRIVATE ${NEUTRAL_WARNINGS})
target_compile_definitions(neutral_curve PRIVATE NEUTRAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

if(NEUTRAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NEUTRAL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/src/app/try.cpp)
  add_executable(try_it src/app/try.cpp)
  target_link_libraries(try_it PRIVATE neutral_problems neutral_engine)
  target_include_directories(try_it PRIVATE tests problems)
endif()
