add_library(mstamp_core
    atomic_file.cpp
    centre_grid.cpp
    error.cpp
    frame.cpp
    frame_pattern.cpp
    frame_reader.cpp
    ply_io.cpp
    progress.cpp
    sequence.cpp
    spatial_clustering.cpp
    tracking.cpp
    tracks_io.cpp
)
target_include_directories(mstamp_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_core
    PUBLIC glm::glm
    PRIVATE mstamp_warnings TBB::tbb nlohmann_json::nlohmann_json)
