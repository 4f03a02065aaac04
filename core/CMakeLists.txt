add_library(mstamp_core
    # the data, per-point features and selection, errors and safe writing
    atomic_file.cpp
    error.cpp
    features.cpp
    frame.cpp
    mesh.cpp
    mesh_geometry.cpp
    module_loader.cpp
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
    PRIVATE mstamp_warnings TBB::tbb ${CMAKE_DL_LIBS})
# tinygltf includes stb_image.h unqualified; only core/gltf_*.cpp include it.
target_include_directories(mstamp_core PRIVATE /usr/include/stb)

# OpenVDB as a module beside libmstamp_core.so, loaded on the first .vdb file read
# (core/io/vdb_backend.h): its start-up relocations would otherwise cost every command.
add_library(mstamp_vdb MODULE io/vdb_module.cpp)
target_include_directories(mstamp_vdb PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_vdb PRIVATE mstamp_core mstamp_warnings glm::glm OpenVDB::openvdb)
# It links mstamp_core, so mstamp_core cannot depend on it: the executables that read .vdb
# files do (tools/, tests/).
