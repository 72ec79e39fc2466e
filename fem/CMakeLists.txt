# fem/: deal.II finite-element magnetostatics (filled in by the FE work).
file(GLOB MAGCHAIN_FEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(MAGCHAIN_FEM_SOURCES)
  add_library(magchain_fem STATIC ${MAGCHAIN_FEM_SOURCES})
  target_include_directories(magchain_fem PUBLIC ${CMAKE_SOURCE_DIR})
  deal_ii_setup_target(magchain_fem)
else()
  add_library(magchain_fem INTERFACE)
endif()
