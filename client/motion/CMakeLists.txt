# The motion platform's side of a station: configuration, output formats and drivers
# (serial, UDP, CSV), and the loop that turns the newest snapshot into commands.

# ---- Drivers: output formats and sinks.
