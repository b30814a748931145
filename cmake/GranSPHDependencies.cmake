# Finds the dependencies and defines the interface target gransph_deps that carries the
# backend, real-type and dependency settings to everything that links the engine.
add_library(gransph_deps INTERFACE)

if(GRANSPH_REAL STREQUAL "double")
  target_compile_definitions(gransph_deps INTERFACE GRANSPH_REAL_DOUBLE=1)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(gransph_deps INTERFACE OpenMP::OpenMP_CXX)

find_package(HDF5 REQUIRED COMPONENTS C)
target_include_directories(gransph_deps INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(gransph_deps INTERFACE ${HDF5_C_LIBRARIES})
target_compile_definitions(gransph_deps INTERFACE ${HDF5_C_DEFINITIONS})
set(GRANSPH_HDF5_VERSION "${HDF5_VERSION}")

find_package(CLI11 CONFIG QUIET)
if(CLI11_FOUND)
  target_link_libraries(gransph_deps INTERFACE CLI11::CLI11)
else()
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  target_include_directories(gransph_deps INTERFACE ${CLI11_INCLUDE_DIR})
endif()

find_package(Eigen3 3.3 QUIET NO_MODULE)
if(Eigen3_FOUND)
  set(GRANSPH_EIGEN_VERSION "${Eigen3_VERSION}")
else()
  set(GRANSPH_EIGEN_VERSION "not found")
endif()

set(GRANSPH_VTK_VERSION "not used")
if(GRANSPH_WITH_VTK)
  find_package(VTK QUIET COMPONENTS CommonCore CommonDataModel IOXML)
  if(VTK_FOUND)
    target_link_libraries(gransph_deps INTERFACE ${VTK_LIBRARIES})
    target_compile_definitions(gransph_deps INTERFACE GRANSPH_HAVE_VTK=1)
    set(GRANSPH_VTK_VERSION "${VTK_VERSION}")
  else()
    set(GRANSPH_VTK_VERSION "not found")
  endif()
endif()

if(GRANSPH_BACKEND STREQUAL "cuda")
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 90)
  endif()
  enable_language(CUDA)
  set(CMAKE_CUDA_STANDARD 17)
  set(CMAKE_CUDA_STANDARD_REQUIRED ON)
  find_package(CUDAToolkit REQUIRED)
  target_compile_definitions(gransph_deps INTERFACE GRANSPH_BACKEND_CUDA=1)
  # Blocks of 128 threads per SM that a kernel must fit when its functor names no kMinBlocksPerSM (backend.hpp);
  # 0: no bound, the compiler picks the registers; 8 caps at 64 registers. For experiments (docs/performance.md,
  # session 13: a global 8 cost the 3D two-phase rates pass 27 %).
  set(GRANSPH_CUDA_MIN_BLOCKS "0" CACHE STRING "CUDA __launch_bounds__ minimum blocks per SM (0: none)")
  target_compile_definitions(gransph_deps INTERFACE GRANSPH_CUDA_MIN_BLOCKS=${GRANSPH_CUDA_MIN_BLOCKS})
  target_link_libraries(gransph_deps INTERFACE CUDA::cudart)
  target_compile_options(gransph_deps INTERFACE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr --extended-lambda -Xcompiler=-fopenmp>)
  set(GRANSPH_ARCH "sm_${CMAKE_CUDA_ARCHITECTURES}")
  set(GRANSPH_THRUST_SOURCE "CUDA toolkit ${CUDAToolkit_VERSION} (CCCL)")
else()
  target_compile_definitions(gransph_deps INTERFACE GRANSPH_BACKEND_CPU=1
                             THRUST_DEVICE_SYSTEM=THRUST_DEVICE_SYSTEM_OMP)
  # Thrust for the OpenMP system: Debian's libthrust-dev, else the CUDA toolkit's CCCL headers.
  find_path(GRANSPH_THRUST_INCLUDE thrust/version.h
            HINTS /usr/include /usr/local/cuda/include/cccl /usr/local/cuda/targets/x86_64-linux/include/cccl)
  if(NOT GRANSPH_THRUST_INCLUDE)
    message(FATAL_ERROR "Thrust headers not found: install libthrust-dev (Debian) or the CUDA toolkit")
  endif()
  target_include_directories(gransph_deps SYSTEM INTERFACE ${GRANSPH_THRUST_INCLUDE})
  set(GRANSPH_ARCH "${CMAKE_SYSTEM_PROCESSOR}")
  set(GRANSPH_THRUST_SOURCE "${GRANSPH_THRUST_INCLUDE}")
endif()

if(GRANSPH_SANITIZE)
  target_compile_options(gransph_deps INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined -fno-omit-frame-pointer>)
  target_link_options(gransph_deps INTERFACE -fsanitize=address,undefined)
endif()

# In the CUDA backend the engine's .cpp sources (which include the kernel functors) are compiled by nvcc:
# one source, two backends.
function(gransph_backend_sources)
  if(GRANSPH_BACKEND STREQUAL "cuda")
    set_source_files_properties(${ARGN} PROPERTIES LANGUAGE CUDA)
  endif()
endfunction()
