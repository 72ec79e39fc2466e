# sph/: the SPH library (fluid, walls, rigid-body particles, SPH magnetostatics).
# Plain C++17 + OpenMP + Eigen; it includes neither fem/ nor src/.
file(GLOB MAGCHAIN_SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(magchain_sph STATIC ${MAGCHAIN_SPH_SOURCES})
target_include_directories(magchain_sph PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(magchain_sph PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen)
target_compile_options(magchain_sph PRIVATE ${MAGCHAIN_FAST_FLAGS})
if(MAGCHAIN_NATIVE)
  target_compile_options(magchain_sph PRIVATE -march=native)
endif()
