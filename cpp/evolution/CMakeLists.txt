# phase 1 in C++: the neural controller, the epsilon-clusters, batch rollouts and their fitness
add_library(evite_evolution STATIC
  epsilon_clusters.cpp
  evaluation.cpp
  neural_controller.cpp
)
target_include_directories(evite_evolution PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(evite_evolution PUBLIC evite_sim)
target_compile_options(evite_evolution PRIVATE -Wall -Wextra)
