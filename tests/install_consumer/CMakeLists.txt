# A project outside flexsim's source tree that uses the installed package (tests/install_tree.py):
#   cmake -S tests/install_consumer -B B -DCMAKE_PREFIX_PATH=INSTALLED && cmake --build B
cmake_minimum_required(VERSION 3.20)
project(flexsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(flexsim 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE flexsim::scene)
