find_package(benchmark REQUIRED)
add_executable(neutral_bench neutral_bench.cpp)
target_link_libraries(neutral_bench PRIVATE neutral_problems neutral_engine benchmark::benchmark)
target_include_directories(neutral_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
