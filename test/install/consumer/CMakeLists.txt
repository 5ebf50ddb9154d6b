cmake_minimum_required(VERSION 3.16)
project(jaia_aie_consumer LANGUAGES CXX)
find_package(jaia_aie CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE jaia_aie::jaia_aie)
# A firmware's usual strictness: the installed headers must compile cleanly under it.
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion
                                        -Werror)
