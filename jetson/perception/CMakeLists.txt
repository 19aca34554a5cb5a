# Perception (paper III-A, III-B): pure libraries, no I/O. Images in, lane models out; scans in,
# the preceding trailer's track out; frames in, camera health out. Driven by cyclops-truck, the
# simulator and the tools.

# Where the real recordings used by the perception tests live (shared/data beside the checkout).
# Tests that need them skip, saying so, when the folder is absent.
set(CYCLOPS_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
  "Folder holding udacity/ and lidar/ recordings for the perception tests")

add_subdirectory(calibration)
add_subdirectory(camera_health)
add_subdirectory(image)
add_subdirectory(lane)
add_subdirectory(lidar)
