# A host program that uses an installed mesotherm:
#   cmake -S examples/embed -B /tmp/embed -DCMAKE_PREFIX_PATH=<mesotherm install prefix>
#   cmake --build /tmp/embed && /tmp/embed/embed
cmake_minimum_required(VERSION 3.19)
project(mesotherm_embed LANGUAGES CXX)

find_package(mesotherm 0.1 REQUIRED)

add_executable(embed main.cpp)
target_link_libraries(embed PRIVATE mesotherm::mesotherm)
target_compile_features(embed PRIVATE cxx_std_17)
