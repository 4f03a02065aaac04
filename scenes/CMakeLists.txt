add_library(mstamp_scenes
    pipeline.cpp
    scene_loader.cpp
)
target_include_directories(mstamp_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_scenes
    PUBLIC mstamp_stamps mstamp_core
    PRIVATE mstamp_warnings)
