# A program of one's own that links the installed dqlcs package:
#   cmake --install build/release --prefix /tmp/dqlcs          (or as root, into /usr/local)
#   cmake -S docs/examples/cpp -B /tmp/seeds -DCMAKE_PREFIX_PATH=/tmp/dqlcs && cmake --build /tmp/seeds
#   /tmp/seeds/seeds scenarios/thesis/approach_goal.toml 1-5 40
cmake_minimum_required(VERSION 3.25)
project(dqlcs_seeds LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(dqlcs 0.3 REQUIRED)

add_executable(seeds seeds.cpp)
target_link_libraries(seeds PRIVATE dqlcs::dqlcs)
