# pybind11: the extension evite._core
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
set(EVITE_CORE_SOURCES module.cpp sim.cpp defaults.cpp fields.cpp)
foreach(extra controller.cpp evolution.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${extra})
    list(APPEND EVITE_CORE_SOURCES ${extra})
  endif()
endforeach()
pybind11_add_module(_core ${EVITE_CORE_SOURCES})
target_link_libraries(_core PRIVATE evite_sim evite_evolution evite_driver evite_controller)
install(TARGETS _core DESTINATION evite)
# the shipped arenas travel with the package
install(DIRECTORY ${PROJECT_SOURCE_DIR}/arenas/ DESTINATION evite/arenas FILES_MATCHING PATTERN "*.arena")
