# sortie_link: the Asio client connection every client program shares (connect, Hello,
# requests matched to replies, inputs, snapshots, measurements), and the resilient
# session link (reconnects, rejoins, input timer) stations and motion platforms follow
# their session with.
add_library(sortie_link STATIC link.cc histogram.cc endpoint.cc session_link.cc)
target_link_libraries(sortie_link PUBLIC sortie_wire Boost::headers Threads::Threads spdlog::spdlog)

# sortie_client_view: what a station makes of its link: the own aircraft predicted with
# the vehicle models of the core, others interpolated from snapshots, the server clock,
# and the decoded world view that hands it all to a render loop.
add_library(sortie_client_view STATIC own_prediction.cc server_clock.cc entity_track.cc world_view.cc)
target_link_libraries(sortie_client_view PUBLIC sortie_link)
