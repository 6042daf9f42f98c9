# sortie_link: the Asio client connection every client program shares (connect, Hello,
# requests matched to replies, inputs, snapshots, measurements).
add_library(sortie_link STATIC link.cc histogram.cc endpoint.cc)
target_link_libraries(sortie_link PUBLIC sortie_wire Boost::headers Threads::Threads spdlog::spdlog)
