# The proving-ground simulator: track, vehicles, actuators, sensors, the lock-step runner.
add_subdirectory(track)
add_subdirectory(vehicle)
add_subdirectory(sensors)
add_subdirectory(world)
add_subdirectory(runner)
