# A project of one's own that uses an installed isoring:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-consumer
#   build-consumer/consumer [GRAPH]     (default: the installed paper.yaml)
cmake_minimum_required(VERSION 3.20)
project(isoring_consumer LANGUAGES CXX)

find_package(isoring REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE isoring::isoring)
target_compile_definitions(consumer PRIVATE DEFAULT_GRAPH="${isoring_GRAPHS_DIR}/paper.yaml")
