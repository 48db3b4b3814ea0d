# An outside project using an installed nullspace:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
# It only evaluates models, so it asks for the runtime component and links
# nullspace::runtime (Eigen and nlohmann-json; no Ceres, BLAS or glog).
cmake_minimum_required(VERSION 3.18)
project(nullspace_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(nullspace 0.1 REQUIRED COMPONENTS runtime)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE nullspace::runtime)
