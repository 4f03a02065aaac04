add_library(mstamp_core
    # the data, per-point features and selection, errors and safe writing
    atomic_file.cpp
    error.cpp
    features.cpp
    frame.cpp
    mesh.cpp
    mesh_geometry.cpp
    progress.cpp
    selection.cpp
    temporal_selection.cpp
    # io/: every reader and writer of animation, asset, JSON and tracks files
    io/frame_pattern.cpp
    io/frame_reader.cpp
    io/gltf_asset.cpp
    io/gltf_loader.cpp
    io/gltf_pose.cpp
    io/gltf_source.cpp
    io/gltf_writer.cpp
    io/json_reader.cpp
    io/obj_io.cpp
    io/ply_io.cpp
    io/sequence.cpp
    io/tracks_io.cpp
    io/vdb_points.cpp
    # cluster/: spatial clustering, space-time tracking and their helpers
    cluster/centre_grid.cpp
    cluster/cluster_sequence.cpp
    cluster/cluster_sums.cpp
    cluster/spatial_clustering.cpp
    cluster/track_stats.cpp
    cluster/tracking.cpp
)
target_include_directories(mstamp_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_core
    PUBLIC glm::glm
    PUBLIC nlohmann_json::nlohmann_json
    PRIVATE mstamp_warnings TBB::tbb OpenVDB::openvdb)
# tinygltf includes stb_image.h unqualified; only core/gltf_*.cpp include it.
target_include_directories(mstamp_core PRIVATE /usr/include/stb)
