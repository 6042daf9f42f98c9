# The client programs: the shared connection (link/), the scripted pilots (bot/) and
# the instructor's command line (ctl/). Stations and the motion platform come later.
add_subdirectory(link)
add_subdirectory(bot)
add_subdirectory(ctl)
