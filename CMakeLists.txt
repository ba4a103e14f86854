cmake_minimum_required(VERSION 3.25)
project(ttlab LANGUAGES CXX)

# One static library per source folder. Sources are globbed so that each concept is just a
# header/source pair dropped into its folder; the target links below are the layering contract
# (experiments -> policies, sim, vision -> core), so a wrong include fails to link.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TTLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(TTLAB_SANITIZE)
  # Configured as a Debug build so Eigen's and the standard library's assertions stay on (no
  # NDEBUG); -O1 -g1 (appended, so they win over Debug's -O0 -g) keep the sanitized suite and its
  # compilation fast enough for CI while reports still name file and line.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# The real-time kernels are arithmetic-bound: ProMP joint-space conditioning (a rank-D update of
# Sigma_w) runs ~2x faster with AVX2/FMA than with x86-64's SSE2 baseline (README, "ProMPs").
# x86-64-v3 (AVX2, FMA: Intel since 2013, AMD since 2015) rather than -march=native, so that every
# such machine runs the same code and gets the same numbers; a host without it keeps the baseline,
# and -DTTLAB_ARCH= forces the baseline anywhere.
include(CheckCXXSourceRuns)
check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                      TTLAB_HOST_HAS_AVX2_FMA)
if(TTLAB_HOST_HAS_AVX2_FMA)
  set(ttlab_default_arch "x86-64-v3")
else()
  set(ttlab_default_arch "")
endif()
set(TTLAB_ARCH "${ttlab_default_arch}" CACHE STRING "Value for -march= (empty: the compiler's default target)")
if(TTLAB_ARCH)
  add_compile_options(-march=${TTLAB_ARCH})
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Loading LibTorch costs ~0.9 s per process; binaries that use none of it should not load it.
add_link_options(-Wl,--as-needed)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_package(Torch REQUIRED)

# Debian's mujocoConfig.cmake pulls in OpenGL and names a qhull include directory that is not
# always installed; we render with OSMesa, so we import libmujoco directly.
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR NAMES mujoco/mujoco.h REQUIRED)
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)
add_library(ttlab_mujoco INTERFACE)
target_include_directories(ttlab_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(ttlab_mujoco INTERFACE ${MUJOCO_LIBRARY} ${OSMESA_LIBRARY})

# LibTorch headers cost ~20 s and 1.2 GB per translation unit: only targets that need them link it.
add_library(ttlab_torch INTERFACE)
target_link_libraries(ttlab_torch INTERFACE ${TORCH_LIBRARIES})
target_include_directories(ttlab_torch SYSTEM INTERFACE ${TORCH_INCLUDE_DIRS})

function(ttlab_folder_library name folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.cc)
  if(srcs)
    add_library(${name} STATIC ${srcs})
  else()
    add_library(${name} INTERFACE)
  endif()
  get_target_property(type ${name} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${name} INTERFACE ${CMAKE_SOURCE_DIR})
  else()
    target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
  endif()
endfunction()

# Folders may still be empty (interface-only targets): usage requirements go through these.
function(ttlab_scope name out)
  get_target_property(type ${name} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(${out} INTERFACE PARENT_SCOPE)
  else()
    set(${out} PUBLIC PARENT_SCOPE)
  endif()
endfunction()

function(ttlab_link name)
  ttlab_scope(${name} scope)
  target_link_libraries(${name} ${scope} ${ARGN})
endfunction()

ttlab_folder_library(ttlab_core core)
ttlab_link(ttlab_core Eigen3::Eigen)

# Neural forecasters: core's math with LibTorch, kept apart so core itself links Eigen only.
ttlab_folder_library(ttlab_core_nn core/nn)
ttlab_link(ttlab_core_nn ttlab_core ttlab_torch)

ttlab_folder_library(ttlab_vision vision)
ttlab_link(ttlab_vision ttlab_core ${OpenCV_LIBS} yaml-cpp)
ttlab_scope(ttlab_vision vision_scope)
target_include_directories(ttlab_vision SYSTEM ${vision_scope} ${OpenCV_INCLUDE_DIRS})

ttlab_folder_library(ttlab_sim sim)
ttlab_link(ttlab_sim ttlab_core ttlab_mujoco Threads::Threads)
ttlab_scope(ttlab_sim sim_scope)
target_compile_definitions(ttlab_sim ${sim_scope} TTLAB_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")

ttlab_folder_library(ttlab_policies policies)
ttlab_link(ttlab_policies ttlab_core)

# The harness: configs, sweeps, results. Experiment runners and CLI subcommands register
# themselves from their own translation units, so the library is linked whole.
ttlab_folder_library(ttlab_experiments experiments)
ttlab_link(ttlab_experiments ttlab_core ttlab_core_nn ttlab_vision ttlab_sim ttlab_policies
           yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads ${OpenCV_LIBS})
target_compile_definitions(ttlab_experiments PUBLIC
  TTLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}" TTLAB_CONFIGS_DIR="${CMAKE_SOURCE_DIR}/configs")

# The default config of `ttlab run` is embedded in the binary, so it runs without a checkout.
set(TTLAB_DEFAULT_CONFIG ${CMAKE_SOURCE_DIR}/configs/quickstart.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TTLAB_DEFAULT_CONFIG})
file(READ ${TTLAB_DEFAULT_CONFIG} TTLAB_DEFAULT_CONFIG_TEXT)
configure_file(${CMAKE_SOURCE_DIR}/experiments/cli/default_config.h.in
               ${CMAKE_BINARY_DIR}/generated/default_config.h @ONLY)

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/experiments/cli/*.cc)
add_executable(ttlab ${cli_srcs})
target_include_directories(ttlab PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(ttlab PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,ttlab_experiments>"
                      ttlab_core_nn ttlab_vision ttlab_sim ttlab_policies ttlab_core)

# One benchmark binary per area: experiments/bench/<area>_bench.cc -> build/bin/<area>_bench.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/experiments/bench/*_bench.cc)
foreach(src ${bench_srcs})
  get_filename_component(bench ${src} NAME_WE)
  add_executable(${bench} ${src})
  target_link_libraries(${bench} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,ttlab_experiments>"
                        benchmark::benchmark)
endforeach()

# Tests mirror the source tree: tests/<folder>/*_test.cc -> one GoogleTest binary per folder.
enable_testing()
include(GoogleTest)
# The unit tests alone (no experiment runs), for the sanitizer build in CI.
add_custom_target(unit_tests)
set(ttlab_test_links_core ttlab_core)
set(ttlab_test_links_core_nn ttlab_core_nn)
set(ttlab_test_links_vision ttlab_vision)
set(ttlab_test_links_sim ttlab_sim)
set(ttlab_test_links_policies ttlab_policies)
set(ttlab_test_links_experiments "$<LINK_LIBRARY:WHOLE_ARCHIVE,ttlab_experiments>")
foreach(folder core core/nn vision sim policies experiments)
  file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${folder}/*_test.cc)
  if(test_srcs)
    string(REPLACE "/" "_" tname ${folder})
    add_executable(${tname}_tests ${test_srcs})
    target_link_libraries(${tname}_tests PRIVATE ${ttlab_test_links_${tname}}
                          GTest::gtest GTest::gtest_main GTest::gmock)
    target_compile_definitions(${tname}_tests PRIVATE
      TTLAB_BIN="${CMAKE_BINARY_DIR}/bin/ttlab" TTLAB_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    if(tname STREQUAL "experiments")
      add_dependencies(${tname}_tests ttlab)
    else()
      add_dependencies(unit_tests ${tname}_tests)
    endif()
    gtest_discover_tests(${tname}_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${tname})
  endif()
endforeach()
