# A project outside magpile that uses its installed libraries through find_package (tests/install_consumer.sh
# configures it with CMAKE_PREFIX_PATH=<install prefix>).
cmake_minimum_required(VERSION 3.25)
project(magpile_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(magpile 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE magpile::core magpile::particles)
