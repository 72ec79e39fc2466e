# sph/: the SPH library (fluid, walls, rigid-body particles, SPH magnetostatics).
# Plain C++17 + OpenMP + Eigen; it includes neither fem/ nor src/.
file(GLOB MAGCHAIN_SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(magchain_sph STATIC ${MAGCHAIN_SPH_SOURCES})
target_include_directories(magchain_sph PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(magchain_sph PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen)
target_compile_options(magchain_sph PRIVATE ${MAGCHAIN_FAST_FLAGS})
if(MAGCHAIN_NATIVE)
  target_compile_options(magchain_sph PRIVATE -march=native)
  # With AVX Eigen would align heap blocks to 32/64 bytes in its inline allocators, while
  # the rest of the program (built for the baseline x86-64) uses 16: the two inline
  # definitions must agree (one-definition rule), or memory allocated by one is freed by
  # the other. Keep Eigen's baseline alignment in sph/.
  target_compile_definitions(magchain_sph PRIVATE EIGEN_MAX_ALIGN_BYTES=16
                                                  EIGEN_MAX_STATIC_ALIGN_BYTES=16)
endif()
