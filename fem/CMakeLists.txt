# fem/: deal.II finite-element magnetostatics on gmsh meshes fitted to the cylinders.
file(GLOB MAGCHAIN_FEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(MAGCHAIN_FEM_SOURCES)
  add_library(magchain_fem STATIC ${MAGCHAIN_FEM_SOURCES})
  target_include_directories(magchain_fem PUBLIC ${CMAKE_SOURCE_DIR})
  deal_ii_setup_target(magchain_fem)
  # gmsh C++ API (Debian: header gmsh.h, library libgmsh); plain signature, as
  # deal_ii_setup_target uses it.
  find_library(GMSH_LIBRARY gmsh REQUIRED)
  target_link_libraries(magchain_fem ${GMSH_LIBRARY})
else()
  add_library(magchain_fem INTERFACE)
endif()
