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

# ThreadSanitizer build of the harness's thread pool (`--jobs`): only the target
# harness_tsan_tests (label tsan), the harness's own tests with their test runners, which need no
# lab; a separate build folder, since TSan and ASan cannot be combined.
option(TTLAB_TSAN "Build harness_tsan_tests with ThreadSanitizer" OFF)
if(TTLAB_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=thread)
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

# libFuzzer targets (tests/fuzz/): configure a separate build with CC=clang CXX=clang++
# -DTTLAB_FUZZ=ON. Everything is instrumented (coverage, ASan, UBSan) except the LibTorch half of
# ttlab_nn: clang 14 cannot compile LibTorch's headers as C++20, so that library is taken from an
# ordinary gcc build (TTLAB_FUZZ_NN_LIBRARY, e.g. build/libttlab_nn.a); its file-format parser,
# ttlab_nn_format, has no LibTorch and is instrumented like the rest.
option(TTLAB_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
set(TTLAB_FUZZ_NN_LIBRARY "" CACHE FILEPATH "gcc-built libttlab_nn.a for TTLAB_FUZZ builds")
if(TTLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TTLAB_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  if(NOT EXISTS "${TTLAB_FUZZ_NN_LIBRARY}")
    message(FATAL_ERROR "TTLAB_FUZZ: set TTLAB_FUZZ_NN_LIBRARY to a gcc build's libttlab_nn.a")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Loading LibTorch costs ~0.9 s per process; binaries that use none of it should not load it.
add_link_options(-Wl,--as-needed)
# Libraries that go into the shared modules (below) as well as into the executables are compiled
# as position-independent code; -fno-semantic-interposition keeps GCC inlining their functions as
# it does for executables (nothing interposes them: the modules export one function each).
function(ttlab_position_independent)
  foreach(target ${ARGN})
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endforeach()
endfunction()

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
# sim/renderer.h: OSMesa by default; TTLAB_RENDER_EGL=ON renders through an EGL context instead.
option(TTLAB_RENDER_EGL "Render with an EGL context (a GPU's driver) instead of OSMesa" OFF)
if(TTLAB_RENDER_EGL)
  find_library(GL_CONTEXT_LIBRARY NAMES EGL REQUIRED)
else()
  find_library(GL_CONTEXT_LIBRARY NAMES OSMesa REQUIRED)
endif()
add_library(ttlab_mujoco INTERFACE)
target_include_directories(ttlab_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(ttlab_mujoco INTERFACE ${MUJOCO_LIBRARY} ${GL_CONTEXT_LIBRARY})

# LibTorch headers cost ~20 s and 1.2 GB per translation unit: only targets that need them link it.
add_library(ttlab_torch INTERFACE)
target_link_libraries(ttlab_torch INTERFACE ${TORCH_LIBRARIES})
target_include_directories(ttlab_torch SYSTEM INTERFACE ${TORCH_INCLUDE_DIRS})

# One static library per source folder (core and experiments/ have several, by domain). Sources
# are globbed: a concept is a header/source pair dropped into its folder.
function(ttlab_library name)
  cmake_parse_arguments(arg "" "" "GLOBS;EXCLUDE" ${ARGN})
  set(srcs)
  foreach(glob ${arg_GLOBS})
    file(GLOB_RECURSE found CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${glob})
    list(APPEND srcs ${found})
  endforeach()
  foreach(pattern ${arg_EXCLUDE})
    list(FILTER srcs EXCLUDE REGEX "${pattern}")
  endforeach()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
endfunction()

# core's utilities (its top-level files: random streams, order statistics, Gaussians) are all the
# harness needs of core, so the harness, and its ThreadSanitizer build, compile none of core's
# algorithms.
ttlab_library(ttlab_core_utilities GLOBS core/order_statistics.cc core/gaussian.cc)
target_link_libraries(ttlab_core_utilities PUBLIC Eigen3::Eigen)
ttlab_library(ttlab_core GLOBS core/*.cc
              EXCLUDE "/core/forecast/nn/" "/core/order_statistics\\.cc$" "/core/gaussian\\.cc$")
target_link_libraries(ttlab_core PUBLIC ttlab_core_utilities Eigen3::Eigen)

# Neural forecasters: core's math with LibTorch, kept apart so core itself links Eigen only. Their
# model-file format and the TVAE's output names (no LibTorch) are a library of their own, so that
# the format can be fuzzed and configs read without LibTorch.
ttlab_library(ttlab_nn_format GLOBS core/forecast/nn/model_file.cc core/forecast/nn/tvae_output.cc)
target_link_libraries(ttlab_nn_format PUBLIC Eigen3::Eigen)
if(TTLAB_FUZZ)
  add_library(ttlab_nn STATIC IMPORTED)
  set_target_properties(ttlab_nn PROPERTIES IMPORTED_LOCATION "${TTLAB_FUZZ_NN_LIBRARY}")
  target_link_libraries(ttlab_nn INTERFACE ttlab_nn_format ttlab_core ttlab_torch)
else()
  ttlab_library(ttlab_nn GLOBS core/forecast/nn/*.cc EXCLUDE "/model_file\\.cc$" "/tvae_output\\.cc$")
  target_link_libraries(ttlab_nn PUBLIC ttlab_nn_format ttlab_core ttlab_torch)
endif()

ttlab_library(ttlab_vision GLOBS vision/*.cc)
target_link_libraries(ttlab_vision PUBLIC ttlab_core ${OpenCV_LIBS} yaml-cpp)
target_include_directories(ttlab_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

ttlab_library(ttlab_sim GLOBS sim/*.cc)
target_link_libraries(ttlab_sim PUBLIC ttlab_core ttlab_mujoco Threads::Threads)
target_compile_definitions(ttlab_sim PRIVATE TTLAB_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
if(TTLAB_RENDER_EGL)
  target_compile_definitions(ttlab_sim PRIVATE TTLAB_RENDER_EGL)
endif()

ttlab_library(ttlab_policies GLOBS policies/*.cc)
target_link_libraries(ttlab_policies PUBLIC ttlab_core)

# experiments/ in four rooms. The harness (configs, sweeps, results, reports) knows nothing of the
# lab: yaml-cpp, JSON and core's utilities only.
ttlab_library(ttlab_harness GLOBS experiments/harness/*.cc)
target_link_libraries(ttlab_harness PUBLIC ttlab_core_utilities yaml-cpp nlohmann_json::nlohmann_json
                      Threads::Threads)
target_compile_definitions(ttlab_harness PRIVATE TTLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The wiring: sim's world and vision behind the policies' interfaces, flight data sets, forecasters.
# LibTorch (ttlab_nn), OSMesa (sim/renderer) and OpenCV's videoio and imgcodecs are reached only
# through the modules below (experiments/lab/module_loader.h): the lab links neither, so `ttlab`
# starts without them and a direct call into them fails to link.
ttlab_library(ttlab_lab GLOBS experiments/lab/*.cc EXCLUDE "/experiments/lab/modules/")
target_link_libraries(ttlab_lab PUBLIC ttlab_harness ttlab_core ttlab_nn_format ttlab_vision
                      ttlab_sim ttlab_policies ${CMAKE_DL_LIBS})
target_compile_definitions(ttlab_lab PRIVATE TTLAB_MODULE_DIR="${CMAKE_BINARY_DIR}/bin")

# Shared modules, loaded on first use (experiments/lab/module_loader.h): build/bin/libNAME.so from
# one source each in experiments/lab/modules/, exporting only their entry point.
function(ttlab_module name source)
  add_library(${name} MODULE ${CMAKE_SOURCE_DIR}/${source})
  set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_options(${name} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
endfunction()
ttlab_module(ttlab_media_module experiments/lab/modules/media_module.cc)
target_link_libraries(ttlab_media_module PRIVATE ttlab_sim opencv_core opencv_imgcodecs opencv_videoio
                      ${CMAKE_DL_LIBS})
target_include_directories(ttlab_media_module SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
set(ttlab_modules ttlab_media_module)
ttlab_position_independent(ttlab_core_utilities ttlab_core ttlab_sim)
if(NOT TTLAB_FUZZ)
  # (A fuzz build takes ttlab_nn from a gcc build, TTLAB_FUZZ_NN_LIBRARY, and has no such module.)
  ttlab_module(ttlab_nn_module experiments/lab/modules/nn_module.cc)
  target_link_libraries(ttlab_nn_module PRIVATE ttlab_nn)
  list(APPEND ttlab_modules ttlab_nn_module)
  ttlab_position_independent(ttlab_nn ttlab_nn_format)
endif()

# Experiment runners register themselves from their own translation units, so whatever links them
# links the archive whole.
ttlab_library(ttlab_runners GLOBS experiments/runners/*.cc)
target_link_libraries(ttlab_runners PUBLIC ttlab_lab ttlab_harness)

# The default config of `ttlab run` is embedded in the binary, so it runs without a checkout.
set(TTLAB_DEFAULT_CONFIG ${CMAKE_SOURCE_DIR}/configs/quickstart.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TTLAB_DEFAULT_CONFIG})
file(READ ${TTLAB_DEFAULT_CONFIG} TTLAB_DEFAULT_CONFIG_TEXT)
configure_file(${CMAKE_SOURCE_DIR}/experiments/cli/default_config.h.in
               ${CMAKE_BINARY_DIR}/generated/default_config.h @ONLY)

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/experiments/cli/*.cc)
add_executable(ttlab ${cli_srcs})
target_include_directories(ttlab PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(ttlab PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,ttlab_runners>" ttlab_lab
                      ttlab_harness CLI11::CLI11)
add_dependencies(ttlab ${ttlab_modules})

# One benchmark binary per area: experiments/bench/<area>_bench.cc -> build/bin/<area>_bench, each
# linking only what it includes.
# Runners register themselves at static initialisation: a bench that runs one links them whole.
set(ttlab_bench_links_coffee_bench "$<LINK_LIBRARY:WHOLE_ARCHIVE,ttlab_runners>" ttlab_lab
    ttlab_harness)
set(ttlab_bench_links_forecast_bench ttlab_nn)
set(ttlab_bench_links_policy_bench ttlab_lab ttlab_nn)
set(ttlab_bench_links_promp_bench ttlab_lab)
set(ttlab_bench_links_render_bench ttlab_sim ttlab_vision)
set(ttlab_bench_links_sim_bench ttlab_sim)
set(ttlab_bench_links_vision_bench ttlab_vision)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/experiments/bench/*_bench.cc)
foreach(src ${bench_srcs})
  get_filename_component(bench ${src} NAME_WE)
  if(NOT DEFINED ttlab_bench_links_${bench})
    message(FATAL_ERROR "${src}: name the libraries it links in CMakeLists.txt (ttlab_bench_links_${bench})")
  endif()
  add_executable(${bench} ${src})
  target_link_libraries(${bench} PRIVATE ${ttlab_bench_links_${bench}} benchmark::benchmark)
  # For a bench that times a config of configs/ as the harness runs it.
  target_compile_definitions(${bench} PRIVATE TTLAB_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()

# Tests mirror the source tree: one GoogleTest binary per target, from the tests/ folder that
# mirrors it.
enable_testing()
include(GoogleTest)
# The unit tests alone (no experiment runs), for the sanitizer build in CI.
add_custom_target(unit_tests)
function(ttlab_tests name label)
  cmake_parse_arguments(arg "" "" "GLOBS;EXCLUDE;LINKS" ${ARGN})
  set(srcs)
  foreach(glob ${arg_GLOBS})
    file(GLOB_RECURSE found CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${glob})
    list(APPEND srcs ${found})
  endforeach()
  foreach(pattern ${arg_EXCLUDE})
    list(FILTER srcs EXCLUDE REGEX "${pattern}")
  endforeach()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${arg_LINKS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    TTLAB_BIN="${CMAKE_BINARY_DIR}/bin/ttlab" TTLAB_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${label})
endfunction()

ttlab_tests(core_tests core GLOBS tests/core/*_test.cc EXCLUDE "/tests/core/forecast/nn/" LINKS ttlab_core)
ttlab_tests(nn_tests nn GLOBS tests/core/forecast/nn/*_test.cc LINKS ttlab_nn)
ttlab_tests(vision_tests vision GLOBS tests/vision/*_test.cc LINKS ttlab_vision)
ttlab_tests(sim_tests sim GLOBS tests/sim/*_test.cc LINKS ttlab_sim)
ttlab_tests(policies_tests policies GLOBS tests/policies/*_test.cc LINKS ttlab_policies)
add_dependencies(unit_tests core_tests nn_tests vision_tests sim_tests policies_tests)
if(TTLAB_TSAN)
  ttlab_tests(harness_tsan_tests tsan GLOBS tests/experiments/harness/harness_test.cc
              tests/experiments/harness/shard_test.cc LINKS ttlab_harness)
endif()
ttlab_tests(experiments_tests experiments GLOBS tests/experiments/*_test.cc
            EXCLUDE "/tests/experiments/slurm/"
            LINKS "$<LINK_LIBRARY:WHOLE_ARCHIVE,ttlab_runners>" ttlab_lab ttlab_harness)
add_dependencies(experiments_tests ttlab ${ttlab_modules})
# `ttlab slurm` on a one-node Slurm cluster that the tests start (label slurm; skipped without root).
ttlab_tests(slurm_tests slurm GLOBS tests/experiments/slurm/*_test.cc LINKS ttlab_harness)
add_dependencies(slurm_tests ttlab)

# Fuzzing: the entry functions (tests/fuzz/fuzz_entries.h) serve both the libFuzzer targets and
# fuzz_tests, which replays the committed corpora and regression inputs in the ordinary build.
function(ttlab_fuzz_entries name)
  add_library(${name} STATIC ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_entries.cc)
  target_link_libraries(${name} PUBLIC "$<LINK_LIBRARY:WHOLE_ARCHIVE,ttlab_runners>" ttlab_lab
                        ttlab_harness ttlab_nn)
  target_compile_definitions(${name} PRIVATE TTLAB_FUZZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endfunction()
if(TTLAB_FUZZ)
  ttlab_fuzz_entries(ttlab_fuzz_entries)
  file(GLOB fuzz_mains CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/*)
  add_custom_target(fuzz_targets)
  foreach(dir ${fuzz_mains})
    get_filename_component(target ${dir} NAME)
    add_executable(${target}_fuzz ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_main.cc)
    target_compile_definitions(${target}_fuzz PRIVATE TTLAB_FUZZ_TARGET="${target}")
    target_link_libraries(${target}_fuzz PRIVATE ttlab_fuzz_entries)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets ${target}_fuzz)
  endforeach()
else()
  ttlab_fuzz_entries(ttlab_fuzz_replay)
  ttlab_tests(fuzz_tests fuzz GLOBS tests/fuzz/*_test.cc LINKS ttlab_fuzz_replay)
endif()
