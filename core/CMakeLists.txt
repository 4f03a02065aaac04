add_library(mstamp_core
    atomic_file.cpp
    centre_grid.cpp
    cluster_sums.cpp
    cluster_sequence.cpp
    error.cpp
    features.cpp
    frame.cpp
    frame_pattern.cpp
    frame_reader.cpp
    json_reader.cpp
    mesh_geometry.cpp
    obj_io.cpp
    gltf_asset.cpp
    gltf_loader.cpp
    gltf_pose.cpp
    gltf_source.cpp
    gltf_writer.cpp
    mesh.cpp
    ply_io.cpp
    progress.cpp
    selection.cpp
    sequence.cpp
    temporal_selection.cpp
    vdb_points.cpp
    spatial_clustering.cpp
    tracking.cpp
    track_stats.cpp
    tracks_io.cpp
)
target_include_directories(mstamp_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_core
    PUBLIC glm::glm
    PUBLIC nlohmann_json::nlohmann_json
    PRIVATE mstamp_warnings TBB::tbb OpenVDB::openvdb)
# tinygltf includes stb_image.h unqualified; only core/gltf_*.cpp include it.
target_include_directories(mstamp_core PRIVATE /usr/include/stb)
