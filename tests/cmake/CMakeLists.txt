# A CMake consumer of the installed tvg (make cmake-check): find_package from CMAKE_PREFIX_PATH,
# then the README's C example linked once with tvg::tvg and once with tvg::tvg_static.
cmake_minimum_required(VERSION 3.13)
project(tvg_consumer C)

# A newer major version than the installed one must not be found.
find_package(tvg 99.0 CONFIG QUIET)
if(tvg_FOUND)
  message(FATAL_ERROR "tvg ${tvg_VERSION} accepted for find_package(tvg 99.0)")
endif()

find_package(tvg ${TVG_EXPECT_VERSION} CONFIG REQUIRED)
if(NOT tvg_VERSION STREQUAL TVG_EXPECT_VERSION)
  message(FATAL_ERROR "found tvg ${tvg_VERSION}, expected ${TVG_EXPECT_VERSION}")
endif()
message(STATUS "tvg ${tvg_VERSION} from ${tvg_DIR}")

add_executable(readme_shared ${TVG_EXAMPLE})
target_link_libraries(readme_shared PRIVATE tvg::tvg)
add_executable(readme_static ${TVG_EXAMPLE})
target_link_libraries(readme_static PRIVATE tvg::tvg_static)
