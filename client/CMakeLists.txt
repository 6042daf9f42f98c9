# The client programs: the shared connection and the station's view of the world
# (link/), the scripted pilots (bot/), the instructor's command line (ctl/) and the
# cockpit station (station/), and the motion platform's drivers and loop (motion/).
add_subdirectory(link)
add_subdirectory(bot)
add_subdirectory(ctl)
add_subdirectory(motion)
add_subdirectory(station)
