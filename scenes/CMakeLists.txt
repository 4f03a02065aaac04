add_library(mstamp_scenes
    frame_stats.cpp
    pipeline.cpp
    render_loader.cpp
    scene_loader.cpp
    shot.cpp
    stamp_export.cpp
)
target_include_directories(mstamp_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_scenes
    PUBLIC mstamp_render mstamp_stamps mstamp_core
    PRIVATE mstamp_warnings)
# Scenes read frame files, .vdb ones through OpenVDB's module (core/io/vdb_backend.h).
add_dependencies(mstamp_scenes mstamp_vdb)
