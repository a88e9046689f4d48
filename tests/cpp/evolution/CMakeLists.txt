# phase 1's C++: the network, the epsilon-clusters, the rollouts and their fitness
evite_room_tests(evolution evite_evolution neural_controller epsilon_clusters evaluation)

# the controller's heap-free epsilon-clustering against phase 1's
evite_room_tests(evolution "evite_evolution;evite_controller" growing_and_fixed_clusters)
# the k-d tree against brute force, the longest of these under the sanitizers (a few seconds): make test runs it,
# make check leaves it out
set_tests_properties(evolution_epsilon_clusters PROPERTIES LABELS slow)
