# An engine that links the INSTALLED runtime: configure with
#   -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.20)
project(lrc_consumer_find_package LANGUAGES C CXX)

find_package(lrc REQUIRED)

add_executable(app ../main.cpp)
target_compile_features(app PRIVATE cxx_std_17)
target_link_libraries(app PRIVATE lrc::runtime)

# The C interface from a pure C99 translation unit (CMake links it with the C++
# driver because lrc::runtime's link language is CXX).
add_executable(c_api_test ../c_api_test.c)
set_target_properties(c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(c_api_test PRIVATE -Wall -Wextra -Wpedantic -Werror)
endif()
target_link_libraries(c_api_test PRIVATE lrc::runtime)
# lrc_version() must report the version of the package found (lrcConfigVersion.cmake).
target_compile_definitions(c_api_test PRIVATE LRC_EXPECTED_VERSION="${lrc_VERSION}")
find_library(LRC_CONSUMER_LIBM m)
if(LRC_CONSUMER_LIBM)
  target_link_libraries(c_api_test PRIVATE ${LRC_CONSUMER_LIBM})
endif()
