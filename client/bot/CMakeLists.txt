# sortie-bot: N scripted pilots in one process. The patterns and the fleet runner are a
# library (sortie_bot_cli) so the tests can drive them; main.cc only parses arguments.
add_library(sortie_bot_cli STATIC rate_stick.cc pattern.cc strafe.cc circuit.cc fleet.cc)
target_link_libraries(sortie_bot_cli PUBLIC sortie_link)

add_executable(sortie-bot main.cc)
target_link_libraries(sortie-bot PRIVATE sortie_bot_cli CLI11::CLI11)
