# The range server: the World (range/), the network layer (net/) and sortie-server.
add_subdirectory(range)
add_subdirectory(net)

add_executable(sortie-server main.cc)
target_link_libraries(sortie-server PRIVATE sortie_server_net sortie_dem)
