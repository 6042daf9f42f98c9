# sortie_server_net: the server's network layer, threads and request handling.
add_library(sortie_server_net STATIC connection.cc simulation.cc range_server.cc instructor_token.cc server_config.cc recorder_log.cc port_file.cc trim_worker.cc session_messages.cc session_records.cc
                                     tacview_host.cc tacview_password.cc)
target_link_libraries(sortie_server_net PUBLIC sortie_range sortie_wire sortie_db sortie_export sortie_dem Boost::headers spdlog::spdlog
                                              Threads::Threads PRIVATE CLI11::CLI11 tomlplusplus::tomlplusplus)
