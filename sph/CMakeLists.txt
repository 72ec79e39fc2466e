# sph/: the SPH library (fluid, walls, rigid-body particles, SPH magnetostatics).
# Plain C++17 + OpenMP + Eigen; it includes neither fem/ nor src/.
file(GLOB MAGCHAIN_SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(magchain_sph STATIC ${MAGCHAIN_SPH_SOURCES})
target_include_directories(magchain_sph PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(magchain_sph PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen)
target_compile_options(magchain_sph PRIVATE ${MAGCHAIN_FAST_FLAGS})
if(MAGCHAIN_NATIVE)
  target_compile_options(magchain_sph PRIVATE -march=native)
  # With AVX Eigen aligns heap blocks to 32/64 bytes in its inline allocators, while the
  # rest of the program (built for the baseline x86-64) uses 16 and plain malloc/free. The
  # defines below keep fixed-size objects at 16, but Eigen 3.4 still aligns heap blocks to
  # the ideal (EIGEN_DEFAULT_ALIGN_BYTES = max(ideal, EIGEN_MAX_ALIGN_BYTES)): memory Eigen
  # allocates in sph/ must not be freed outside it. So sph/'s interfaces pass no Eigen
  # objects (plain std::vector; Eigen::Map inside), and its Eigen temporaries stay local.
  # Nor may sph/ emit out-of-line dense decompositions that libgmsh (built with Eigen) also
  # exports, e.g. ColPivHouseholderQR<MatrixXd>: the executable's copy interposes on gmsh's
  # and mixes the two heap alignments (a crash inside gmsh's meshing).
  target_compile_definitions(magchain_sph PRIVATE EIGEN_MAX_ALIGN_BYTES=16
                                                  EIGEN_MAX_STATIC_ALIGN_BYTES=16)
endif()
