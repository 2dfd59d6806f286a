find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(neutral_tests ${TEST_SOURCES})
target_link_libraries(neutral_tests PRIVATE neutral_problems neutral_engine GTest::gtest_main)
target_include_directories(neutral_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(neutral_tests PRIVATE
  NEUTRAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" NEUTRAL_BINARY="$<TARGET_FILE:neutral_curve>")
add_dependencies(neutral_tests neutral_curve)
# The MPI test (tests/scene/mpi_test.cpp) exists only where mpirun does.
if(MPIEXEC_EXECUTABLE)
  target_compile_definitions(neutral_tests PRIVATE NEUTRAL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
gtest_discover_tests(neutral_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# A stand-in for neutral_curve's handling of ranks that fail outside a case, run under mpirun
# by the MPI tests (a real scene fails on every rank alike, so cannot fail on one alone).
if(MPIEXEC_EXECUTABLE)
  add_executable(case_ranks_probe core/case_ranks_probe.cpp)
  target_link_libraries(case_ranks_probe PRIVATE neutral_engine)
  add_dependencies(neutral_tests case_ranks_probe)
  target_compile_definitions(neutral_tests PRIVATE NEUTRAL_CASE_RANKS_PROBE="$<TARGET_FILE:case_ranks_probe>")
endif()
