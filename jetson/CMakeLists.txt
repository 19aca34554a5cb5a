add_subdirectory(common)
add_subdirectory(comms/opencr_link)
add_subdirectory(drivers/serial)
add_subdirectory(apps/cyclops-link)
