# phase 1's C++: the network, the epsilon-clusters, the rollouts and their fitness
foreach(name neural_controller epsilon_clusters evaluation)
  add_executable(test_evolution_${name} test_${name}.cpp)
  target_link_libraries(test_evolution_${name} PRIVATE evite_evolution)
  target_include_directories(test_evolution_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_definitions(test_evolution_${name} PRIVATE EVITE_ARENAS_DIR="${PROJECT_SOURCE_DIR}/arenas")
  add_test(NAME evolution_${name} COMMAND test_evolution_${name})
endforeach()

# the controller's heap-free epsilon-clustering against phase 1's
add_executable(test_evolution_growing_and_fixed_clusters test_growing_and_fixed_clusters.cpp)
target_link_libraries(test_evolution_growing_and_fixed_clusters PRIVATE evite_evolution evite_controller)
target_include_directories(test_evolution_growing_and_fixed_clusters PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_test(NAME evolution_growing_and_fixed_clusters COMMAND test_evolution_growing_and_fixed_clusters)
